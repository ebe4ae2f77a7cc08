// SPDX-License-Identifier: MIT
//
// Shape::faceGeometry: the world shape of one face, for the interval machinery. A face is
// described only where its world shape is exactly a convex polygon, a circle or a sphere:
// an affine map keeps polygons polygons, but turns circles and spheres into ellipses and
// ellipsoids unless it is a similarity on them.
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

std::optional<FaceGeometry> disk(const Transform& t, double z, double r, const Vec3& localNormal,
                                 bool solid) {
    double s = 0.0;
    if (!similarOn(t, {1, 0, 0}, {0, 1, 0}, &s))
        return std::nullopt;
    FaceGeometry g;
    g.kind = FaceGeometry::Kind::Disk;
    g.center = t.point({0, 0, z});
    g.radius = r * s;
    g.normal = glm::normalize(t.normal(localNormal));
    g.solidFace = solid;
    return g;
}

}  // namespace

std::optional<FaceGeometry> Shape::faceGeometry(int face) const {
    if (face < 0 || face >= faceCount())
        return std::nullopt;
    switch (kind_) {
        case Kind::Sphere: {
            double s = 0.0, s2 = 0.0;
            if (!similarOn(toWorld_, {1, 0, 0}, {0, 1, 0}, &s) ||
                !similarOn(toWorld_, {0, 1, 0}, {0, 0, 1}, &s2))
                return std::nullopt;
            FaceGeometry g;
            g.kind = FaceGeometry::Kind::Sphere;
            g.center = toWorld_.point(Vec3(0.0));
            g.radius = s;
            return g;
        }
        case Kind::Box: {
            const int axis = face / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
            const bool upper = face % 2 == 1;
            Vec3 localNormal(0.0);
            localNormal[axis] = upper ? 1.0 : -1.0;
            FaceGeometry g;
            g.kind = FaceGeometry::Kind::ConvexPolygon;
            g.solidFace = true;
            g.normal = glm::normalize(toWorld_.normal(localNormal));
            const double uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (const auto& c : uv) {
                Vec3 p;
                p[axis] = upper ? box_.hi[axis] : box_.lo[axis];
                p[u] = c[0] > 0 ? box_.hi[u] : box_.lo[u];
                p[v] = c[1] > 0 ? box_.hi[v] : box_.lo[v];
                g.vertices.push_back(toWorld_.point(p));
            }
            // Counter-clockwise seen from outside.
            const Vec3 winding =
                glm::cross(g.vertices[1] - g.vertices[0], g.vertices[2] - g.vertices[1]);
            if (glm::dot(winding, g.normal) < 0)
                std::swap(g.vertices[1], g.vertices[3]);
            return g;
        }
        case Kind::Polygon: {
            FaceGeometry g;
            g.kind = FaceGeometry::Kind::ConvexPolygon;
            g.normal = glm::normalize(toWorld_.normal({0, 0, 1}));
            for (const Vec3& p : polygon_) g.vertices.push_back(toWorld_.point(p));
            const Vec3 winding =
                glm::cross(g.vertices[1] - g.vertices[0], g.vertices[2] - g.vertices[1]);
            if (glm::dot(winding, g.normal) < 0)
                std::reverse(g.vertices.begin(), g.vertices.end());
            return g;
        }
        case Kind::Disk:
            return disk(toWorld_, 0.0, 1.0, {0, 0, 1}, false);
        case Kind::Cylinder:
        case Kind::Cone: {
            if (face == 0)
                return std::nullopt;  // the curved side
            const bool top = face == 2;
            const double r = top ? (kind_ == Kind::Cone ? param_ : 1.0) : 1.0;
            return disk(toWorld_, top ? 1.0 : 0.0, r, {0, 0, top ? 1.0 : -1.0}, true);
        }
    }
    return std::nullopt;
}

}  // namespace irt
