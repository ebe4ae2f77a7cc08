// SPDX-License-Identifier: MIT
//
// Reprojection geometry (SPEC 5): the clipped back face, projected and clipped to the
// image, covers exactly the pixels whose eye rays lie in the cell (up to pixel centres
// within rounding of its edges), and only eyes outside the front face reproject.
#include <gtest/gtest.h>

#include "interp/reprojection.h"
#include "reproj_test_util.h"

namespace irt {
namespace {

using testing::edgeDistance;
using testing::randomView;
using testing::rayInCell;
using testing::Rng;

TEST(ReprojGeometry, CellCoversExactlyThePixelsWhoseRaysLieInIt) {
    Rng rng(4242);
    const int w = 64, h = 48;
    std::uint64_t covered = 0, nearEdge = 0, views = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const auto v = randomView(rng, w, h);
        const auto face = reprojectedFace(v.fp, v.lo, v.hi, v.camera.eye());
        const IdPolygon poly = face ? pixelPolygon(*face, v.camera, 1) : IdPolygon{};
        bool any = false;
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                const Vec2 centre{i + 0.5, j + 0.5};
                const bool direct = rayInCell(v.fp, v.lo, v.hi, v.camera, i, j);
                const bool drawn = polygonContains(poly, centre);
                if (direct != drawn) {
                    // Only rounding on an edge may disagree.
                    ASSERT_LT(edgeDistance(poly, centre), 1e-6)
                        << "trial " << trial << " pixel " << i << "," << j << " direct " << direct;
                    ++nearEdge;
                }
                covered += direct;
                any |= direct;
            }
        views += any;
    }
    // The property is only worth something if cells cover pixels, partly.
    EXPECT_GT(views, 300u);
    EXPECT_GT(covered, 5000u);
    EXPECT_LT(nearEdge, 50u);
}

TEST(ReprojGeometry, OnlyEyesOutsideTheFrontFaceReproject) {
    const auto pairs = makeFacePairs(Bounds3({-1, -1, -1}, {1, 1, 1}), 1e-3);
    const FacePair& fp = pairs[4];  // +z: front face at z = −1, back at +1
    const RayCoords lo = fp.lo, hi = fp.hi;
    EXPECT_TRUE(eyeOutsideFront(fp, {0, 0, -3}));
    EXPECT_TRUE(reprojectedFace(fp, lo, hi, {0, 0, -3}).has_value());
    EXPECT_FALSE(eyeOutsideFront(fp, {0, 0, -1}));  // on the front plane
    EXPECT_FALSE(reprojectedFace(fp, lo, hi, {0, 0, -1}).has_value());
    EXPECT_FALSE(reprojectedFace(fp, lo, hi, {0, 0, 0}).has_value());  // between the planes
    EXPECT_FALSE(reprojectedFace(fp, lo, hi, {0, 0, 3}).has_value());  // behind the back
    const auto& minus = pairs[5];                                      // −z: front face at z = +1
    EXPECT_TRUE(eyeOutsideFront(minus, {0, 0, 3}));
    EXPECT_FALSE(eyeOutsideFront(minus, {0, 0, -3}));
}

TEST(ReprojGeometry, FaceBehindTheCameraIsNotDrawn) {
    const auto pairs = makeFacePairs(Bounds3({-1, -1, -1}, {1, 1, 1}), 1e-3);
    const FacePair& fp = pairs[4];
    CameraDesc cd;
    cd.eye = {0, 0, -3};
    cd.target = {0, 0, -6};  // looking away from the box
    cd.fovYDeg = 60;
    const Camera camera(cd, 32, 24);
    const auto face = reprojectedFace(fp, fp.lo, fp.hi, cd.eye);
    ASSERT_TRUE(face.has_value());
    EXPECT_EQ(pixelPolygon(*face, camera, 1).count, 0);
}

TEST(ReprojGeometry, FaceAcrossTheEyePlaneIsClippedNotDropped) {
    // A wide cell seen by a camera looking along it: part of its back face is behind the
    // camera, and the part in front must still give exactly its pixels.
    const auto pairs = makeFacePairs(Bounds3({-1, -0.01, -1}, {1, 0.01, 1}), 1e-3);
    const FacePair& fp = pairs[3];  // −y: rays going down onto a floor
    CameraDesc cd;
    cd.eye = {0, 0.5, 0};
    cd.target = {0, 0.2, -1};
    cd.fovYDeg = 70;
    const int w = 48, h = 36;
    const Camera camera(cd, w, h);
    const auto face = reprojectedFace(fp, fp.lo, fp.hi, cd.eye);
    ASSERT_TRUE(face.has_value());
    const IdPolygon poly = pixelPolygon(*face, camera, 1);
    ASSERT_GE(poly.count, 3);
    int covered = 0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const Vec2 c{i + 0.5, j + 0.5};
            const bool direct = testing::rayInCell(fp, fp.lo, fp.hi, camera, i, j);
            if (direct != polygonContains(poly, c)) {
                EXPECT_LT(edgeDistance(poly, c), 1e-6) << i << "," << j;
            }
            covered += direct;
        }
    EXPECT_GT(covered, w * h / 4);
    EXPECT_LT(covered, w * h);
}

}  // namespace
}  // namespace irt
