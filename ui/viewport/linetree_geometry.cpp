// SPDX-License-Identifier: MIT
#include "viewport/linetree_geometry.h"

namespace irt::ui {
namespace {

/// Appends the rectangle with corners p[0..3] (in order) as four segments.
void addRect(std::vector<glm::vec3>& out, const std::array<Vec3, 4>& p) {
    for (int k = 0; k < 4; ++k) {
        out.emplace_back(p[k]);
        out.emplace_back(p[(k + 1) % 4]);
    }
}

}  // namespace

LinetreeGeometry linetreeGeometry(const InterpRenderer& renderer, int object, bool validOnly) {
    LinetreeGeometry g;
    struct Leaf {
        RayCoords lo, hi;
        bool valid;
    };
    std::array<std::vector<Leaf>, 6> leaves;
    renderer.forEachLeafCell(object, [&](int fp, const FacePair& pair, const RayCoords& lo,
                                         const RayCoords& hi, bool valid) {
        g.facePairs[size_t(fp)] = pair;
        leaves[size_t(fp)].push_back({lo, hi, valid});
    });
    for (size_t fp = 0; fp < 6; ++fp) {
        const auto& list = leaves[fp];
        if (list.size() == 1 && !list[0].valid)
            continue;  // the root, never built
        const FacePair& pair = g.facePairs[fp];
        for (const Leaf& c : list) {
            if (validOnly && !c.valid)
                continue;
            // fromCoords: the line's origin is (a, b) on the front face and origin + dir is
            // (c, d) on the back face.
            std::array<Vec3, 4> f, b;
            const double us[4] = {c.lo[0], c.hi[0], c.hi[0], c.lo[0]};
            const double vs[4] = {c.lo[1], c.lo[1], c.hi[1], c.hi[1]};
            const double cs[4] = {c.lo[2], c.hi[2], c.hi[2], c.lo[2]};
            const double ds[4] = {c.lo[3], c.lo[3], c.hi[3], c.hi[3]};
            for (int k = 0; k < 4; ++k) {
                const Ray line = fromCoords(pair, {us[k], vs[k], cs[k], ds[k]});
                f[size_t(k)] = line.origin;
                b[size_t(k)] = line.origin + line.dir;
            }
            addRect(g.front, f);
            addRect(g.back, b);
            ++g.cells;
            if (c.valid)
                ++g.validCells;
            g.shown[fp] = true;
        }
    }
    return g;
}

}  // namespace irt::ui
