// SPDX-License-Identifier: MIT
//
// `irt`: the command line. A thin layer over irt_core: it parses flags (CLI11), loads the
// scene, runs the renderer and prints. Every core error is caught here and printed as one
// message with a non-zero exit status; nothing escapes as a crash.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <new>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "commands.h"
#include "util/allocator.h"
#include "util/error.h"

int main(int argc, char** argv) {
    irt::keepFreedFrameMemory();
    using namespace irt::cli;
    CLI::App app{"irt: the interpolant ray tracer (Bala, Dorsey & Teller 1999)", "irt"};
    app.set_version_flag("--version", std::string("irt 0.1.0"));
    app.require_subcommand(1);
    app.fallthrough(false);

    RenderArgs render;
    addRenderCommand(app, render);
    WalkArgs walk;
    addWalkCommand(app, walk);
    ReplayArgs replay;
    addReplayCommand(app, replay);
    ValidateArgs validate;
    addValidateCommand(app, validate);

    // CLI11 would call a mistyped command "A subcommand is required".
    const std::vector<CLI::App*> commands = app.get_subcommands([](CLI::App*) { return true; });
    if (argc > 1 && argv[1][0] != '-' &&
        std::none_of(commands.begin(), commands.end(),
                     [&](CLI::App* c) { return c->check_name(argv[1]); })) {
        std::string names;
        for (const CLI::App* c : commands) names += (names.empty() ? "" : ", ") + c->get_name();
        std::cerr << "irt: unknown command '" << argv[1] << "' (commands: " << names
                  << ")\n(run 'irt --help' for usage)\n";
        return kBadInput;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "irt: " << e.what() << "\n(run 'irt --help' for usage)\n";
        return kBadInput;
    }

    // A render keeps what it finished when stopped; a validation has nothing to keep, and
    // one that caught the signal would go on to call the scene valid. So the signal ends
    // `validate` as it ends any program.
    if (!app.got_subcommand("validate"))
        stopOnInterrupt();
    const int status = [&]() -> int {
        try {
            if (app.got_subcommand("render"))
                return runRender(render);
            if (app.got_subcommand("walk"))
                return runWalk(walk);
            if (app.got_subcommand("replay"))
                return runReplay(replay);
            if (app.got_subcommand("validate"))
                return runValidate(validate);
        } catch (const UsageError& e) {
            std::cerr << "irt: " << e.message << "\n";
            return kBadInput;
        } catch (const irt::SceneError& e) {
            std::cerr << "irt: " << e.what() << "\n";
            return kBadInput;
        } catch (const irt::Error& e) {
            std::cerr << "irt: " << e.what() << "\n";
            return kFailure;
        } catch (const std::bad_alloc&) {
            std::cerr << "irt: out of memory: try a smaller --size, or --memory-limit for the "
                         "interpolant cache\n";
            return kFailure;
        } catch (const std::exception& e) {
            std::cerr << "irt: internal error: " << e.what() << "\n";
            return kFailure;
        }
        return kBadInput;
    }();
    // Output that could not be written (a full disk) is a failure too, not a silent success.
    std::cout.flush();
    if (std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout) {
        std::cerr << "irt: cannot write to standard output\n";
        return status == 0 ? kFailure : status;
    }
    return status;
}
