// SPDX-License-Identifier: MIT
//
// The `irt` subcommands: each registers its flags on the CLI11 app and runs from the
// parsed values.
#pragma once

#include <string>

#include <CLI/App.hpp>

namespace irt::cli {

struct RenderArgs {
    std::string scene;
    std::string view;
    std::string size;
    int threads = 0;
    std::string out;
    std::string stats;
    std::string mode = "base";
    bool allowOutsidePaths = false;
    bool quiet = false;
};
void addRenderCommand(CLI::App& app, RenderArgs& args);
int runRender(const RenderArgs& args);

struct ValidateArgs {
    std::string scene;
    bool allowOutsidePaths = false;
};
void addValidateCommand(CLI::App& app, ValidateArgs& args);
int runValidate(const ValidateArgs& args);

}  // namespace irt::cli
