// SPDX-License-Identifier: MIT
//
// Shape::faceGeometry: the shape of one face, for the interval machinery. Planar faces are
// described in world space: an affine map keeps polygons polygons, and a circle stays a
// circle (Disk) where the map is a similarity on its plane, else it is an Ellipse, tested in
// local space. A sphere stays round (Sphere) under a similarity; any other sphere, and the
// curved side of every cylinder and cone, is a LocalQuadric: its canonical local surface
// with the shape's transform.
#include <algorithm>
#include <cmath>

#include "geometry/shape.h"

namespace irt {
namespace {

/// Whether the linear map takes the local vectors a and b to orthogonal vectors of equal
/// length (a similarity on their plane); `scale` receives that length.
bool similarOn(const Transform& t, const Vec3& a, const Vec3& b, double* scale) {
    const Vec3 ta = t.vector(a), tb = t.vector(b);
    const double la = glm::length(ta), lb = glm::length(tb);
    *scale = la;
    return std::abs(la - lb) <= 1e-12 * la && std::abs(glm::dot(ta, tb)) <= 1e-12 * la * lb;
}

/// The cap or disk of local radius r in the plane z: a Disk where the world shape is a
/// circle, else an Ellipse.
FaceGeometry disk(const Transform& t, double z, double r, const Vec3& localNormal, bool solid) {
    FaceGeometry g;
    g.center = t.point({0, 0, z});
    g.normal = glm::normalize(t.normal(localNormal));
    g.solidFace = solid;
    double s = 0.0;
    if (similarOn(t, {1, 0, 0}, {0, 1, 0}, &s)) {
        g.kind = FaceGeometry::Kind::Disk;
        g.radius = r * s;
        return g;
    }
    g.kind = FaceGeometry::Kind::Ellipse;
    // |M(x, y, 0)| ≤ |x|·|M e1| + |y|·|M e2| ≤ r·(|M e1| + |M e2|) on the circle.
    g.radius = r * (glm::length(t.vector({1, 0, 0})) + glm::length(t.vector({0, 1, 0})));
    g.localRadius = r;
    g.localZ = z;
    g.toWorld = t;
    return g;
}

FaceGeometry localQuadric(const Transform& t, FaceGeometry::Quadric q, double param) {
    FaceGeometry g;
    g.kind = FaceGeometry::Kind::LocalQuadric;
    g.quadric = q;
    g.coneParam = param;
    g.toWorld = t;
    return g;
}

}  // namespace

std::optional<FaceGeometry> Shape::faceGeometry(int face) const {
    if (face < 0 || face >= faceCount())
        return std::nullopt;
    std::optional<FaceGeometry> g;
    switch (kind_) {
        case Kind::Sphere: {
            // Round only when the three axes map to orthogonal vectors of equal length (all
            // three pairs: x ⊥ y and y ⊥ z alone allow a shear of z towards x).
            double s = 0.0, s2 = 0.0, s3 = 0.0;
            if (!similarOn(toWorld_, {1, 0, 0}, {0, 1, 0}, &s) ||
                !similarOn(toWorld_, {0, 1, 0}, {0, 0, 1}, &s2) ||
                !similarOn(toWorld_, {1, 0, 0}, {0, 0, 1}, &s3)) {
                g = localQuadric(toWorld_, FaceGeometry::Quadric::Sphere, 1.0);
                break;
            }
            g.emplace();
            g->kind = FaceGeometry::Kind::Sphere;
            g->center = toWorld_.point(Vec3(0.0));
            g->radius = s;
            break;
        }
        case Kind::Box: {
            const int axis = face / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
            const bool upper = face % 2 == 1;
            Vec3 localNormal(0.0);
            localNormal[axis] = upper ? 1.0 : -1.0;
            g.emplace();
            g->kind = FaceGeometry::Kind::ConvexPolygon;
            g->solidFace = true;
            g->normal = glm::normalize(toWorld_.normal(localNormal));
            const double uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (const auto& c : uv) {
                Vec3 p;
                p[axis] = upper ? box_.hi[axis] : box_.lo[axis];
                p[u] = c[0] > 0 ? box_.hi[u] : box_.lo[u];
                p[v] = c[1] > 0 ? box_.hi[v] : box_.lo[v];
                g->vertices.push_back(toWorld_.point(p));
            }
            // Counter-clockwise seen from outside.
            const Vec3 winding =
                glm::cross(g->vertices[1] - g->vertices[0], g->vertices[2] - g->vertices[1]);
            if (glm::dot(winding, g->normal) < 0)
                std::swap(g->vertices[1], g->vertices[3]);
            break;
        }
        case Kind::Polygon: {
            g.emplace();
            g->kind = FaceGeometry::Kind::ConvexPolygon;
            g->normal = glm::normalize(toWorld_.normal({0, 0, 1}));
            for (const Vec3& p : polygon_) g->vertices.push_back(toWorld_.point(p));
            const Vec3 winding =
                glm::cross(g->vertices[1] - g->vertices[0], g->vertices[2] - g->vertices[1]);
            if (glm::dot(winding, g->normal) < 0)
                std::reverse(g->vertices.begin(), g->vertices.end());
            break;
        }
        case Kind::Disk:
            g = disk(toWorld_, 0.0, 1.0, {0, 0, 1}, false);
            break;
        case Kind::Cylinder:
        case Kind::Cone: {
            const bool cone = kind_ == Kind::Cone;
            if (face == 0) {
                g = localQuadric(
                    toWorld_, cone ? FaceGeometry::Quadric::Cone : FaceGeometry::Quadric::Cylinder,
                    cone ? param_ : 1.0);
                break;
            }
            const bool top = face == 2;
            const double r = top ? (cone ? param_ : 1.0) : 1.0;
            g = disk(toWorld_, top ? 1.0 : 0.0, r, {0, 0, top ? 1.0 : -1.0}, true);
            break;
        }
    }
    if (g)
        g->bounds = worldBounds();
    return g;
}

}  // namespace irt
