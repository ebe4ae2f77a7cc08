// SPDX-License-Identifier: MIT
//
// Transform: the scene file's order of scale, rotations and translation, exact inverses,
// normals by the inverse transpose, and boxes around transformed boxes.
#include <cmath>

#include <glm/matrix.hpp>

#include "geometry/transform.h"
#include "geometry_test_util.h"
#include "util/error.h"

namespace irt {
namespace {

using test::transformOf;

TEST(GeometryTransform, IdentityByDefault) {
    const Transform t;
    EXPECT_TRUE(t.isIdentity());
    EXPECT_VEC_NEAR(t.point({1, 2, 3}), Vec3(1, 2, 3), 0.0);
    EXPECT_FALSE(Transform::translate({1, 0, 0}).isIdentity());
}

TEST(GeometryTransform, ScaleThenRotateThenTranslate) {
    // (1,0,0) scaled by 2 in x → (2,0,0), rotated 90° about z → (0,2,0), moved → (1,2,0).
    const Transform t = transformOf({1, 0, 0}, {0, 0, 90}, {2, 1, 1});
    EXPECT_VEC_NEAR(t.point({1, 0, 0}), Vec3(1, 2, 0), 1e-12);
    // Vectors ignore the translation.
    EXPECT_VEC_NEAR(t.vector({1, 0, 0}), Vec3(0, 2, 0), 1e-12);
}

TEST(GeometryTransform, RotatesAboutXFirst) {
    // Rx(90) takes +y to +z, then Ry(90) takes +z to +x. The other order would give +z.
    const Transform t = transformOf({0, 0, 0}, {90, 90, 0}, {1, 1, 1});
    EXPECT_VEC_NEAR(t.point({0, 1, 0}), Vec3(1, 0, 0), 1e-12);
    // Right-handed rotations: Rx(90) y → z, Ry(90) z → x, Rz(90) x → y.
    EXPECT_VEC_NEAR(transformOf({}, {90, 0, 0}, {1, 1, 1}).point({0, 1, 0}), Vec3(0, 0, 1), 1e-12);
    EXPECT_VEC_NEAR(transformOf({}, {0, 90, 0}, {1, 1, 1}).point({0, 0, 1}), Vec3(1, 0, 0), 1e-12);
    EXPECT_VEC_NEAR(transformOf({}, {0, 0, 90}, {1, 1, 1}).point({1, 0, 0}), Vec3(0, 1, 0), 1e-12);
}

// Found by fuzzing: 1e308° times π overflowed, and cos(inf) made the box NaN, so the base
// tracer drew nothing and the linetrees refused it. An angle is its remainder of whole turns.
TEST(GeometryTransform, AHugeAngleIsItsRemainderOfWholeTurns) {
    EXPECT_VEC_NEAR(transformOf({}, {0, 0, 3600090}, {1, 1, 1}).point({1, 0, 0}), Vec3(0, 1, 0),
                    1e-12);
    for (const double deg : {1e308, -1e308, 1.7e308}) {
        const Transform huge = transformOf({}, {deg, deg, deg}, {1, 1, 1});
        const double turn = std::fmod(deg, 360.0);
        const Transform same = transformOf({}, {turn, turn, turn}, {1, 1, 1});
        EXPECT_VEC_NEAR(huge.point({1, 2, 3}), same.point({1, 2, 3}), 0.0);
        EXPECT_VEC_NEAR(huge.inverse().point(huge.point({1, 2, 3})), Vec3(1, 2, 3), 1e-12);
    }
}

TEST(GeometryTransform, InverseUndoesAndComposes) {
    std::mt19937_64 rng(7);
    for (int i = 0; i < 200; ++i) {
        const Transform a =
            transformOf(test::uniformVec(rng, -5, 5), test::uniformVec(rng, -180, 180),
                        test::uniformVec(rng, 0.2, 3.0));
        const Transform b =
            transformOf(test::uniformVec(rng, -5, 5), test::uniformVec(rng, -180, 180),
                        -test::uniformVec(rng, 0.2, 3.0));  // mirrored
        const Vec3 p = test::uniformVec(rng, -10, 10);
        EXPECT_VEC_NEAR(a.inverse().point(a.point(p)), p, 1e-10);
        EXPECT_VEC_NEAR((a * b).point(p), a.point(b.point(p)), 1e-10);
        EXPECT_VEC_NEAR((a * b).inverse().point((a * b).point(p)), p, 1e-9);
        // The stored inverse agrees with a general inversion.
        const glm::dmat4 inv = glm::inverse(a.matrix());
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) EXPECT_NEAR(a.inverseMatrix()[c][r], inv[c][r], 1e-10);
        // The constructor from a matrix finds the same inverse.
        const Transform m(a.matrix());
        EXPECT_VEC_NEAR(m.inverse().point(a.point(p)), p, 1e-10);
    }
}

TEST(GeometryTransform, NormalsStayPerpendicularUnderNonUniformScale) {
    const Transform t = transformOf({1, 2, 3}, {20, -35, 50}, {3, 0.5, 1.5});
    // The plane x + y = 0 has normal (1,1,0) and tangents (1,-1,0), (0,0,1).
    const Vec3 n = t.normal({1, 1, 0});
    EXPECT_NEAR(glm::dot(n, t.vector({1, -1, 0})), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(n, t.vector({0, 0, 1})), 0.0, 1e-12);
    // And on the same side as the image of a vector that leaves the plane along +n.
    EXPECT_GT(glm::dot(n, t.vector({1, 1, 0})), 0.0);
    // A normal is not transformed like a vector once the scale is not uniform.
    EXPECT_GT(glm::length(glm::normalize(n) - glm::normalize(t.vector({1, 1, 0}))), 0.1);
}

TEST(GeometryTransform, BoundsOfRotatedBox) {
    const Transform t = transformOf({1, 0, 0}, {0, 0, 45}, {1, 1, 1});
    const Bounds3 b = t.bounds(Bounds3(Vec3(-1), Vec3(1)));
    const double s = std::sqrt(2.0);
    EXPECT_VEC_NEAR(b.lo, Vec3(1 - s, -s, -1), 1e-12);
    EXPECT_VEC_NEAR(b.hi, Vec3(1 + s, s, 1), 1e-12);
    EXPECT_TRUE(t.bounds(Bounds3()).isEmpty());
}

TEST(GeometryTransform, RefusesSingularTransforms) {
    EXPECT_THROW(transformOf({}, {}, {1, 0, 1}), Error);
    glm::dmat4 m(1.0);
    m[1] = m[0];  // two equal columns
    EXPECT_THROW(Transform{m}, Error);
    TransformDesc d;
    d.translate.x = std::nan("");
    EXPECT_THROW(Transform::fromDesc(d), Error);
}

}  // namespace
}  // namespace irt
