// SPDX-License-Identifier: MIT
//
// Adaptive shaft culling (SPEC 5): a face with any other object in the hull of the eye and
// the face is never kept, whatever the clustering; the cell's own object never culls it;
// clustering keeps exactly what culling each face alone keeps, with fewer shaft tests; the
// section of the eye's pyramid at a cell's hit plane holds each of its eye rays up to there.
#include <gtest/gtest.h>

#include "interp/reprojection.h"
#include "reproj_test_util.h"

namespace irt {
namespace {

using testing::RandomView;
using testing::randomView;
using testing::rayInCell;
using testing::Rng;
using testing::uniform;

/// A flat face on the plane z = 0 (a +z face pair's back face), object `object`.
CullItem faceAt(const FacePair* fp, int object, double x0, double y0, double size) {
    return {object, fp, Bounds3({x0, y0, 0.0}, {x0 + size, y0 + size, 0.0})};
}

TEST(ReprojShaft, AnOccluderInTheShaftAlwaysFails) {
    Rng rng(7);
    FacePair fp;  // +z, the default
    for (int trial = 0; trial < 20000; ++trial) {
        const Vec3 eye{uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -6, -1)};
        const int n = 1 + int(rng() % 12);
        std::vector<CullItem> items;
        for (int k = 0; k < n; ++k)
            items.push_back(
                faceAt(&fp, 0, uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, 0.01, 0.5)));
        // The occluder: a small box around a point of the segment from the eye to a random
        // point of a random face.
        const int hit = int(rng() % n);
        const Bounds3& f = items[hit].box;
        const Vec3 q{uniform(rng, f.lo.x, f.hi.x), uniform(rng, f.lo.y, f.hi.y), 0.0};
        const Vec3 p = eye + (q - eye) * uniform(rng, 0.02, 0.98);
        const double r = uniform(rng, 1e-6, 0.05);
        std::vector<Bounds3> boxes{Bounds3({-3, -3, 0.0}, {3, 3, 0.1}),  // the faces' object
                                   Bounds3(p - Vec3(r), p + Vec3(r))};
        const ObjectBvh bvh{std::span<const Bounds3>(boxes)};
        std::vector<CullPiece> pieces;
        const auto keep = cullAdaptive(bvh, eye, items, nullptr, &pieces, 4);
        ASSERT_FALSE(keep[hit]) << "trial " << trial;
        // Nor may any piece of the face that the segment to q passes through be kept.
        for (const CullPiece& piece : pieces) {
            if (piece.item == hit) {
                ASSERT_FALSE(piece.box.contains(q)) << "trial " << trial;
            }
        }
        const auto each = cullEach(bvh, eye, items, nullptr);
        ASSERT_FALSE(each[hit]);
    }
}

TEST(ReprojShaft, OwnObjectNeverCulls) {
    FacePair fp;
    std::vector<Bounds3> boxes{Bounds3({-3, -3, -0.5}, {3, 3, 0.1})};  // the eye's view of o
    const ObjectBvh bvh{std::span<const Bounds3>(boxes)};
    std::vector<CullItem> items{faceAt(&fp, 0, 0, 0, 1), faceAt(&fp, 0, 1, 1, 1)};
    CullStats st;
    const auto keep = cullAdaptive(bvh, {0.5, 0.5, -4}, items, &st);
    EXPECT_TRUE(keep[0] && keep[1]);
    EXPECT_EQ(st.shaftTests, 1u);  // one cluster
    EXPECT_EQ(st.accepted, 2u);
}

TEST(ReprojShaft, HullTestIsExactOnSeparatedAndTouchingBoxes) {
    const Vec3 eye{0, 0, -4};
    const Bounds3 face({-1, -1, 0}, {1, 1, 0});
    // Inside the pyramid, on its side, beside it (but inside its bounding box), behind it.
    EXPECT_TRUE(hullMayMeetBox(eye, face, Bounds3({-0.1, -0.1, -2}, {0.1, 0.1, -1.9})));
    EXPECT_TRUE(hullMayMeetBox(eye, face, Bounds3({0.5, 0.5, -2}, {0.6, 0.6, -1.9})));
    EXPECT_FALSE(hullMayMeetBox(eye, face, Bounds3({0.8, 0.8, -3}, {0.95, 0.95, -2.9})));
    EXPECT_FALSE(hullMayMeetBox(eye, face, Bounds3({-0.1, -0.1, 0.1}, {0.1, 0.1, 0.2})));
    // A box corner just inside the side plane x = (z + 4)/4 at z = -2 (x = 0.5).
    EXPECT_TRUE(hullMayMeetBox(eye, face, Bounds3({0.4999, -0.1, -2.1}, {0.7, 0.1, -2})));
    EXPECT_FALSE(hullMayMeetBox(eye, face, Bounds3({0.5001, -0.1, -2.1}, {0.7, 0.1, -2})));
}

TEST(ReprojShaft, ClusteringKeepsWhatSingleCullsKeepWithFewerTests) {
    Rng rng(11);
    FacePair fp;
    std::uint64_t adaptiveTests = 0, eachTests = 0, kept = 0, culled = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const Vec3 eye{uniform(rng, -1, 1), uniform(rng, -1, 1), -5};
        // Two objects' faces on a grid, sorted by object then face pair.
        std::vector<CullItem> items;
        for (int object = 0; object < 2; ++object)
            for (int gx = 0; gx < 8; ++gx)
                for (int gy = 0; gy < 8; ++gy)
                    items.push_back(
                        faceAt(&fp, object, -2.5 + 0.25 * gx + 3 * object, -1 + 0.25 * gy, 0.25));
        std::vector<Bounds3> boxes{Bounds3({-2.5, -1, 0}, {-0.5, 1, 0.1}),
                                   Bounds3({0.5, -1, 0}, {2.5, 1, 0.1})};
        const Vec3 p{uniform(rng, -2.5, 2.5), uniform(rng, -1, 1), uniform(rng, -4.5, -0.5)};
        boxes.push_back(Bounds3(p - Vec3(0.02), p + Vec3(0.02)));
        const ObjectBvh bvh{std::span<const Bounds3>(boxes)};
        CullStats a, e;
        const auto keepA = cullAdaptive(bvh, eye, items, &a);
        const auto keepE = cullEach(bvh, eye, items, &e);
        for (size_t i = 0; i < items.size(); ++i) {
            // Brute force: the face's own shaft against every other object's box.
            bool blocked = false;
            for (int o = 0; o < int(boxes.size()); ++o)
                blocked |=
                    o != items[i].object && hullMayMeetBox(eye, items[i].box, bvh.objectBounds(o));
            ASSERT_EQ(bool(keepE[i]), !blocked);
            ASSERT_EQ(keepA[i], keepE[i]) << "trial " << trial << " item " << i;
            kept += keepA[i];
            culled += !keepA[i];
        }
        EXPECT_EQ(a.accepted + a.rejected, items.size());
        adaptiveTests += a.shaftTests;
        eachTests += e.shaftTests;
    }
    EXPECT_GT(kept, 0u);
    EXPECT_GT(culled, 0u);
    // One small occluder: most clusters are clear, so clustering saves most of the tests.
    EXPECT_LT(2 * adaptiveTests, eachTests);
}

TEST(ReprojShaft, SectionHoldsEachEyeRayOfTheCellUpToTheHitPlane) {
    Rng rng(19);
    int checked = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const RandomView v = randomView(rng, 48, 36);
        const Vec3 eye = v.camera.eye();
        const auto face = reprojectedFace(v.fp, v.lo, v.hi, eye);
        if (!face)
            continue;
        const double plane = v.fp.front + (v.fp.back - v.fp.front) * uniform(rng, 0.0, 0.999);
        const CullSection sec = cullSection(v.fp, *face, eye, plane);
        ASSERT_GT(sec.scale, 0.0);
        ASSERT_LT(sec.scale, 1.0);
        for (int j = 0; j < 36; ++j)
            for (int i = 0; i < 48; ++i) {
                if (!rayInCell(v.fp, v.lo, v.hi, v.camera, i, j))
                    continue;
                // Where the eye ray crosses the plane: every hit before it lies on the
                // segment from the eye to there, inside the hull of the eye and the box.
                const Ray r = v.camera.eyeRay(i, j);
                const Vec3 p = r.at((plane - eye[v.fp.axis]) / r.dir[v.fp.axis]);
                ASSERT_TRUE(sec.box.contains(p)) << "trial " << trial << " pixel " << i << "," << j;
                ++checked;
            }
        // Planes the eye rays do not reach before the back plane: the face's own box.
        Bounds3 faceBox;
        for (const Vec3& q : *face) faceBox.extend(q);
        for (const double far : {kInfinity, v.fp.back + (v.fp.back - v.fp.front),
                                 eye[v.fp.axis] - (v.fp.back - v.fp.front)}) {
            const CullSection none = cullSection(v.fp, *face, eye, far);
            EXPECT_EQ(none.scale, 1.0);
            EXPECT_EQ(none.box.lo, faceBox.lo);
            EXPECT_EQ(none.box.hi, faceBox.hi);
        }
    }
    EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace irt
