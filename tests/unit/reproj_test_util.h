// SPDX-License-Identifier: MIT
//
// What the reprojection tests share: a random cell of a random object's face pair that a
// random camera, outside its front face, looks into; and the direct CPU answer to "does
// pixel (i, j)'s eye ray lie in the cell" that the reprojected polygon must reproduce.
#pragma once

#include <algorithm>
#include <optional>
#include <span>

#include "interp/reprojection.h"
#include "linetree/face_pair.h"
#include "property_util.h"
#include "render/camera.h"

namespace irt::testing {

struct RandomView {
    FacePair fp;
    RayCoords lo{}, hi{};
    Camera camera{CameraDesc{}, 1, 1};
};

inline double uniform(Rng& rng, double a, double b) {
    return a + (b - a) * rng.unit();
}

/// A random box, a camera at 1.5–4 box sizes looking at a point inside it, and a cell of
/// the face pair of that view direction around the central line, with random widths (up to
/// `maxWidth` of the root's extent per axis). Only views with the eye outside the front face.
inline RandomView randomView(Rng& rng, int width, int height, double maxWidth = 0.3) {
    for (;;) {
        const Vec3 c{uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, -3, 3)};
        const Vec3 half{uniform(rng, 0.05, 1.0), uniform(rng, 0.05, 1.0), uniform(rng, 0.05, 1.0)};
        const Bounds3 box(c - half, c + half);
        const double size = glm::length(half);
        Vec3 dir{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
        if (glm::length(dir) < 0.2)
            continue;
        dir = glm::normalize(dir);
        const Vec3 target =
            c + 0.5 * Vec3{half.x * uniform(rng, -1, 1), half.y * uniform(rng, -1, 1),
                           half.z * uniform(rng, -1, 1)};
        const Vec3 eye = target - dir * (size * uniform(rng, 1.5, 4.0));
        const auto pairs = makeFacePairs(box, 1e-3);
        const FacePair& fp = pairs[facePairIndex(target - eye)];
        if (!eyeOutsideFront(fp, eye))
            continue;
        RandomView v;
        v.fp = fp;
        CameraDesc cd;
        cd.eye = eye;
        cd.target = target;
        cd.up = std::abs(dir.y) > 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
        cd.fovYDeg = uniform(rng, 30, 80);
        v.camera = Camera(cd, width, height);
        const RayCoords x = toCoords(fp, {eye, target - eye});
        for (int i = 0; i < 4; ++i) {
            const double w = (fp.hi[i] - fp.lo[i]) * maxWidth * uniform(rng, 0.02, 1.0);
            const double off = uniform(rng, 0.0, 1.0);
            v.lo[i] = std::max(fp.lo[i], x[i] - w * off);
            v.hi[i] = std::min(fp.hi[i], x[i] + w * (1.0 - off));
        }
        return v;
    }
}

/// Whether the eye ray of pixel (i, j) lies in the cell lo..hi and travels into it.
inline bool rayInCell(const FacePair& fp, const RayCoords& lo, const RayCoords& hi,
                      const Camera& camera, int i, int j) {
    const Ray r = camera.eyeRay(i, j);
    if (!(r.dir[fp.axis] * fp.sign > 0.0))
        return false;
    const RayCoords x = toCoords(fp, r);
    for (int k = 0; k < 4; ++k)
        if (!(x[k] >= lo[k] && x[k] <= hi[k]))
            return false;
    return true;
}

/// The distance from p to the nearest edge of the polygon (infinite for an empty one).
inline double edgeDistance(const IdPolygon& poly, const Vec2& p) {
    double best = kInfinity;
    for (int k = 0; k < poly.count; ++k) {
        const Vec2 a = poly.v[k], b = poly.v[(k + 1) % poly.count];
        const Vec2 ab = b - a;
        const double len2 = glm::dot(ab, ab);
        const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
        best = std::min(best, glm::length(p - (a + t * ab)));
    }
    return best;
}

/// The centroid of the polygon's vertices.
inline Vec2 vertexCentroid(const IdPolygon& p) {
    Vec2 c(0.0);
    for (int k = 0; k < p.count; ++k) c += p.v[k];
    return p.count > 0 ? c / double(p.count) : c;
}

/// The polygon scaled about its vertex centroid by s.
inline IdPolygon scaledAboutCentroid(IdPolygon p, double s) {
    const Vec2 c = vertexCentroid(p);
    for (int k = 0; k < p.count; ++k) p.v[k] = c + (p.v[k] - c) * s;
    return p;
}

/// What IdBuffer draws, on the CPU: each polygon's id at the pixel centres it holds, a
/// later polygon over an earlier one.
inline IdImage rasterizeOnCpu(int width, int height, std::span<const IdPolygon> polygons) {
    IdImage ids(std::size_t(width) * height, 0u);
    for (const IdPolygon& p : polygons)
        for (int j = 0; j < height; ++j)
            for (int i = 0; i < width; ++i)
                if (polygonContains(p, {i + 0.5, j + 0.5}))
                    ids[std::size_t(j) * width + i] = p.id;
    return ids;
}

}  // namespace irt::testing
