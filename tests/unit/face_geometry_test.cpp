// SPDX-License-Identifier: MIT
// Shape::faceGeometry describes exactly the face that intersect() reports: every hit on a
// described face lies on it, with the same normal, and non-round shapes are not described.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "geometry/shape.h"

namespace irt {
namespace {

bool insideFace(const FaceGeometry& g, const Vec3& p, double tol) {
    switch (g.kind) {
        case FaceGeometry::Kind::Sphere:
            return std::abs(glm::length(p - g.center) - g.radius) <= tol;
        case FaceGeometry::Kind::Disk:
            return std::abs(glm::dot(p - g.center, g.normal)) <= tol &&
                   glm::length(p - g.center) <= g.radius + tol;
        case FaceGeometry::Kind::Ellipse: {
            const Vec3 l = g.toWorld.inverse().point(p);
            return std::abs(glm::dot(p - g.center, g.normal)) <= tol &&
                   std::abs(l.z - g.localZ) <= tol && std::hypot(l.x, l.y) <= g.localRadius + tol;
        }
        case FaceGeometry::Kind::LocalQuadric: {
            const Vec3 l = g.toWorld.inverse().point(p);
            const double rho = std::hypot(l.x, l.y);
            switch (g.quadric) {
                case FaceGeometry::Quadric::Sphere:
                    return std::abs(glm::length(l) - 1.0) <= tol;
                case FaceGeometry::Quadric::Cylinder:
                    return std::abs(rho - 1.0) <= tol && l.z >= -tol && l.z <= 1.0 + tol;
                case FaceGeometry::Quadric::Cone:
                    return std::abs(rho - (1.0 + (g.coneParam - 1.0) * l.z)) <= tol &&
                           l.z >= -tol && l.z <= 1.0 + tol;
            }
            return false;
        }
        case FaceGeometry::Kind::ConvexPolygon: {
            const size_t n = g.vertices.size();
            if (std::abs(glm::dot(p - g.vertices[0], g.normal)) > tol)
                return false;
            for (size_t i = 0; i < n; ++i) {
                const Vec3 e = g.vertices[(i + 1) % n] - g.vertices[i];
                if (glm::dot(glm::cross(e, p - g.vertices[i]), g.normal) < -tol)
                    return false;
            }
            return true;
        }
    }
    return false;
}

void checkHitsLieOnDescribedFaces(const Shape& shape, int expectDescribed) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    const Bounds3 b = shape.worldBounds();
    int described = 0, hits = 0;
    for (int f = 0; f < shape.faceCount(); ++f) described += shape.faceGeometry(f).has_value();
    EXPECT_EQ(described, expectDescribed);
    for (int trial = 0; trial < 20000; ++trial) {
        const Vec3 target = b.center() + 0.6 * b.diagonal() * Vec3(u(rng), u(rng), u(rng));
        const Vec3 origin = b.center() + 3.0 * glm::length(b.diagonal()) *
                                             glm::normalize(Vec3(u(rng), u(rng), u(rng)));
        const Ray ray{origin, target - origin};
        SurfaceHit hit;
        if (!shape.intersect(ray, 0, kInfinity, &hit))
            continue;
        shape.finishHit(ray, &hit);
        const auto g = shape.faceGeometry(hit.face);
        if (!g)
            continue;
        ++hits;
        const double tol = 1e-9 * glm::length(b.diagonal());
        EXPECT_TRUE(insideFace(*g, hit.p, tol)) << "face " << hit.face;
        if (g->isPlanar()) {
            EXPECT_NEAR(glm::dot(g->normal, hit.n), 1.0, 1e-9);
        }
        EXPECT_TRUE(Bounds3(g->bounds.lo - Vec3(tol), g->bounds.hi + Vec3(tol)).contains(hit.p));
        if (g->solidFace || !g->isPlanar()) {
            EXPECT_LT(glm::dot(hit.n, ray.dir), 0.0);  // entered from outside
        }
    }
    EXPECT_GT(hits, 1000);
}

TEST(FaceGeometry, RotatedScaledBoxFacesAreParallelograms) {
    TransformDesc t;
    t.rotateDeg = {20, 35, -10};
    t.scale = {1.0, 2.5, 0.4};
    t.translate = {1, -2, 3};
    checkHitsLieOnDescribedFaces(
        Shape::make(BoxDesc{{-1, 0, -2}, {1, 1, 2}}, Transform::fromDesc(t)), 6);
}

TEST(FaceGeometry, UniformlyScaledSphereIsRound) {
    TransformDesc t;
    t.rotateDeg = {10, 20, 30};
    t.scale = Vec3(2.0);
    checkHitsLieOnDescribedFaces(Shape::make(SphereDesc{{1, 2, 3}, 0.5}, Transform::fromDesc(t)),
                                 1);
    t.scale = {2.0, 1.0, 1.0};
    const Shape ellipsoid = Shape::make(SphereDesc{{1, 2, 3}, 0.5}, Transform::fromDesc(t));
    EXPECT_EQ(ellipsoid.faceGeometry(0)->kind, FaceGeometry::Kind::LocalQuadric);
    checkHitsLieOnDescribedFaces(ellipsoid, 1);
}

TEST(FaceGeometry, ShearedSphereIsNotRound) {
    // x ⊥ y and y ⊥ z with equal lengths, but z sheared towards x: an ellipsoid.
    glm::dmat4 m(1.0);
    m[2] = glm::dvec4(std::sqrt(0.5), 0.0, std::sqrt(0.5), 0.0);
    const Shape s = Shape::make(SphereDesc{{0, 0, 0}, 1.0}, Transform(m));
    EXPECT_EQ(s.faceGeometry(0)->kind, FaceGeometry::Kind::LocalQuadric);
    checkHitsLieOnDescribedFaces(s, 1);
}

TEST(FaceGeometry, CylinderCapsAreDisksAndTheSideIsALocalQuadric) {
    checkHitsLieOnDescribedFaces(
        Shape::make(CylinderDesc{{0, 0, 0}, {1, 2, 0.5}, 0.7}, Transform()), 3);
    checkHitsLieOnDescribedFaces(Shape::make(ConeDesc{{0, 0, 0}, {0, 1, 0}, 1.0, 0.4}, Transform()),
                                 3);
    checkHitsLieOnDescribedFaces(Shape::make(ConeDesc{{0, 0, 0}, {0, 1, 0}, 1.0, 0.0}, Transform()),
                                 2);
    // Non-uniformly scaled: elliptic caps.
    TransformDesc t;
    t.rotateDeg = {30, -20, 50};
    t.scale = {2.0, 0.5, 1.3};
    const Shape squashed =
        Shape::make(CylinderDesc{{0, 0, 0}, {0.3, 0.2, 1.0}, 0.7}, Transform::fromDesc(t));
    EXPECT_EQ(squashed.faceGeometry(1)->kind, FaceGeometry::Kind::Ellipse);
    checkHitsLieOnDescribedFaces(squashed, 3);
    checkHitsLieOnDescribedFaces(
        Shape::make(ConeDesc{{0, 0, 0}, {0, 1, 0}, 1.0, 0.4}, Transform::fromDesc(t)), 3);
}

TEST(FaceGeometry, PolygonAndDisk) {
    PolygonDesc pentagon;
    for (int i = 0; i < 5; ++i) {
        const double a = 2 * M_PI * i / 5;
        pentagon.vertices.push_back({std::cos(a), 0.3 * std::cos(a) + 0.2, std::sin(a)});
    }
    checkHitsLieOnDescribedFaces(Shape::make(pentagon, Transform()), 1);
    checkHitsLieOnDescribedFaces(Shape::make(DiskDesc{{0, 1, 0}, {1, 1, 0}, 2.0}, Transform()), 1);
    TransformDesc squash;
    squash.scale = {1.0, 1.0, 0.5};
    const Shape ellipse =
        Shape::make(DiskDesc{{0, 0, 0}, {0, 1, 0}, 1.0}, Transform::fromDesc(squash));
    EXPECT_EQ(ellipse.faceGeometry(0)->kind, FaceGeometry::Kind::Ellipse);
    checkHitsLieOnDescribedFaces(ellipse, 1);
}

}  // namespace
}  // namespace irt
