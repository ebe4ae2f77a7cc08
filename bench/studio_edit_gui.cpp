// SPDX-License-Identifier: MIT
//
// The GUI thread's whole share of a studio edit, panels included: the studio's main window
// (every panel; a plain widget in the viewport's place, so that no render thread competes
// for the cores) on a scene, an object selected so that Properties shows it,
// and for each kind of edit the time from StudioDocument::applyEdit until the event queue
// is empty again (the document's own work, every panel's refresh, and the rebuilds they
// queue). irt_bench_document times the document's share alone.
//
//   irt_bench_studio_edit [SCENE] [N]   (default scenes/museum.json, 30 of each edit)
//
// Runs on Qt's offscreen platform unless QT_QPA_PLATFORM says otherwise. Prints the median
// of N edits of each kind.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <QApplication>
#include <QElapsedTimer>

#include "edit/scene_edits.h"
#include "studio/annotations_dock.h"
#include "studio/document.h"
#include "studio/lights_dock.h"
#include "studio/main_window.h"
#include "studio/materials_dock.h"
#include "studio/properties_dock.h"
#include "studio/scene_dock.h"
#include "studio/textures_dock.h"
#include "studio/views_dock.h"
#include "util/vector_state.h"

using namespace irt;
using namespace irt::studio;

namespace {

double medianMs(int n, const std::function<void(int)>& edit) {
    std::vector<double> ms;
    for (int i = 0; i < n; ++i) {
        QElapsedTimer timer;
        timer.start();
        edit(i);
        QApplication::processEvents();
        ms.push_back(double(timer.nsecsElapsed()) * 1e-6);
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    if (!qEnvironmentVariableIsSet("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    qputenv("IRT_STUDIO_NO_AUTOSAVE_PROMPT", "1");
    QApplication app(argc, argv);
    irt::clearUpperVectorState();  // as irt-studio does
    const QString scene = argc > 1 ? QString::fromLocal8Bit(argv[1])
                                   : QStringLiteral(IRT_SOURCE_DIR "/scenes/museum.json");
    const int n = argc > 2 ? std::max(1, std::atoi(argv[2])) : 30;
    MainWindow window;
    window.setViewport(new QWidget);  // the window's own preview renderer stops
    window.show();
    if (!window.openFile(scene, false)) {
        std::fprintf(stderr, "irt_bench_studio_edit: cannot open %s\n", qPrintable(scene));
        return 1;
    }
    StudioDocument* doc = window.document();
    const SceneDescription& d = doc->description();
    if (d.objects.empty() || d.materials.empty()) {
        std::fprintf(stderr, "irt_bench_studio_edit: %s needs an object and a material\n",
                     qPrintable(scene));
        return 1;
    }
    // A leaf: first children down from the first top-level object. Properties shows it.
    ObjectPath leaf{0};
    for (const ObjectDesc* o = &d.objects[0]; !o->children.empty(); o = &o->children[0])
        leaf.push_back(0);
    const std::string leafPointer = objectPointer(leaf);
    const QString leafName = QString::fromStdString(objectDisplayName(d, leaf));
    window.sceneDock()->selectObject(leafName);
    QApplication::processEvents();

    const auto edits = [&](StudioDocument* edited) {
        const auto apply = [&](const std::string& pointer, const Json& value) {
            if (!edited->applyEdit(setValuePatch(edited->json(), pointer, value),
                                   QStringLiteral("bench")))
                std::fprintf(stderr, "irt_bench_studio_edit: an edit of %s was refused\n",
                             pointer.c_str());
        };
        // Read before the edits: each one replaces the description.
        CameraDesc camera = edited->description().camera;
        const std::string material =
            "/materials/" + pointerToken(edited->description().materials.begin()->first);
        const bool lights = !edited->description().lights.empty();
        std::vector<double> ms;
        ms.push_back(medianMs(n, [&](int) {
            camera.eye.x += 0.001;
            apply("/camera", cameraJson(camera));
        }));
        ms.push_back(
            medianMs(n, [&](int i) { apply(material + "/roughness", 0.1 + 0.001 * (i % 100)); }));
        ms.push_back(!lights ? 0.0 : medianMs(n, [&](int i) {
            apply("/lights/0/color", vec3Json(Vec3(0.5 + 0.001 * (i % 100))));
        }));
        ms.push_back(medianMs(n, [&](int i) {
            apply(leafPointer + "/transform/translate", vec3Json(Vec3(0.001 * (i % 100), 0, 0)));
        }));
        return ms;
    };
    std::printf("scene %s, median of %d edits of each kind, ms; Properties shows %s\n",
                qPrintable(scene), n, leafPointer.c_str());
    std::printf("%-22s %8s %8s %8s %8s\n", "", "camera", "material", "light", "leaf");
    const auto row = [](const char* what, const std::vector<double>& ms) {
        std::printf("%-22s %8.3f %8.3f %8.3f %8.3f\n", what, ms[0], ms[1], ms[2], ms[3]);
    };
    row("the main window", edits(doc));

    // The document and one panel at a time (none: the document alone, with its undo stack).
    const auto alone = [&](const char* what, auto make) {
        StudioDocument own;
        QString error;
        if (!own.open(scene, &error)) {
            std::fprintf(stderr, "irt_bench_studio_edit: %s\n", qPrintable(error));
            std::exit(1);
        }
        std::unique_ptr<QWidget> panel(make(&own));
        if (panel)
            panel->show();
        QApplication::processEvents();
        row(what, edits(&own));
    };
    alone("document only", [](StudioDocument*) -> QWidget* { return nullptr; });
    alone("+ Scene", [&](StudioDocument* o) -> QWidget* {
        auto* w = new SceneDock(o);
        w->selectObject(leafName);
        return w;
    });
    alone("+ Properties", [&](StudioDocument* o) -> QWidget* {
        auto* w = new PropertiesDock(o);
        w->showObject(leafName);
        return w;
    });
    alone("+ Materials", [](StudioDocument* o) -> QWidget* { return new MaterialsDock(o); });
    alone("+ Textures", [](StudioDocument* o) -> QWidget* { return new TexturesDock(o); });
    alone("+ Views", [](StudioDocument* o) -> QWidget* { return new ViewsDock(o); });
    alone("+ Lights", [](StudioDocument* o) -> QWidget* { return new LightsDock(o); });
    alone("+ Annotations", [&](StudioDocument* o) -> QWidget* {
        auto* w = new AnnotationsDock(o);
        w->setSelectedObject(leafName);
        return w;
    });
    return 0;
}
