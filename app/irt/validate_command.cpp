// SPDX-License-Identifier: MIT
//
// `irt validate`: checks a scene file (parsing, every rule of docs/scene-format.md, and a
// build of the render structures, which reads the textures) and prints a summary.
#include <cstdio>
#include <map>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "commands.h"
#include "render/scene.h"
#include "scene/load.h"

namespace irt::cli {
namespace {

struct Tally {
    std::map<std::string, int> primitives;  ///< by type name
    int csg = 0;
    int groups = 0;
};

const char* shapeName(const ShapeDesc& s) {
    static constexpr const char* kNames[] = {"sphere", "box",     "cylinder", "cone",
                                             "disk",   "polygon", "csg",      "group"};
    return kNames[s.index()];
}

void count(const ObjectDesc& o, Tally& t) {
    if (o.isGroup())
        ++t.groups;
    else if (o.isCsg())
        ++t.csg;
    else
        ++t.primitives[shapeName(o.shape)];
    for (const ObjectDesc& c : o.children) count(c, t);
}

}  // namespace

void addValidateCommand(CLI::App& app, ValidateArgs& args) {
    CLI::App* cmd = app.add_subcommand("validate", "Check a scene file and summarise it");
    cmd->add_option("SCENE", args.scene, "Scene file (.json)")->required()->check(nonEmpty());
    cmd->add_flag("--allow-outside-paths", args.allowOutsidePaths,
                  "Let the scene read texture files outside its own folder tree");
}

int runValidate(const ValidateArgs& args) {
    LoadOptions load;
    load.allowOutsidePaths = args.allowOutsidePaths;
    const SceneDescription desc = loadScene(args.scene, load);
    const Scene scene(desc);

    Tally t;
    for (const ObjectDesc& o : desc.objects) count(o, t);
    int points = 0;
    for (const LightDesc& l : desc.lights) points += l.type == LightDesc::Type::Point;
    std::string byType;
    for (const auto& [name, n] : t.primitives)
        byType += (byType.empty() ? "" : ", ") + std::to_string(n) + " " + name;

    std::printf("%s: valid irt scene\n", args.scene.c_str());
    std::printf(
        "  objects:     %zu render objects (%zu top-level entries, %d groups, %d CSG trees)\n",
        scene.objects().size(), desc.objects.size(), t.groups, t.csg);
    std::printf("  primitives:  %d (%s)\n", scene.primitiveCount(), byType.c_str());
    std::printf("  lights:      %zu (%d point, %zu directional)\n", desc.lights.size(), points,
                desc.lights.size() - points);
    std::printf("  materials:   %zu\n", desc.materials.size());
    std::printf("  textures:    %zu\n", desc.textures.size());
    std::printf("  annotations: %zu\n", desc.annotations.size());
    auto names = [](const auto& list) {
        std::string s;
        for (const auto& item : list) s += (s.empty() ? " (" : ", ") + item.name;
        return s.empty() ? s : s + ")";
    };
    std::printf("  views:       %zu%s\n", desc.views.size(), names(desc.views).c_str());
    std::printf("  paths:       %zu%s\n", desc.paths.size(), names(desc.paths).c_str());
    std::printf("  image:       %dx%d, epsilon %g, max depth %d\n", desc.settings.width,
                desc.settings.height, desc.settings.epsilon, desc.settings.maxDepth);
    return kOk;
}

}  // namespace irt::cli
