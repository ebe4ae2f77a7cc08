// SPDX-License-Identifier: MIT
// The eye-ray convention of the scene format, and cameras along a path.
#include <cmath>

#include <gtest/gtest.h>

#include "render/camera.h"
#include "render/camera_path.h"

namespace irt {
namespace {

TEST(Camera, CentreRayLooksAtTarget) {
    CameraDesc d;
    d.eye = {1, 2, 3};
    d.target = {1, 2, -7};
    d.fovYDeg = 60;
    const Camera cam(d, 2, 2);
    const Ray r = cam.eyeRay(1.0, 1.0);  // image centre
    EXPECT_NEAR(r.dir.x, 0, 1e-12);
    EXPECT_NEAR(r.dir.y, 0, 1e-12);
    EXPECT_NEAR(r.dir.z, -1, 1e-12);
    EXPECT_EQ(r.origin, d.eye);
}

TEST(Camera, PixelCentresFollowTheFormula) {
    CameraDesc d;
    d.eye = {0, 0, 0};
    d.target = {0, 0, -1};
    d.fovYDeg = 90;  // h = 1
    const int W = 40, H = 20;
    const Camera cam(d, W, H);
    for (int j = 0; j < H; j += 7) {
        for (int i = 0; i < W; i += 9) {
            const Vec3 want = glm::normalize(
                Vec3((2 * (i + 0.5) / W - 1) * double(W) / H, 1 - 2 * (j + 0.5) / H, -1));
            const Vec3 got = cam.eyeRay(i, j).dir;
            EXPECT_NEAR(got.x, want.x, 1e-12);
            EXPECT_NEAR(got.y, want.y, 1e-12);
            EXPECT_NEAR(got.z, want.z, 1e-12);
        }
    }
    // i counts from the left, j from the top.
    EXPECT_LT(cam.eyeRay(0, 0).dir.x, 0);
    EXPECT_GT(cam.eyeRay(0, 0).dir.y, 0);
}

TEST(Camera, VerticalFieldOfViewIsFull) {
    CameraDesc d;
    d.eye = {0, 0, 0};
    d.target = {0, 0, -1};
    d.fovYDeg = 40;
    const Camera cam(d, 100, 100);
    const Ray top = cam.eyeRay(50.0, 0.0);  // top edge of the image
    EXPECT_NEAR(std::atan2(top.dir.y, -top.dir.z) * 180 / M_PI, 20.0, 1e-9);
}

TEST(Camera, ProjectInvertsEyeRay) {
    CameraDesc d;
    d.eye = {1, 2, 3};
    d.target = {-2, 0.5, -4};
    d.up = {0.1, 1, 0};
    d.fovYDeg = 55;
    const Camera cam(d, 320, 200);
    for (double x : {0.0, 13.25, 160.0, 319.5}) {
        for (double y : {0.0, 77.5, 199.0}) {
            Vec2 back;
            ASSERT_TRUE(cam.project(cam.eyeRay(x, y).at(7.5), &back));
            EXPECT_NEAR(back.x, x, 1e-9);
            EXPECT_NEAR(back.y, y, 1e-9);
        }
    }
    Vec2 ignored;
    EXPECT_FALSE(cam.project(d.eye - (d.target - d.eye), &ignored));  // behind the eye
}

TEST(Camera, RejectsDegenerateFrames) {
    CameraDesc d;
    d.eye = {0, 0, 0};
    d.target = {0, 5, 0};  // looking along up
    EXPECT_ANY_THROW(Camera(d, 10, 10));
    d.target = d.eye;
    EXPECT_ANY_THROW(Camera(d, 10, 10));
}

TEST(CameraPath, AKeyframeWithoutUpTurnsTowardsTheSceneCamerasUp) {
    // Only the first keyframe gives an up. The frames between turn from it to the scene
    // camera's, which the second keyframe has: no jump in roll on reaching it.
    PathDesc path;
    path.name = "roll";
    path.keyframes.push_back({0.0, {0, 0, 5}, {0, 0, 0}, Vec3{1, 0, 0}});
    path.keyframes.push_back({1.0, {0, 0, 4}, {0, 0, 0}, std::nullopt});
    CameraDesc base;
    base.up = {0, 1, 0};
    EXPECT_EQ(cameraOnPath(path, base, 0.0).up, Vec3(1, 0, 0));
    EXPECT_EQ(cameraOnPath(path, base, 0.5).up, Vec3(0.5, 0.5, 0));
    EXPECT_EQ(cameraOnPath(path, base, 1.0).up, base.up);
    // And the other way round.
    std::swap(path.keyframes[0].up, path.keyframes[1].up);
    EXPECT_EQ(cameraOnPath(path, base, 0.25).up, Vec3(0.25, 0.75, 0));
}

TEST(CameraPath, AViewAlongUpBetweenKeyframesTakesTheKeyframesScreenUp) {
    // The eye passes straight over the target: the middle frame looks along the default
    // up. Both keyframes are valid, and so must every frame between them be. (Found by an
    // adversarial hunt: irt walk stopped in the middle of the path.)
    PathDesc path;
    path.name = "over";
    path.keyframes.push_back({0.0, {0, 3, 2}, {0, 0, 0}, std::nullopt});
    path.keyframes.push_back({2.0, {0, 3, -2}, {0, 0, 0}, std::nullopt});
    const CameraDesc base;
    const CameraDesc middle = cameraOnPath(path, base, 1.0);
    EXPECT_NO_THROW(Camera(middle, 8, 8));
    // The screen's up there is the first keyframe's, made perpendicular to the view: -z.
    const Camera c(middle, 8, 8);
    const Ray top = c.eyeRay(4.0, 0.0), bottom = c.eyeRay(4.0, 8.0);
    EXPECT_LT(top.dir.z, bottom.dir.z);
    EXPECT_NEAR(top.dir.x, 0.0, 1e-12);
    // Frames off the singular one keep the interpolated up, as before.
    EXPECT_EQ(cameraOnPath(path, base, 0.5).up, base.up);
}

}  // namespace
}  // namespace irt
