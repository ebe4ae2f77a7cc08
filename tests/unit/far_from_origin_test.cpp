// SPDX-License-Identifier: MIT
//
// Every bundled scene seen from far away, where rounding depends most on where a ray
// starts: the eye 10^6 away along its view, its field of view narrowed to show what it
// showed. The float ray Embree traverses with then lies far off the double one, and a
// quadric's b² − ac cancels; base and the interpolants must still agree within ε. (The
// cones' cancellation put attack_transformed.json 200× over ε from there.) Walks through
// the scenes moved far out are in reproj_random_walk_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "interp/interp_renderer.h"
#include "interp/verify.h"
#include "interp_test_util.h"
#include "render/renderer.h"
#include "scene/load.h"

namespace irt {
namespace {

/// The camera `distance` away from its target along its view, showing the same width there.
CameraDesc seenFrom(const CameraDesc& c, double distance) {
    const double near = glm::length(c.eye - c.target);
    CameraDesc far = c;
    far.eye = c.target + (c.eye - c.target) * (distance / near);
    const double half = c.fovYDeg * std::numbers::pi / 360.0;
    far.fovYDeg = 360.0 / std::numbers::pi * std::atan(std::tan(half) * near / distance);
    return far;
}

TEST(FarFromOrigin, EveryBundledSceneSeenFromFarAwayStaysWithinEpsilon) {
    int scenes = 0;
    for (const auto& entry : std::filesystem::directory_iterator(IRT_SOURCE_DIR "/scenes")) {
        if (entry.path().extension() != ".json")
            continue;
        SceneDescription d = loadScene(entry.path());
        d.camera = seenFrom(d.camera, 1e6);
        const Scene scene(d);
        InterpOptions o;
        o.epsilon = 0.1;
        o.minPixels = 4;  // small cells, many interpolated pixels at this size
        InterpRenderer renderer(scene, o);
        const Camera camera(d.camera, 160, 120);
        const InterpFrame f = renderer.render(camera, {});
        const FrameResult base = renderBase(scene, camera, {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, o.epsilon);
        EXPECT_EQ(v.violations, 0u) << entry.path().filename() << ": max ratio " << v.maxRatio;
        EXPECT_GT(f.paths[size_t(PixelPath::Interpolate)], 0u) << entry.path().filename();
        ++scenes;
    }
    EXPECT_GT(scenes, 20);
}

}  // namespace
}  // namespace irt
