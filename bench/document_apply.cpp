// SPDX-License-Identifier: MIT
//
// What one studio edit costs on the GUI thread before anything renders: SceneDocument::apply
// (patch, validate, canonicalise, diff). A camera move is applied for every mouse move of a
// navigation gesture, so its cost bounds how smoothly the viewport follows the mouse.
//   irt_bench_document [SCENE] [N]   (default scenes/museum.json, 50 of each edit)
// Prints the median time of N camera moves, material edits, light colour edits, moves of
// the first and the largest top-level object and of a leaf of the latter, and object renames
// (the last still validates the whole scene).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "edit/scene_document.h"
#include "edit/scene_edits.h"
#include "util/error.h"

using namespace irt;

namespace {

template <typename Edit>
double medianMs(int n, Edit&& edit) {
    std::vector<double> ms;
    for (int i = 0; i < n; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        edit(i);
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    const std::string scene = argc > 1 ? argv[1] : IRT_SOURCE_DIR "/scenes/museum.json";
    const int n = argc > 2 ? std::max(1, std::atoi(argv[2])) : 50;
    try {
        SceneDocument doc = SceneDocument::load(scene);
        if (doc.description().materials.empty()) {
            std::fprintf(stderr, "irt_bench_document: %s has no material to edit\n", scene.c_str());
            return 1;
        }
        const std::string material = pointerToken(doc.description().materials.begin()->first);
        CameraDesc camera = doc.description().camera;
        const double cameraMs = medianMs(n, [&](int) {
            camera.eye.x += 0.001;
            doc.apply(setValuePatch(doc.json(), "/camera", cameraJson(camera)));
        });
        const double materialMs = medianMs(n, [&](int i) {
            doc.apply(setValuePatch(doc.json(), "/materials/" + material + "/roughness",
                                    0.1 + 0.001 * (i % 100)));
        });
        double lightMs = 0.0;
        if (!doc.description().lights.empty())
            lightMs = medianMs(n, [&](int i) {
                doc.apply(setValuePatch(doc.json(), "/lights/0/color",
                                        vec3Json(Vec3(0.5 + 0.001 * (i % 100)))));
            });
        // A move of a top-level object validates that object and everything below it.
        const auto moveMs = [&](size_t index) {
            const std::string at = "/objects/" + std::to_string(index) + "/transform/translate";
            return medianMs(n, [&](int i) {
                doc.apply(setValuePatch(doc.json(), at, vec3Json(Vec3(0.001 * (i % 100), 0, 0))));
            });
        };
        const size_t objects = doc.description().objects.size();
        const double firstMoveMs = objects ? moveMs(0) : 0.0;
        size_t largest = 0;
        for (size_t i = 1; i < objects; ++i)
            if (doc.json()["objects"][i].dump().size() >
                doc.json()["objects"][largest].dump().size())
                largest = i;
        const double largestMoveMs = objects ? moveMs(largest) : 0.0;
        // And a leaf of it (first children down), which validates only that leaf.
        std::string leaf = objects ? "/objects/" + std::to_string(largest) : "";
        while (objects && doc.json().at(Json::json_pointer(leaf)).contains("children"))
            leaf += "/children/0";
        const double leafMoveMs =
            objects
                ? medianMs(n,
                           [&](int i) {
                               doc.apply(setValuePatch(doc.json(), leaf + "/transform/translate",
                                                       vec3Json(Vec3(0.001 * (i % 100), 0, 0))));
                           })
                : 0.0;
        const auto describe = [&](size_t index) {
            const Json& o = doc.json().at("objects").at(index);
            return o.value("name", "objects[" + std::to_string(index) + "]") + ", " +
                   std::to_string(o.dump().size()) + " bytes compact";
        };
        const std::string firstName = objects ? describe(0) : "";
        const std::string largestName = objects ? describe(largest) : "";
        const double objectMs = doc.description().objects.empty() ? 0.0 : medianMs(n, [&](int i) {
            doc.apply(setValuePatch(doc.json(), "/objects/0/name", "renamed_" + std::to_string(i)));
        });
        std::printf("scene %s (%zu bytes of canonical JSON)\n", scene.c_str(), doc.text().size());
        std::printf("camera move: %.3f ms median of %d\n", cameraMs, n);
        std::printf("material edit: %.3f ms median of %d\n", materialMs, n);
        std::printf("light colour: %.3f ms median of %d\n", lightMs, n);
        if (objects) {
            std::printf("first object moved (%s): %.3f ms median of %d\n", firstName.c_str(),
                        firstMoveMs, n);
            std::printf("largest object moved (%s): %.3f ms median of %d\n", largestName.c_str(),
                        largestMoveMs, n);
            std::printf("a leaf of it moved (%s): %.3f ms median of %d\n", leaf.c_str(), leafMoveMs,
                        n);
        }
        std::printf("object rename (the whole scene validated): %.3f ms median of %d\n", objectMs,
                    n);
    } catch (const Error& e) {
        std::fprintf(stderr, "irt_bench_document: %s\n", e.what());
        return 1;
    }
    return 0;
}
