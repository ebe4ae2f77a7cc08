// SPDX-License-Identifier: MIT
//
// Edit latency of the studio viewport: edit the scene (a new SceneDescription, as a slider
// step does), then time until the viewport hands the updated frames to its pane. Reports
// three moments per edit: the quarter-size preview, the first full-size frame (base, or
// interp at the user's ε when the edit kept most interpolants) and the frame refined to the
// user's ε, with the edit's statistics (interpolants invalidated of those alive, re-weighted,
// the time to find them). Edits are incremental (SPEC 8): the viewport moves its renderers
// onto the edited scene and keeps every interpolant the edit provably leaves alone.
//
//   irt_bench_studio_latency [scene.json] [edits] [base|interp|light|move] [WxH] [light index]
//
// base, interp: each edit scales the first material's diffuse colour, in that render mode,
// at 640 × 480 by default. light: each edit scales /lights/N/color (N = the light index, 0 by
// default) through the studio's
// document (as the light colour slider does), in interp mode, once with light re-weighting
// on and once with it off (a fresh viewport each), at 1200 × 900 by default; the two are
// printed side by side. move: each edit moves light N by 0.1 along x (a directional one:
// turns it by 0.05 rad about y), four steps out and four back, in interp mode at 1200 × 900
// by default, as dragging its position field does. Runs on Qt's offscreen platform unless
// QT_QPA_PLATFORM says otherwise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "edit/scene_edits.h"
#include "scene/load.h"
#include "studio_bench.h"
#include "util/allocator.h"
#include "util/vector_state.h"
#include "viewport/viewport.h"

#include <QApplication>
#include <QElapsedTimer>

#include "studio/document.h"

using namespace irt;
using namespace irt::ui;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

/// One edit's figures.
struct EditTiming {
    double previewMs = 0, fullMs = 0, refinedMs = 0;
    ViewportStats refined;  ///< the refined frame's statistics (edit figures included)
};

/// The medians of a run of edits.
struct Medians {
    double preview = 0, full = 0, refined = 0, find = 0, invalidatedPercent = 0, reweighted = 0;
    int direct = 0;  ///< edits whose first full frame was interp at ε
};

Medians medians(const std::vector<EditTiming>& t) {
    std::vector<double> p, f, r, find, inv, rw;
    Medians m;
    for (const EditTiming& e : t) {
        p.push_back(e.previewMs);
        f.push_back(e.fullMs);
        r.push_back(e.refinedMs);
        find.push_back(e.refined.editFindMs);
        inv.push_back(e.refined.editAlive > 0
                          ? 100.0 * double(e.refined.editInvalidated) / double(e.refined.editAlive)
                          : 100.0);
        rw.push_back(double(e.refined.editReweighted));
        m.direct += e.refined.editDirect;
    }
    m.preview = median(p);
    m.full = median(f);
    m.refined = median(r);
    m.find = median(find);
    m.invalidatedPercent = median(inv);
    m.reweighted = median(rw);
    return m;
}

/// A viewport whose render size (its main pane) is width × height, timing each request.
class Timed {
public:
    Timed(QApplication& app, const ViewportSettings& settings, int width, int height)
        : app_(app), width_(width), height_(height) {
        bench::showViewport(app, viewport_, settings, width, height);
        QObject::connect(&viewport_, &Viewport::frameStats, [this](const ViewportStats& s) {
            const double t = double(clock_.nsecsElapsed()) / 1e6;
            if (s.preview && !sawPreview_) {
                sawPreview_ = true;
                t_.previewMs = t;
            } else if (!s.preview && !sawFull_) {
                sawFull_ = true;
                t_.fullMs = t;
            }
            if (s.refined && s.width == width_ && s.height == height_ && (!wantEdit_ || s.edit)) {
                refined_ = true;
                t_.refinedMs = t;
                t_.refined = s;
            }
        });
    }
    Viewport& viewport() { return viewport_; }
    QSize renderSize() const { return viewport_.renderSize(); }
    /// Runs `act` (which hands the viewport a new scene) and waits for its refined frame;
    /// `edit`: the refined frame must be one that follows an edit.
    EditTiming time(const std::function<void()>& act, bool edit) {
        sawPreview_ = sawFull_ = refined_ = false;
        wantEdit_ = edit;
        t_ = EditTiming{};
        clock_.start();
        act();
        while (!refined_) app_.processEvents(QEventLoop::WaitForMoreEvents);
        return t_;
    }

private:
    QApplication& app_;
    int width_, height_;
    Viewport viewport_;
    QElapsedTimer clock_;
    bool sawPreview_ = false, sawFull_ = false, refined_ = false, wantEdit_ = false;
    EditTiming t_;
};

void printEdit(int k, const EditTiming& e) {
    const ViewportStats& s = e.refined;
    std::printf(
        "edit %d: preview %.1f ms, first full-size frame %.1f ms (%s), refined %.1f ms; "
        "%s: %llu of %llu interpolants invalidated, %llu re-weighted, found in %.2f ms\n",
        k, e.previewMs, e.fullMs, s.editDirect ? "interp at eps" : "base", e.refinedMs,
        s.editKind.toUtf8().constData(), static_cast<unsigned long long>(s.editInvalidated),
        static_cast<unsigned long long>(s.editAlive),
        static_cast<unsigned long long>(s.editReweighted), s.editFindMs);
}

/// Material edits in base or interp mode (the original benchmark).
int materialRun(QApplication& app, const std::string& path, int edits, bool base, int width,
                int height) {
    std::shared_ptr<const SceneDescription> scene;
    try {
        scene = std::make_shared<const SceneDescription>(loadScene(path));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "irt_bench_studio_latency: %s\n", e.what());
        return 1;
    }
    if (scene->materials.empty()) {
        std::fprintf(stderr, "irt_bench_studio_latency: %s has no material to edit\n",
                     path.c_str());
        return 1;
    }
    ViewportSettings settings;
    settings.mode = base ? RenderMode::Base : RenderMode::Interp;
    settings.epsilon = scene->settings.epsilon;
    Timed timed(app, settings, width, height);
    const EditTiming load = timed.time([&] { timed.viewport().setScene(scene, false); }, false);
    std::printf("scene %s, %s, render %dx%d, eps %g: first refined frame after load %.1f ms\n",
                path.c_str(), base ? "base" : "interp", timed.renderSize().width(),
                timed.renderSize().height(), settings.epsilon, load.refinedMs);

    std::vector<EditTiming> times;
    auto edited = std::make_shared<SceneDescription>(*scene);
    for (int k = 0; k < edits; ++k) {
        MaterialDesc& m = edited->materials.begin()->second;
        m.diffuse *= (k % 2 == 0) ? 0.8 : 1.25;  // a slider step
        auto next = std::make_shared<const SceneDescription>(*edited);
        times.push_back(timed.time([&] { timed.viewport().setScene(next, false); }, true));
        printEdit(k + 1, times.back());
    }
    const Medians m = medians(times);
    std::printf(
        "median of %d edits: preview %.1f ms, first full-size frame %.1f ms, refined "
        "%.1f ms\n",
        edits, m.preview, m.full, m.refined);
    return 0;
}

/// Edits of light `light` through the studio's document, as its panel makes them: edit k
/// sets /lights/N/field(light) to value(light, k), merged into one undo step as a slider
/// drag is. Prints each edit; false (with a message) if the scene cannot be opened or has
/// no such light.
bool lightEdits(QApplication& app, const std::string& path, int edits, int width, int height,
                int light, bool reweight, const std::function<const char*(const LightDesc&)>& field,
                const std::function<Vec3(const LightDesc&, int)>& value, Medians* out,
                LightDesc* edited) {
    studio::StudioDocument doc;
    QString error;
    if (!doc.open(QString::fromStdString(path), &error)) {
        std::fprintf(stderr, "irt_bench_studio_latency: %s\n", qPrintable(error));
        return false;
    }
    if (size_t(light) >= doc.description().lights.size()) {
        std::fprintf(stderr, "irt_bench_studio_latency: %s has no light %d to edit\n", path.c_str(),
                     light);
        return false;
    }
    *edited = doc.description().lights[size_t(light)];
    ViewportSettings settings;
    settings.epsilon = doc.description().settings.epsilon;
    settings.reweightLights = reweight;
    Timed timed(app, settings, width, height);
    // As the main window does: every document state goes to the viewport.
    QObject::connect(
        &doc, &studio::StudioDocument::changed, &timed.viewport(),
        [&](bool cameraOnly) { timed.viewport().setScene(doc.snapshot(), cameraOnly); });
    const EditTiming load =
        timed.time([&] { timed.viewport().setScene(doc.snapshot(), false); }, false);
    std::printf(
        "scene %s, interp, render %dx%d, eps %g, re-weighting %s: first refined frame "
        "after load %.1f ms\n",
        path.c_str(), timed.renderSize().width(), timed.renderSize().height(), settings.epsilon,
        reweight ? "on" : "off", load.refinedMs);
    const std::string key = field(*edited);
    const std::string pointer = "/lights/" + std::to_string(light) + "/" + key;
    std::vector<EditTiming> times;
    for (int k = 0; k < edits; ++k) {
        const Vec3 v = value(doc.description().lights[size_t(light)], k);
        times.push_back(timed.time(
            [&] {
                doc.applyEdit(setValuePatch(doc.json(), pointer, vec3Json(v)),
                              key == "color" ? "Light colour" : "Light", "bench-light-slider");
            },
            true));
        printEdit(k + 1, times.back());
    }
    *out = medians(times);
    return true;
}

void printHeader() {
    std::printf(
        "| re-weighting | preview | first full-size frame | refined to eps | invalidated | "
        "re-weighted | find | first full frame at eps |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- |\n");
}

void printRow(const char* reweight, const Medians& m, int edits) {
    std::printf("| %s | %.1f ms | %.1f ms | %.1f ms | %.1f %% | %.0f | %.2f ms | %d of %d |\n",
                reweight, m.preview, m.full, m.refined, m.invalidatedPercent, m.reweighted, m.find,
                m.direct, edits);
}

/// Light colour edits through the document, re-weighting on and off.
int lightRun(QApplication& app, const std::string& path, int edits, int width, int height,
             int light) {
    std::vector<Medians> results(2);
    LightDesc edited;
    auto colour = [](const LightDesc& l, int k) { return l.color * ((k % 2 == 0) ? 0.8 : 1.25); };
    for (const bool reweight : {true, false})
        if (!lightEdits(
                app, path, edits, width, height, light, reweight,
                [](const LightDesc&) { return "color"; }, colour, &results[reweight ? 0 : 1],
                &edited))
            return 1;
    std::printf("\nlight colour edits (/lights/%d/color, %s), median of %d, render %dx%d:\n", light,
                edited.name.c_str(), edits, width, height);
    printHeader();
    printRow("on", results[0], edits);
    printRow("off", results[1], edits);
    return 0;
}

/// A light dragged: each edit moves a point light by 0.1 along x (back and forth), or turns
/// a directional light's direction by a few degrees about y.
int moveRun(QApplication& app, const std::string& path, int edits, int width, int height,
            int light) {
    Medians m;
    LightDesc edited;
    auto step = [](const LightDesc& l, int k) {
        const double sign = (k / 4) % 2 == 0 ? 1.0 : -1.0;  // four steps out, four back
        if (l.type == LightDesc::Type::Point)
            return l.position + Vec3(0.1 * sign, 0.0, 0.0);
        const double a = 0.05 * sign, c = std::cos(a), s = std::sin(a);
        return Vec3(c * l.direction.x + s * l.direction.z, l.direction.y,
                    -s * l.direction.x + c * l.direction.z);
    };
    auto field = [](const LightDesc& l) {
        return l.type == LightDesc::Type::Point ? "position" : "direction";
    };
    if (!lightEdits(app, path, edits, width, height, light, true, field, step, &m, &edited))
        return 1;
    const bool point = edited.type == LightDesc::Type::Point;
    std::printf("\nlight %s (/lights/%d, %s), median of %d, render %dx%d:\n",
                point ? "moved" : "turned", light, edited.name.c_str(), edits, width, height);
    printHeader();
    printRow("on", m, edits);
    return 0;
}

bool parseSize(const std::string& s, int* w, int* h) {
    return std::sscanf(s.c_str(), "%dx%d", w, h) == 2 && *w > 0 && *h > 0;
}

}  // namespace

int main(int argc, char** argv) {
    irt::keepFreedFrameMemory();  // as irt-studio does
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    irt::clearUpperVectorState();  // as irt-studio does
    const std::string path = argc > 1 ? argv[1] : "scenes/museum.json";
    const int edits = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
    const std::string mode = argc > 3 ? argv[3] : "interp";
    if (mode != "base" && mode != "interp" && mode != "light" && mode != "move") {
        std::fprintf(stderr, "irt_bench_studio_latency: mode is base, interp, light or move\n");
        return 2;
    }
    const bool lights = mode == "light" || mode == "move";
    int width = lights ? 1200 : 640, height = lights ? 900 : 480;
    if (argc > 4 && !parseSize(argv[4], &width, &height)) {
        std::fprintf(stderr, "irt_bench_studio_latency: size is WxH\n");
        return 2;
    }
    const int light = argc > 5 ? std::max(0, std::atoi(argv[5])) : 0;
    if (mode == "light")
        return lightRun(app, path, edits, width, height, light);
    if (mode == "move")
        return moveRun(app, path, edits, width, height, light);
    return materialRun(app, path, edits, mode == "base", width, height);
}
