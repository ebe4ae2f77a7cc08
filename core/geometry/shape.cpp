// SPDX-License-Identifier: MIT
//
// Shape (geometry/shape.h): building each primitive in its canonical local space, its
// world bounds, and the dispatch of intersection and surface queries to the per-primitive
// code in quadrics.cpp and planar.cpp.
//
// A world ray is taken to local space by the inverse transform without normalising its
// direction, so t means the same in both spaces and a hit needs no conversion back.
#include "geometry/shape.h"

#include <cmath>
#include <numbers>

#include "geometry/shape_detail.h"
#include "util/error.h"

namespace irt {

namespace {

bool isFinite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void require(bool ok, const char* what) {
    if (!ok)
        throw Error(what);
}

/// Two unit vectors that make (e1, e2, a) a right-handed orthonormal frame for unit a
/// (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
void orthonormalBasis(const Vec3& a, Vec3* e1, Vec3* e2) {
    const double sign = std::copysign(1.0, a.z);
    const double p = -1.0 / (sign + a.z);
    const double q = a.x * a.y * p;
    *e1 = {1.0 + sign * a.x * a.x * p, sign * q, -sign * a.x};
    *e2 = {q, sign + a.y * a.y * p, -a.y};
}

/// The map local → world that sends the local axes to s_i·e_i (e_i orthonormal) and the
/// local origin to `origin`, with its exact inverse.
Transform frame(const Vec3& e1, const Vec3& e2, const Vec3& e3, const Vec3& s, const Vec3& origin) {
    glm::dmat4 m(1.0), inv(1.0);
    const Vec3 e[3] = {e1, e2, e3};
    for (int i = 0; i < 3; ++i) {
        m[i] = glm::dvec4(e[i] * s[i], 0.0);
        for (int j = 0; j < 3; ++j) inv[j][i] = e[i][j] / s[i];  // row i = e_i / s_i
        inv[3][i] = -glm::dot(e[i], origin) / s[i];
    }
    m[3] = glm::dvec4(origin, 1.0);
    return Transform(m, inv);
}

/// Frame with its z axis along the unit vector `axis`.
Transform axisFrame(const Vec3& axis, const Vec3& s, const Vec3& origin) {
    Vec3 e1, e2;
    orthonormalBasis(axis, &e1, &e2);
    return frame(e1, e2, axis, s, origin);
}

/// The box around a circle of radius r about the local z axis at height z.
Bounds3 circleBounds(const Transform& toWorld, double z, double r) {
    const Vec3 c = toWorld.point({0.0, 0.0, z});
    const Vec3 u = toWorld.vector({r, 0.0, 0.0});
    const Vec3 v = toWorld.vector({0.0, r, 0.0});
    const Vec3 half = glm::sqrt(u * u + v * v);
    return {c - half, c + half};
}

/// Local point and vector of a world point and vector, by the inverse matrix.
Vec3 localPoint(const glm::dmat4& inv, const Vec3& p) {
    return Vec3(inv[0]) * p.x + Vec3(inv[1]) * p.y + Vec3(inv[2]) * p.z + Vec3(inv[3]);
}
Vec3 localVector(const glm::dmat4& inv, const Vec3& v) {
    return Vec3(inv[0]) * v.x + Vec3(inv[1]) * v.y + Vec3(inv[2]) * v.z;
}

}  // namespace

Shape Shape::make(const ShapeDesc& desc, const Transform& objectToWorld) {
    Shape s;
    if (const auto* sphere = std::get_if<SphereDesc>(&desc)) {
        require(isFinite(sphere->center) && std::isfinite(sphere->radius),
                "sphere has a non-finite value");
        require(sphere->radius > 0.0, "sphere radius must be positive");
        s.kind_ = Kind::Sphere;
        s.toWorld_ = objectToWorld *
                     frame({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, Vec3(sphere->radius), sphere->center);
    } else if (const auto* box = std::get_if<BoxDesc>(&desc)) {
        require(isFinite(box->min) && isFinite(box->max), "box has a non-finite value");
        require(box->min.x < box->max.x && box->min.y < box->max.y && box->min.z < box->max.z,
                "box min must be below max on every axis");
        s.kind_ = Kind::Box;
        s.toWorld_ = objectToWorld;
        s.box_ = Bounds3(box->min, box->max);
    } else if (const auto* cyl = std::get_if<CylinderDesc>(&desc)) {
        require(isFinite(cyl->base) && isFinite(cyl->top) && std::isfinite(cyl->radius),
                "cylinder has a non-finite value");
        require(cyl->radius > 0.0, "cylinder radius must be positive");
        const double h = glm::length(cyl->top - cyl->base);
        require(h > 0.0, "cylinder base and top must differ");
        s.kind_ = Kind::Cylinder;
        s.toWorld_ = objectToWorld * axisFrame((cyl->top - cyl->base) / h,
                                               {cyl->radius, cyl->radius, h}, cyl->base);
    } else if (const auto* cone = std::get_if<ConeDesc>(&desc)) {
        require(isFinite(cone->base) && isFinite(cone->top) && std::isfinite(cone->radius) &&
                    std::isfinite(cone->topRadius),
                "cone has a non-finite value");
        require(cone->radius > 0.0, "cone radius must be positive");
        require(cone->topRadius >= 0.0, "cone topRadius must not be negative");
        const double h = glm::length(cone->top - cone->base);
        require(h > 0.0, "cone base and top must differ");
        s.kind_ = Kind::Cone;
        s.param_ = cone->topRadius / cone->radius;
        s.toWorld_ = objectToWorld * axisFrame((cone->top - cone->base) / h,
                                               {cone->radius, cone->radius, h}, cone->base);
    } else if (const auto* disk = std::get_if<DiskDesc>(&desc)) {
        require(isFinite(disk->center) && isFinite(disk->normal) && std::isfinite(disk->radius),
                "disk has a non-finite value");
        require(disk->radius > 0.0, "disk radius must be positive");
        const double len = glm::length(disk->normal);
        require(len > 0.0, "disk normal must not be zero");
        s.kind_ = Kind::Disk;
        s.toWorld_ = objectToWorld *
                     axisFrame(disk->normal / len, {disk->radius, disk->radius, 1.0}, disk->center);
    } else if (const auto* poly = std::get_if<PolygonDesc>(&desc)) {
        s.kind_ = Kind::Polygon;
        s.makePolygon(poly->vertices, objectToWorld);
    } else {
        throw Error("Shape::make needs a primitive, not a CSG node or group");
    }
    return s;
}

void Shape::makePolygon(const std::vector<Vec3>& vertices, const Transform& objectToWorld) {
    const size_t n = vertices.size();
    require(n >= 3, "polygon needs at least 3 vertices");
    double extent = 0.0;
    for (const Vec3& v : vertices) {
        require(isFinite(v), "polygon has a non-finite vertex");
        extent = std::max(extent, glm::length(v - vertices[0]));
    }
    // Newell's normal: its direction follows the winding, its length is twice the area.
    Vec3 normal(0.0);
    for (size_t i = 0; i < n; ++i) {
        const Vec3& a = vertices[i];
        const Vec3& b = vertices[(i + 1) % n];
        require(glm::length(b - a) > 1e-12 * extent, "polygon has coincident vertices");
        normal += glm::cross(a, b);
    }
    const double area2 = glm::length(normal);
    require(area2 > 1e-12 * extent * extent, "polygon has no area");
    const Vec3 e3 = normal / area2;
    Vec3 e1 = vertices[1] - vertices[0];
    e1 = glm::normalize(e1 - glm::dot(e1, e3) * e3);
    const Vec3 e2 = glm::cross(e3, e1);

    polygon_.clear();
    box_ = Bounds3();
    for (const Vec3& v : vertices) {
        const Vec3 r = v - vertices[0];
        require(std::abs(glm::dot(r, e3)) <= 1e-6 * extent, "polygon is not planar");
        const Vec3 local(glm::dot(r, e1), glm::dot(r, e2), 0.0);
        polygon_.push_back(local);
        box_.extend(local);
    }
    // Convex and simple, in time linear in the vertices (a polygon of 200 000 took 27 s
    // with every vertex tested against every edge): every corner turns left, a straight one
    // within rounding, and the boundary goes around once (a star, whose corners all turn
    // left, goes around twice or more).
    const double tol = 1e-9 * extent * extent;
    double turning = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const Vec3 in = polygon_[i] - polygon_[(i + n - 1) % n];
        const Vec3 out = polygon_[(i + 1) % n] - polygon_[i];
        const double cross = in.x * out.y - in.y * out.x;
        require(cross >= -tol, "polygon is not convex");
        turning += std::atan2(cross, in.x * out.x + in.y * out.y);
    }
    require(turning < 3.0 * std::numbers::pi, "polygon is not convex");
    toWorld_ = objectToWorld * frame(e1, e2, e3, Vec3(1.0), vertices[0]);
}

int Shape::faceCount() const {
    switch (kind_) {
        case Kind::Box:
            return 6;
        case Kind::Cylinder:
            return 3;
        case Kind::Cone:
            return param_ > 0.0 ? 3 : 2;
        default:
            return 1;
    }
}

Bounds3 Shape::worldBounds() const {
    switch (kind_) {
        case Kind::Sphere: {
            // The ellipsoid M·S²: half-extent along world axis i is |row i of M|.
            const glm::dmat4& m = toWorld_.matrix();
            Vec3 half;
            for (int i = 0; i < 3; ++i)
                half[i] = std::sqrt(m[0][i] * m[0][i] + m[1][i] * m[1][i] + m[2][i] * m[2][i]);
            const Vec3 c(m[3]);
            return {c - half, c + half};
        }
        case Kind::Box:
            return toWorld_.bounds(box_);
        case Kind::Cylinder:
        case Kind::Cone: {
            // Convex hull of the two rims: the union of their (exact) boxes.
            Bounds3 b = circleBounds(toWorld_, 0.0, 1.0);
            b.extend(circleBounds(toWorld_, 1.0, kind_ == Kind::Cone ? param_ : 1.0));
            return b;
        }
        case Kind::Disk:
            return circleBounds(toWorld_, 0.0, 1.0);
        case Kind::Polygon: {
            Bounds3 b;
            for (const Vec3& v : polygon_) b.extend(toWorld_.point(v));
            return b;
        }
    }
    return {};
}

bool Shape::localSpan(const Vec3& o, const Vec3& d, detail::LineSpan* s) const {
    switch (kind_) {
        case Kind::Sphere:
            return detail::sphereSpan(o, d, s);
        case Kind::Box:
            return detail::boxSpan(box_, o, d, s);
        case Kind::Cylinder:
            return detail::coneSpan(1.0, o, d, s);
        case Kind::Cone:
            return detail::coneSpan(param_, o, d, s);
        default:
            return false;
    }
}

bool Shape::intersect(const Ray& worldRay, double tmin, double tmax, SurfaceHit* hit) const {
    const glm::dmat4& inv = toWorld_.inverseMatrix();
    const Vec3 o = localPoint(inv, worldRay.origin);
    const Vec3 d = localVector(inv, worldRay.dir);
    double t = 0.0;
    int face = 0;
    if (isSolid()) {
        detail::LineSpan s;
        if (!localSpan(o, d, &s))
            return false;
        if (s.t0 > tmin && s.t0 < tmax) {
            t = s.t0;
            face = s.f0;
        } else if (s.t1 > tmin && s.t1 < tmax) {
            t = s.t1;
            face = s.f1;
        } else {
            return false;
        }
    } else {
        if (!detail::planeHit(o, d, tmin, tmax, &t))
            return false;
        const double x = o.x + t * d.x, y = o.y + t * d.y;
        if (kind_ == Kind::Disk ? x * x + y * y > 1.0 : !detail::insidePolygon(polygon_, x, y))
            return false;
    }
    hit->t = t;
    hit->face = face;
    hit->leaf = 0;
    return true;
}

bool Shape::occluded(const Ray& worldRay, double tmin, double tmax) const {
    SurfaceHit hit;
    return intersect(worldRay, tmin, tmax, &hit);
}

bool Shape::span(const Ray& worldRay, SolidSpan* span) const {
    const glm::dmat4& inv = toWorld_.inverseMatrix();
    detail::LineSpan s;
    if (!localSpan(localPoint(inv, worldRay.origin), localVector(inv, worldRay.dir), &s))
        return false;
    *span = SolidSpan{s.t0, s.t1, s.f0, s.f1, 0, 0};
    return true;
}

void Shape::finishHit(const Ray& worldRay, SurfaceHit* hit) const {
    const glm::dmat4& inv = toWorld_.inverseMatrix();
    const Vec3 p = localPoint(inv, worldRay.origin) + hit->t * localVector(inv, worldRay.dir);
    Vec3 n(0.0, 0.0, 1.0);
    switch (kind_) {
        case Kind::Sphere:
            detail::sphereSurface(p, &n, &hit->uv);
            break;
        case Kind::Box:
            detail::boxSurface(box_, hit->face, p, &n, &hit->uv);
            break;
        case Kind::Cylinder:
            detail::coneSurface(1.0, hit->face, p, &n, &hit->uv);
            break;
        case Kind::Cone:
            detail::coneSurface(param_, hit->face, p, &n, &hit->uv);
            break;
        case Kind::Disk:
            hit->uv = {std::clamp(0.5 * (p.x + 1.0), 0.0, 1.0),
                       std::clamp(0.5 * (p.y + 1.0), 0.0, 1.0)};
            break;
        case Kind::Polygon: {
            const Vec3 size = box_.diagonal();
            hit->uv = {std::clamp((p.x - box_.lo.x) / size.x, 0.0, 1.0),
                       std::clamp((p.y - box_.lo.y) / size.y, 0.0, 1.0)};
            break;
        }
    }
    hit->p = worldRay.at(hit->t);
    hit->n = glm::normalize(toWorld_.normal(n));
}

}  // namespace irt
