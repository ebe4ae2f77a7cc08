// SPDX-License-Identifier: MIT
#include "render/whitted.h"

#include <cmath>

#include "render/renderer.h"
#include "render/shading.h"

namespace irt {
namespace {

bool isBlack(const Color& c) {
    return c.x <= 0.0 && c.y <= 0.0 && c.z <= 0.0;
}

/// The parent's new child record, or null (not recorded) when the tree's budget is spent.
ShadeRecord* childRecord(const ShadeRecord& parent, std::unique_ptr<ShadeRecord>& slot) {
    if (parent.nodesLeft && (*parent.nodesLeft)-- <= 0)
        return nullptr;
    slot = std::make_unique<ShadeRecord>();
    slot->nodesLeft = parent.nodesLeft;
    return slot.get();
}

}  // namespace

double WhittedTracer::rayEpsilon(const Vec3& p) {
    const double m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), 1.0});
    return 1e-6 * m;  // relative: far above double rounding, far below scene features
}

Color WhittedTracer::traceEye(const Ray& ray, RayCounts& counts) const {
    ++counts.eye;
    return radiance(ray, 0, counts);
}

Color diffuseReflectance(const Scene& scene, int material, const Vec2& uv) {
    const Material& m = scene.materials()[size_t(material)];
    if (m.texture < 0)
        return m.diffuse;
    return m.diffuse * scene.textures()[size_t(m.texture)].lookup(uv);
}

bool WhittedTracer::shadeLight(const Vec3& p, int material, const Vec3& I, const Vec3& N, size_t li,
                               const Color& diffuse, RayCounts& counts, LightTerm* out,
                               ShadeRecord::LightRecord* record, bool knownLit) const {
    const Light& light = scene_.lights()[li];
    Vec3 L;
    double distance = kInfinity;
    if (light.type == LightDesc::Type::Point) {
        const Vec3 d = light.position - p;
        distance = glm::length(d);
        if (distance == 0.0)
            return false;
        L = d / distance;
    } else {
        L = light.toLight;
    }
    const double nl = wardDiffuse(N, I, L);
    if (nl <= 0.0)
        return false;
    int blocker = -1;
    if (!knownLit) {
        ++counts.shadow;
        const double eps = rayEpsilon(p);
        blocker = scene_.occluder({p, L}, eps, distance - eps);
    }
    if (record)
        *record = {blocker >= 0 ? ShadeRecord::LightStatus::Blocked : ShadeRecord::LightStatus::Lit,
                   blocker};
    if (blocker >= 0)
        return false;
    const Material& m = scene_.materials()[size_t(material)];
    Color term = diffuse * nl;
    Color specular(0.0);
    if (!isBlack(m.specular)) {
        specular = m.specular * wardSpecular(N, I, L, m.roughness);
        term += specular;
    }
    *out = {term, nl, distance};
    if (record) {
        const double falloff = light.inverseSquare ? 1.0 / (distance * distance) : 1.0;
        record->unit = light.inverseSquare ? term / (distance * distance) : term;
        record->diffuse = nl * falloff;
        record->specular = light.inverseSquare ? specular / (distance * distance) : specular;
    }
    return true;
}

Color WhittedTracer::shadeLocal(const Hit& hit, const Vec3& I, const Vec3& N, RayCounts& counts,
                                ShadeRecord* record) const {
    const Color diffuse = diffuseReflectance(scene_, hit.material, hit.surface.uv);
    Color c = scene_.settings().ambient * diffuse;
    Color weight = scene_.settings().ambient;
    if (record)
        record->lights.assign(scene_.lights().size(), {});
    for (size_t li = 0; li < scene_.lights().size(); ++li) {
        LightTerm t;
        if (!shadeLight(hit.surface.p, hit.material, I, N, li, diffuse, counts, &t,
                        record ? &record->lights[li] : nullptr))
            continue;
        const Light& light = scene_.lights()[li];
        Color lc = light.color;
        if (light.inverseSquare)
            lc /= t.distance * t.distance;
        c += lc * t.term;
        weight += lc * t.nl;
    }
    if (record)
        record->diffuseWeight = weight;
    return c;
}

Color WhittedTracer::radiance(const Ray& ray, int depth, RayCounts& counts,
                              ShadeRecord* record) const {
    Hit hit;
    if (!scene_.intersect(ray, rayEpsilon(ray.origin), kInfinity, &hit))
        return scene_.settings().background;
    return shade(ray, hit, depth, counts, record);
}

namespace {

void addUnitRadiance(const ShadeRecord& r, const Scene& scene, const Color& weight,
                     std::vector<Color>* out) {
    if (r.object < 0)
        return;
    for (size_t l = 0; l < r.lights.size(); ++l) {
        if (r.lights[l].status != ShadeRecord::LightStatus::Lit)
            continue;
        out->resize(r.lights.size(), Color(0.0));
        (*out)[l] += weight * r.lights[l].unit;
    }
    const Material& m = scene.materials()[r.material];
    if (r.refracted)
        addUnitRadiance(*r.refracted, scene, weight * m.transmit, out);
    if (r.reflected)
        addUnitRadiance(*r.reflected, scene, weight * (r.tir ? m.reflect + m.transmit : m.reflect),
                        out);
}

}  // namespace

std::vector<Color> unitRadianceByLight(const ShadeRecord& record, const Scene& scene) {
    std::vector<Color> out;
    addUnitRadiance(record, scene, Color(1.0), &out);
    return out;
}

Color WhittedTracer::shade(const Ray& ray, const Hit& hit, int depth, RayCounts& counts,
                           ShadeRecord* record) const {
    const Vec3 I = glm::normalize(ray.dir);
    // Shade with the normal facing the incoming ray; `entering` tells which side we're on.
    const bool entering = glm::dot(hit.surface.n, I) < 0.0;
    const Vec3 N = entering ? hit.surface.n : -hit.surface.n;
    if (record) {
        record->object = hit.object;
        record->face = hit.face;
        record->material = hit.material;
        record->p = hit.surface.p;
    }
    Color c = shadeLocal(hit, I, N, counts, record);
    if (depth >= scene_.settings().maxDepth)
        return c;
    if (depth >= kCancelPollDepth && cancel_ && cancel_->cancelled()) {
        truncated_.store(true, std::memory_order_relaxed);
        return c;
    }

    const Material& m = scene_.materials()[hit.material];
    Color kr = m.reflect;
    Color kt = m.transmit;
    const Vec3& p = hit.surface.p;
    if (!isBlack(kt)) {
        // Flat objects (disks, polygons) have no inside: they pass light straight through
        // their plane with eta = 1; solids bend it.
        const bool solid = scene_.objects()[hit.object].isCsg() ||
                           std::get<Shape>(scene_.objects()[hit.object].geometry).isSolid();
        const double eta = !solid ? 1.0 : (entering ? 1.0 / m.ior : m.ior);
        if (auto t = refractDir(I, N, eta)) {
            ++counts.secondary;
            ShadeRecord* child = record ? childRecord(*record, record->refracted) : nullptr;
            c += kt * radiance({p, *t}, depth + 1, counts, child);
        } else {
            kr += kt;  // total internal reflection: all energy goes to the reflected ray
            if (record)
                record->tir = true;
        }
    }
    if (!isBlack(kr)) {
        ++counts.secondary;
        ShadeRecord* child = record ? childRecord(*record, record->reflected) : nullptr;
        c += kr * radiance({p, reflectDir(I, N)}, depth + 1, counts, child);
    }
    return c;
}

}  // namespace irt
