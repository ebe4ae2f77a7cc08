// SPDX-License-Identifier: MIT
#include "interp/reprojection.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "geometry/polygon_clip.h"
#include "interp/cell_footprint.h"
#include "util/parallel.h"

namespace irt {

bool eyeOutsideFront(const FacePair& fp, const Vec3& eye) {
    return fp.sign > 0 ? eye[fp.axis] < fp.front : eye[fp.axis] > fp.front;
}

std::optional<std::array<Vec3, 4>> reprojectedFace(const FacePair& fp, const RayCoords& lo,
                                                   const RayCoords& hi, const Vec3& eye,
                                                   bool betweenPlanes) {
    if (!eyeOutsideFront(fp, eye) && !(betweenPlanes && eyeBeforeBack(fp, eye)))
        return std::nullopt;
    return clippedBackFace(fp, lo, hi, eye);
}

std::optional<Bounds3> behindEye(const FacePair& fp, const std::array<Vec3, 4>& face,
                                 const Vec3& eye) {
    if (eyeOutsideFront(fp, eye))
        return std::nullopt;
    const double ek = eye[fp.axis];
    if (ek == fp.front)
        return Bounds3(eye, eye);  // every line through the eye crosses the front plane there
    // The line through the eye and back-plane point q crosses the front plane at
    // eye + (q − eye)·s, s = (front − ek)/(back − ek) < 0; the corners map to the corners.
    const double s = (fp.front - ek) / (fp.back - ek);
    Bounds3 box;
    for (const Vec3& q : face) {
        Vec3 p = eye + (q - eye) * s;
        p[fp.axis] = fp.front;
        box.extend(p);
    }
    // Rounding of the map: grow by a relative 1e-9 of the coordinates' magnitude.
    const double m = 1e-9 * (1.0 + glm::length(glm::max(glm::abs(box.lo), glm::abs(box.hi))));
    box.lo -= Vec3(m);
    box.hi += Vec3(m);
    return box;
}

CullSection cullSection(const FacePair& fp, const std::array<Vec3, 4>& face, const Vec3& eye,
                        double plane) {
    CullSection out;
    const double ek = eye[fp.axis];
    const double toPlane = (plane - ek) * fp.sign, toBack = (fp.back - ek) * fp.sign;
    if (!(std::isfinite(plane) && toPlane > 0.0 && toPlane < toBack)) {
        for (const Vec3& q : face) out.box.extend(q);
        return out;
    }
    out.scale = toPlane / toBack;
    for (const Vec3& q : face) {
        Vec3 p = eye + (q - eye) * out.scale;
        p[fp.axis] = plane;
        out.box.extend(p);
    }
    // Rounding of the map: grow by a relative 1e-9 of the coordinates' magnitude.
    const double m =
        1e-9 * (1.0 + glm::length(glm::max(glm::abs(out.box.lo), glm::abs(out.box.hi))));
    out.box.lo -= Vec3(m);
    out.box.hi += Vec3(m);
    return out;
}

IdPolygon pixelPolygon(const std::array<Vec3, 4>& face, const Camera& camera, std::uint32_t id) {
    IdPolygon out;
    out.id = id;
    // The camera's view direction is the eye ray through the image centre (sx = sy = 0).
    const Vec3 eye = camera.eye();
    const Vec3 forward = camera.eyeRay(0.5 * camera.width(), 0.5 * camera.height()).dir;
    double far = 0.0;
    std::array<double, 4> depth;
    for (int k = 0; k < 4; ++k) {
        depth[k] = glm::dot(face[k] - eye, forward);
        far = std::max(far, glm::length(face[k] - eye));
    }
    // Keep the part in front of a near plane just off the eye: what lies closer projects
    // far outside the image unless it is within 1e-7 of the face's distance from the eye,
    // and a pixel lost there only loses the fast path.
    const double near = 1e-7 * far;
    std::array<Vec3, 8> kept;
    int n = 0;
    for (int k = 0; k < 4; ++k) {
        const int l = (k + 1) % 4;
        const bool inK = depth[k] >= near, inL = depth[l] >= near;
        if (inK)
            kept[n++] = face[k];
        if (inK != inL)
            kept[n++] = face[k] + (face[l] - face[k]) * ((depth[k] - near) / (depth[k] - depth[l]));
    }
    if (n < 3)
        return out;
    for (int k = 0; k < n; ++k)
        if (!camera.project(kept[k], &out.v[k]))
            return IdPolygon{id, 0, {}};
    const double w = camera.width(), h = camera.height();
    out.count = clipToRect(out.v, n, -1, -1, w + 1, h + 1);
    if (out.count < 3)
        out.count = 0;
    return out;
}

bool polygonContains(const IdPolygon& polygon, const Vec2& p) {
    if (polygon.count < 3)
        return false;
    bool pos = false, neg = false;
    for (int k = 0; k < polygon.count; ++k) {
        const Vec2& a = polygon.v[k];
        const Vec2& b = polygon.v[(k + 1) % polygon.count];
        const double c = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
        pos |= c > 0;
        neg |= c < 0;
    }
    return !(pos && neg);
}

bool hullMayMeetBox(const Vec3& p, const Bounds3& q, const Bounds3& r) {
    if (q.isEmpty() || r.isEmpty())
        return false;
    const double scale =
        1.0 +
        glm::length(glm::max(glm::max(glm::abs(q.lo), glm::abs(q.hi)),
                             glm::max(glm::max(glm::abs(r.lo), glm::abs(r.hi)), glm::abs(p))));
    const Vec3 rc = r.center(), rh = 0.5 * r.diagonal();
    // Separated along axis n when r's interval and the hull's (p and q's corners) are apart.
    auto separates = [&](const Vec3& n) {
        const double len = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
        if (!(len > 0.0))
            return false;
        const double c = glm::dot(n, rc);
        const double e = std::abs(n.x) * rh.x + std::abs(n.y) * rh.y + std::abs(n.z) * rh.z;
        double lo = glm::dot(n, p), hi = lo;
        for (int k = 0; k < 8; ++k) {
            const double d = glm::dot(n, q.corner(k));
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
        const double slack = 1e-9 * len * scale;
        return c - e > hi + slack || c + e < lo - slack;
    };
    for (int a = 0; a < 3; ++a) {
        Vec3 axis(0.0);
        axis[a] = 1.0;
        if (separates(axis))
            return false;
    }
    for (int k = 0; k < 8; ++k) {
        const Vec3 edge = q.corner(k) - p;
        for (int a = 0; a < 3; ++a) {
            Vec3 axis(0.0);
            axis[a] = 1.0;
            if (separates(glm::cross(edge, axis)))
                return false;
        }
    }
    return true;
}

namespace {

class Culler {
public:
    Culler(const ObjectBvh& bvh, const Vec3& eye, std::span<const CullItem> items, CullStats* stats,
           std::vector<CullPiece>* pieces, int pieceDepth)
        : bvh_(bvh),
          eye_(eye),
          items_(items),
          stats_(stats),
          pieces_(pieces),
          pieceDepth_(pieces ? pieceDepth : 0),
          keep_(items.size(), 0),
          order_(items.size()) {
        std::iota(order_.begin(), order_.end(), 0);
    }

    std::vector<char> adaptive() {
        for (std::size_t b = 0; b < items_.size();) {
            std::size_t e = b;
            while (e < items_.size() && items_[e].object == items_[b].object) ++e;
            if (!clear(b, e) && e - b == 1) {
                subdivide(int(b), items_[b].box, 0);
            } else if (e - b > 1 && !keep_[b]) {
                // Then per face pair, splitting on failure.
                std::size_t groups = 0;
                for (std::size_t f = b; f < e; ++groups) {
                    std::size_t g = f;
                    while (g < e && items_[g].facePair == items_[f].facePair) ++g;
                    f = g;
                }
                for (std::size_t f = b; f < e;) {
                    std::size_t g = f;
                    while (g < e && items_[g].facePair == items_[f].facePair) ++g;
                    split(f, g, groups == 1);
                    f = g;
                }
            }
            b = e;
        }
        return finish();
    }

    std::vector<char> each() {
        for (std::size_t i = 0; i < items_.size(); ++i) clear(i, i + 1);
        return finish();
    }

private:
    std::vector<char> finish() {
        stats_->rejected += std::uint64_t(std::count(keep_.begin(), keep_.end(), 0));
        return std::move(keep_);
    }

    /// Whether no object but `excluded` may meet the hull of the eye and box.
    bool clearBox(const Bounds3& box, int excluded) {
        const Shaft shaft = Shaft::between(Bounds3(eye_, eye_), box);
        ++stats_->shaftTests;
        bool blocked = false;
        bvh_.forEachCandidate(
            shaft,
            [&](int object) {
                const std::span<const Bounds3> cover = bvh_.objectCover(object);
                blocked = object != excluded &&
                          std::any_of(cover.begin(), cover.end(), [&](const Bounds3& part) {
                              return hullMayMeetBox(eye_, box, part);
                          });
                return !blocked;
            },
            &stats_->boxTests);
        return !blocked;
    }

    /// A single item whose own shaft is blocked: halves of its face, along the wider of the
    /// face pair's transverse axes, down to pieceDepth_ halvings; the eye rays through a
    /// piece are eye rays of the cell, so a clear piece is as good as a clear cell.
    void subdivide(int item, const Bounds3& box, int depth) {
        if (depth >= pieceDepth_)
            return;
        const FacePair& fp = *items_[item].facePair;
        const int axis = box.hi[fp.v] - box.lo[fp.v] > box.hi[fp.u] - box.lo[fp.u] ? fp.v : fp.u;
        const double mid = 0.5 * (box.lo[axis] + box.hi[axis]);
        Bounds3 halves[2] = {box, box};
        halves[0].hi[axis] = mid;
        halves[1].lo[axis] = mid;
        for (const Bounds3& h : halves) {
            if (clearBox(h, items_[item].object)) {
                pieces_->push_back({item, h});
                ++stats_->pieces;
            } else {
                subdivide(item, h, depth + 1);
            }
        }
    }

    /// Whether no other object may meet the shaft of order_[b, e); marks them kept if so.
    bool clear(std::size_t b, std::size_t e) {
        Bounds3 box;
        for (std::size_t i = b; i < e; ++i) box.extend(items_[order_[i]].box);
        if (!clearBox(box, items_[order_[b]].object))
            return false;
        for (std::size_t i = b; i < e; ++i) keep_[order_[i]] = 1;
        stats_->accepted += e - b;
        return true;
    }

    /// Adaptive culling of order_[b, e), one face pair; `failed`: its shaft is known blocked.
    void split(std::size_t b, std::size_t e, bool failed) {
        if (!failed && clear(b, e))
            return;
        if (e - b == 1) {
            subdivide(order_[b], items_[order_[b]].box, 0);
            return;
        }
        const FacePair& fp = *items_[order_[b]].facePair;
        double lo[2] = {kInfinity, kInfinity}, hi[2] = {-kInfinity, -kInfinity};
        for (std::size_t i = b; i < e; ++i) {
            const Vec3 c = items_[order_[i]].box.center();
            for (int t = 0; t < 2; ++t) {
                lo[t] = std::min(lo[t], c[t ? fp.v : fp.u]);
                hi[t] = std::max(hi[t], c[t ? fp.v : fp.u]);
            }
        }
        const int axis = hi[1] - lo[1] > hi[0] - lo[0] ? fp.v : fp.u;
        const std::size_t m = (b + e) / 2;
        std::nth_element(order_.begin() + std::ptrdiff_t(b), order_.begin() + std::ptrdiff_t(m),
                         order_.begin() + std::ptrdiff_t(e), [&](int x, int y) {
                             const double cx = items_[x].box.center()[axis];
                             const double cy = items_[y].box.center()[axis];
                             return cx < cy || (cx == cy && x < y);
                         });
        split(b, m, false);
        split(m, e, false);
    }

    const ObjectBvh& bvh_;
    Vec3 eye_;
    std::span<const CullItem> items_;
    CullStats* stats_;
    std::vector<CullPiece>* pieces_;
    int pieceDepth_;
    std::vector<char> keep_;
    std::vector<int> order_;
};

}  // namespace

std::vector<char> cullAdaptive(const ObjectBvh& bvh, const Vec3& eye,
                               std::span<const CullItem> items, CullStats* stats,
                               std::vector<CullPiece>* pieces, int pieceDepth) {
    // Objects are culled independently: one task per object, results joined in item order,
    // so the answer and the counts are those of a serial run.
    std::vector<std::size_t> begins;
    for (std::size_t b = 0; b < items.size(); ++b)
        if (b == 0 || items[b].object != items[b - 1].object)
            begins.push_back(b);
    begins.push_back(items.size());
    const std::size_t groups = begins.size() - 1;
    std::vector<char> keep(items.size(), 0);
    std::vector<CullStats> groupStats(groups);
    std::vector<std::vector<CullPiece>> groupPieces(groups);
    parallelFor(tbb::blocked_range<std::size_t>(0, groups), [&](const auto& range) {
        for (std::size_t g = range.begin(); g != range.end(); ++g) {
            const std::size_t b = begins[g], e = begins[g + 1];
            const auto sub = items.subspan(b, e - b);
            const std::vector<char> k = Culler(bvh, eye, sub, &groupStats[g],
                                               pieces ? &groupPieces[g] : nullptr, pieceDepth)
                                            .adaptive();
            std::copy(k.begin(), k.end(), keep.begin() + std::ptrdiff_t(b));
            for (CullPiece& p : groupPieces[g]) p.item += int(b);
        }
    });
    for (std::size_t g = 0; g < groups; ++g) {
        if (stats) {
            stats->shaftTests += groupStats[g].shaftTests;
            stats->boxTests += groupStats[g].boxTests;
            stats->accepted += groupStats[g].accepted;
            stats->rejected += groupStats[g].rejected;
            stats->pieces += groupStats[g].pieces;
        }
        if (pieces)
            pieces->insert(pieces->end(), groupPieces[g].begin(), groupPieces[g].end());
    }
    return keep;
}

std::vector<char> cullEach(const ObjectBvh& bvh, const Vec3& eye, std::span<const CullItem> items,
                           CullStats* stats) {
    CullStats local;
    return Culler(bvh, eye, items, stats ? stats : &local, nullptr, 0).each();
}

}  // namespace irt
