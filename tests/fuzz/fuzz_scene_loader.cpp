// SPDX-License-Identifier: MIT
//
// libFuzzer target for the scene loader. Any input must either load or throw irt::Error;
// a crash, sanitizer report, hang or other exception is a bug. A scene that loads must
// also survive the writer: sceneToJson must not throw, and the text it gives must load
// back to the same description and write back to the same bytes.
//
// Build with the `fuzz` preset; seed it from tests/data/good_scenes and bad_scenes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene/load.h"
#include "scene/save.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string_view text(reinterpret_cast<const char*>(data), size);
    irt::SceneDescription scene;
    try {
        scene = irt::parseScene(text, "fuzz.json");
    } catch (const irt::Error&) {
        return 0;
    }
    std::string saved = irt::sceneToJson(scene);
    irt::SceneDescription again = irt::parseScene(saved, "fuzz.json");
    if (!(again == scene) || irt::sceneToJson(again) != saved)
        __builtin_trap();
    return 0;
}
