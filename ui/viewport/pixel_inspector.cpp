// SPDX-License-Identifier: MIT
#include "viewport/pixel_inspector.h"

#include <QStringList>

#include "render/camera.h"
#include "render/renderer.h"
#include "render/whitted.h"

namespace irt::ui {
namespace {

QString objectName(const Scene& scene, int object) {
    if (object < 0 || size_t(object) >= scene.objects().size())
        return {};
    return QString::fromStdString(scene.objects()[size_t(object)].name);
}

QString vec(const Vec3& p) {
    return QString("(%1, %2, %3)").arg(p.x, 0, 'g', 4).arg(p.y, 0, 'g', 4).arg(p.z, 0, 'g', 4);
}

void describe(const Scene& scene, const ShadeRecord& r, const QString& indent, QStringList& out) {
    if (r.object < 0) {
        out << indent + "background";
        return;
    }
    out << indent + QString("%1, face %2, at %3")
                        .arg(objectName(scene, r.object))
                        .arg(r.face)
                        .arg(vec(r.p));
    for (size_t l = 0; l < r.lights.size(); ++l) {
        QString status;
        switch (r.lights[l].status) {
            case ShadeRecord::LightStatus::Lit:
                status = "lit";
                break;
            case ShadeRecord::LightStatus::Blocked:
                status = "blocked by " + objectName(scene, r.lights[l].occluder);
                break;
            case ShadeRecord::LightStatus::FacingAway:
                status = "facing away";
                break;
        }
        out << indent + QString("  light %1: %2").arg(l).arg(status);
    }
    if (r.tir)
        out << indent + "  total internal reflection";
    if (r.reflected) {
        out << indent + "  reflected:";
        describe(scene, *r.reflected, indent + "    ", out);
    }
    if (r.refracted) {
        out << indent + "  refracted:";
        describe(scene, *r.refracted, indent + "    ", out);
    }
}

const char* kFacePairNames[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

/// The most nodes of a ray tree an inspection records.
constexpr int kInspectedNodes = 64;

}  // namespace

QString pickObject(const Scene& scene, const CameraDesc& camera, int width, int height, double x,
                   double y) {
    const Camera cam(camera, width, height);
    const Ray ray = cam.eyeRay(x, y);
    Hit hit;
    if (!scene.intersect(ray, WhittedTracer::rayEpsilon(ray.origin), kInfinity, &hit))
        return {};
    return objectName(scene, hit.object);
}

PixelReport inspectPixel(const ViewportFrame& frame, int x, int y) {
    PixelReport r;
    r.x = x;
    r.y = y;
    const Image& image = frame.frame.frame.image;
    if (!frame.state || x < 0 || y < 0 || x >= image.width() || y >= image.height())
        return r;
    const Scene& scene = frame.state->scene();
    const Camera camera(frame.camera, image.width(), image.height());
    const Ray ray = camera.eyeRay(x, y);

    // On the GUI thread: a tree that doubles at every level (glass in glass) to a deep
    // max_depth would never end, so it stops at kCancelPollDepth (a token cancelled from
    // the start) and records its first kInspectedNodes nodes.
    CancelToken cut;
    cut.cancel();
    const WhittedTracer tracer(scene, &cut);
    RayCounts counts;
    ShadeRecord record;
    int nodesLeft = kInspectedNodes;
    record.nodesLeft = &nodesLeft;
    tracer.radiance(ray, 0, counts, &record);
    r.object = objectName(scene, record.object);
    QStringList tree;
    describe(scene, record, "", tree);
    if (tracer.truncated() || nodesLeft < 0)
        tree << QString("(the tree goes on: shown to depth %1, %2 nodes at most)")
                    .arg(kCancelPollDepth)
                    .arg(kInspectedNodes);
    r.rayTree = tree.join('\n');

    const size_t index = size_t(y) * size_t(image.width()) + size_t(x);
    if (frame.mode == RenderMode::Base || index >= frame.frame.pixels.size()) {
        r.path = record.object < 0 ? "background" : "base";
        return r;
    }
    const PixelInfo& info = frame.frame.pixels[index];
    r.path = pixelPathName(info.path);
    if (info.path == PixelPath::Slow) {
        r.reason = slowReasonName(info.reason);
        if (info.detail)
            r.reason += QString(" (%1)").arg(info.detail);
    }
    r.bound = info.bound;
    // The renderer's linetrees, unless it is rendering (the GUI never waits) or an edit
    // has moved it to a newer scene than this frame's.
    std::unique_lock<std::mutex> reading;
    bool busy = false;
    const InterpRenderer* renderer =
        info.object >= 0 ? frame.lockRenderer(reading, &busy) : nullptr;
    if (busy)
        r.cell = "not read: the renderer is busy (click again)";
    if (renderer) {
        const int fp = facePairIndex(ray.dir);
        renderer->forEachLeafCell(info.object, [&](int pair, const FacePair& p, const RayCoords& lo,
                                                   const RayCoords& hi, bool valid) {
            if (pair != fp || !r.cell.isEmpty())
                return;
            const RayCoords c = toCoords(p, ray);
            for (int i = 0; i < 4; ++i)
                if (!(c[i] >= lo[i] && c[i] <= hi[i]))
                    return;
            r.cell = QString("face pair %1: a [%2, %3] b [%4, %5] c [%6, %7] d [%8, %9]; %10")
                         .arg(kFacePairNames[fp])
                         .arg(lo[0], 0, 'g', 4)
                         .arg(hi[0], 0, 'g', 4)
                         .arg(lo[1], 0, 'g', 4)
                         .arg(hi[1], 0, 'g', 4)
                         .arg(lo[2], 0, 'g', 4)
                         .arg(hi[2], 0, 'g', 4)
                         .arg(lo[3], 0, 'g', 4)
                         .arg(hi[3], 0, 'g', 4)
                         .arg(valid ? "valid interpolant" : "no valid interpolant");
        });
    }
    return r;
}

}  // namespace irt::ui
