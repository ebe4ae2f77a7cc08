// SPDX-License-Identifier: MIT
//
// What the scene loader's tests share.
#pragma once

#include <exception>

#include <gtest/gtest.h>

#include "util/error.h"

namespace irt::testing {

/// Runs f, which must throw SceneError, and returns the error.
template <class F>
SceneError sceneErrorOf(F&& f) {
    try {
        f();
    } catch (const SceneError& e) {
        return e;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "threw something other than SceneError: " << e.what();
        throw;
    }
    ADD_FAILURE() << "did not throw";
    return SceneError({}, "", 0, 0, "did not throw");
}

}  // namespace irt::testing
