// SPDX-License-Identifier: MIT
#include "interp/texture_bound.h"

#include <algorithm>
#include <cmath>

namespace irt {

std::optional<std::array<long, 2>> checkAround(const Texture& checker, const Vec2& uv) {
    // A check's column depends on u alone and its row on v alone: two opposite corners of
    // the padded box cover all four.
    const Vec2 pad = kUvRoundingPad * (glm::abs(uv) + Vec2(1.0));
    const std::array<long, 2> check = checker.checkIndex(uv - pad);
    if (checker.checkIndex(uv + pad) != check)
        return std::nullopt;
    return check;
}

std::optional<UvMap> planarUvMap(const Shape& shape, int faceIndex, const FaceGeometry& face) {
    Vec3 c(0.0);
    Vec3 e1, e2;
    if (face.kind == FaceGeometry::Kind::ConvexPolygon) {
        for (const Vec3& v : face.vertices) c += v;
        c /= double(face.vertices.size());
        e1 = 0.5 * (face.vertices[0] - c);
        e2 = 0.5 * (face.vertices[1] - c);
    } else if (face.kind == FaceGeometry::Kind::Disk) {
        c = face.center;
        const Vec3 n = face.normal;
        const Vec3 t = std::abs(n.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
        e1 = 0.5 * face.radius * glm::normalize(glm::cross(n, t));
        e2 = 0.5 * face.radius * glm::normalize(glm::cross(n, e1));
    } else {
        return std::nullopt;
    }
    const double size = std::max(glm::length(e1), glm::length(e2));
    auto uvAt = [&](const Vec3& q, Vec2* uv) {
        const Ray ray{q + face.normal * size, -face.normal};
        SurfaceHit h;
        if (!shape.intersect(ray, 0.0, 4.0 * size, &h) || h.face != faceIndex)
            return false;
        shape.finishHit(ray, &h);
        *uv = h.uv;
        return true;
    };
    Vec2 uc, u1, u2;
    if (!uvAt(c, &uc) || !uvAt(c + e1, &u1) || !uvAt(c + e2, &u2))
        return std::nullopt;
    const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
    const double det = g11 * g22 - g12 * g12;
    if (!(det > 1e-6 * g11 * g22))
        return std::nullopt;
    // Dual basis: d1·e1 = 1, d1·e2 = 0, d2·e1 = 0, d2·e2 = 1, both in the plane.
    const Vec3 d1 = (g22 * e1 - g12 * e2) / det;
    const Vec3 d2 = (g11 * e2 - g12 * e1) / det;
    UvMap m;
    m.c = c;
    m.uv0 = uc;
    m.gu = (u1.x - uc.x) * d1 + (u2.x - uc.x) * d2;
    m.gv = (u1.y - uc.y) * d1 + (u2.y - uc.y) * d2;
    m.normal = face.normal;
    return m;
}

std::optional<TexelStats> texelStats(const Texture& tex, const Interval& u, const Interval& v) {
    const int w = tex.width(), h = tex.height();
    // lookup(): x = u·w − 0.5 and y = (1 − v)·h − 0.5, blending texels ⌊x⌋, ⌊x⌋+1 (and y).
    const double x0 = std::floor(u.lower() * w - 0.5), x1 = std::floor(u.upper() * w - 0.5) + 1;
    const double y0 = std::floor((1.0 - v.upper()) * h - 0.5);
    const double y1 = std::floor((1.0 - v.lower()) * h - 0.5) + 1;
    if (!std::isfinite(x0) || !std::isfinite(x1) || !std::isfinite(y0) || !std::isfinite(y1) ||
        (x1 - x0 + 1) * (y1 - y0 + 1) > 4096)
        return std::nullopt;
    TexelStats s;
    for (int y = int(y0); y <= int(y1); ++y)
        for (int x = int(x0); x <= int(x1); ++x) {
            const Color c = tex.texel(x, y);
            s.lo = glm::min(s.lo, c);
            s.hi = glm::max(s.hi, c);
        }
    return s;
}

TextureBound boundTexture(const TextureBoundParts& parts, const Texture& tex, const Color& tint) {
    TextureBound out;
    // The texture anywhere in the cell's (u,v) range: a checker's two colours, or the
    // texels that range reaches.
    std::optional<TexelStats> st;
    if (tex.isChecker()) {
        const auto& c = tex.checkerColors();
        st = TexelStats{glm::min(c[0], c[1]), glm::max(c[0], c[1])};
    } else {
        st = texelStats(tex, Interval(parts.u[0], parts.u[1]), Interval(parts.v[0], parts.v[1]));
    }
    if (!st) {
        out.reason = SlowReason::Nonlinearity;
        out.detail = "texture region too large";
        return out;
    }
    for (int ch = 0; ch < 3; ++ch) {
        const Interval t(tint[ch]);
        const Interval e = t * Interval(st->hi[ch]) * parts.wError[ch] + parts.sError[ch];
        out.error[ch] = e.upper();
        // T·W over T ∈ [lo, hi] and W ≥ wLower: lo·wLower when wLower ≥ 0, but hi·wLower
        // when the linear interval's lower end of W dips below 0.
        out.lower[ch] =
            (t * Interval(st->lo[ch], st->hi[ch]) * Interval(parts.wLower[ch]) + parts.sLower[ch])
                .lower();
        for (int i = 0; i < 4; ++i)
            out.axisError[i] = std::max({out.axisError[i], parts.sAxis[ch][i],
                                         (t * st->hi[ch] * parts.wAxis[ch][i]).upper()});
    }
    out.ok = true;
    return out;
}

}  // namespace irt
