// SPDX-License-Identifier: MIT
//
// Tests of the nonlinearity bound (interp/radiance_bound.h). The core property is
// containment: on random cells of random faces, materials and lights, every bounded cell's
// exact radiance (the base tracer's formulas, evaluated in double at random rays of the
// cell) lies in the bound's range, and the quadrilinear interpolant of the 16 exact corner
// samples stays within the bound's error of it. Then: the bound shrinks quadratically with
// the cell (the paper's Fig. 16 argument) while the constant-interval bound shrinks only
// linearly, and the SPEC 9 acceptance test on hand-made bounds.
#include "interp/radiance_bound.h"

#include <gtest/gtest.h>

#include "property_util.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "render/shading.h"

namespace irt {
namespace {

/// The plane or near-sphere hit of a line (parameter along line.dir), as the renderer
/// computes it on this face's surface; nullopt on a miss of the surface.
std::optional<double> surfaceHit(const FaceGeometry& face, const Ray& line) {
    if (face.kind == FaceGeometry::Kind::Sphere) {
        const Vec3 w = line.origin - face.center;
        const double a = glm::dot(line.dir, line.dir), b = glm::dot(w, line.dir);
        const double c = glm::dot(w, w) - face.radius * face.radius;
        const double d = b * b - a * c;
        if (d < 0.0)
            return std::nullopt;
        const double den = std::sqrt(d) - b;
        return den > 0.0 ? c / den : (-b - std::sqrt(d)) / a;
    }
    const Vec3 p0 = face.kind == FaceGeometry::Kind::ConvexPolygon ? face.vertices[0] : face.center;
    const double nd = glm::dot(face.normal, line.dir);
    if (nd == 0.0)
        return std::nullopt;
    return glm::dot(face.normal, p0 - line.origin) / nd;
}

/// The base tracer's local radiance at the face hit of `line`: WhittedTracer::radiance's
/// normal orientation and shadeLocal's sum, with every lit light unshadowed.
Color exactRadiance(const FaceGeometry& face, const LocalShading& sh, const Ray& line,
                    Vec3* hitPoint = nullptr) {
    const std::optional<double> t = surfaceHit(face, line);
    if (!t)
        return Color(std::numeric_limits<double>::quiet_NaN());
    const Vec3 p = line.at(*t);
    if (hitPoint)
        *hitPoint = p;
    const Vec3 n =
        face.kind == FaceGeometry::Kind::Sphere ? (p - face.center) / face.radius : face.normal;
    const Vec3 I = glm::normalize(line.dir);
    const Vec3 N = glm::dot(n, I) < 0.0 ? n : -n;
    return testing::referenceLocalShading(p, N, I, sh);
}

/// The quadrilinear interpolation at centred x of the 16 corner samples (bit j of the
/// corner index: +Δ_j).
Color quadrilinear(const std::array<Color, 16>& corners, const RayCoords& x,
                   const RayCoords& delta) {
    Color r(0.0);
    for (int i = 0; i < 16; ++i) {
        double w = 1.0;
        for (int j = 0; j < 4; ++j) {
            const double s = delta[j] > 0.0 ? x[j] / delta[j] : 0.0;
            w *= (i >> j) & 1 ? 0.5 * (1.0 + s) : 0.5 * (1.0 - s);
        }
        r += w * corners[i];
    }
    return r;
}

/// One random test case: a face, a cell of rays aimed at it, a material and lights.
struct Case {
    FaceGeometry face;
    CellRays cell;
    LocalShading shading;
    double size = 1.0;   ///< the face's size
    double scale = 0.0;  ///< the cell's half-width, before the per-axis factors
};

class CaseGenerator : public testing::Draw {
public:
    using Draw::Draw;

    /// A cell of half-width size·10^[logLo, logHi] aimed at a random point of a random face.
    Case make(FaceGeometry::Kind kind, double logLo, double logHi) {
        Case c;
        FaceGeometry& f = c.face;
        f.kind = kind;
        const Vec3 centre(uniform(-2, 2), uniform(-2, 2), uniform(-2, 2));
        Bounds3 bounds;
        if (kind == FaceGeometry::Kind::Sphere) {
            f.center = centre;
            f.radius = uniform(0.3, 2.0);
            bounds = Bounds3(centre - Vec3(f.radius), centre + Vec3(f.radius));
            c.size = 2.0 * f.radius;
        } else {
            f.normal = unitVector();
            f.center = centre;
            f.radius = uniform(0.5, 3.0);
            f.solidFace = uniform(0, 1) < 0.3;
            const Vec3 e1 = glm::normalize(
                glm::cross(f.normal, std::abs(f.normal.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
            const Vec3 e2 = glm::cross(f.normal, e1);
            if (kind == FaceGeometry::Kind::ConvexPolygon) {
                // A convex polygon inscribed in the circle: sorted angles, counter-clockwise
                // about the normal.
                const int count = 3 + static_cast<int>(uniform(0, 6));
                std::vector<double> angles;
                for (int i = 0; i < count; ++i) angles.push_back(uniform(0, 2 * std::numbers::pi));
                std::sort(angles.begin(), angles.end());
                for (double a : angles)
                    f.vertices.push_back(centre + f.radius * (std::cos(a) * e1 + std::sin(a) * e2));
                for (const Vec3& v : f.vertices) bounds.extend(v);
            } else {
                bounds = Bounds3(centre - Vec3(f.radius), centre + Vec3(f.radius));
            }
            c.size = 2.0 * f.radius;
        }
        // Thicken, as makeFacePairs does for flat objects.
        for (int k = 0; k < 3; ++k)
            if (bounds.hi[k] - bounds.lo[k] < 0.2 * c.size) {
                const double m = 0.5 * (bounds.lo[k] + bounds.hi[k]);
                bounds.lo[k] = m - 0.1 * c.size;
                bounds.hi[k] = m + 0.1 * c.size;
            }

        FacePair& fp = c.cell.fp;
        fp.axis = static_cast<int>(uniform(0, 3));
        fp.sign = uniform(0, 1) < 0.5 ? 1 : -1;
        fp.index = 2 * fp.axis + (fp.sign < 0);
        fp.u = (fp.axis + 1) % 3;
        fp.v = (fp.axis + 2) % 3;
        fp.front = fp.sign > 0 ? bounds.lo[fp.axis] : bounds.hi[fp.axis];
        fp.back = fp.sign > 0 ? bounds.hi[fp.axis] : bounds.lo[fp.axis];

        // A dominant direction along the pair's axis, and a target point on the face seen
        // from the side the direction comes from.
        Vec3 dir(uniform(-0.8, 0.8), uniform(-0.8, 0.8), uniform(-0.8, 0.8));
        dir[fp.axis] = fp.sign;
        Vec3 target, facing;
        if (kind == FaceGeometry::Kind::Sphere) {
            facing = unitVector();
            if (glm::dot(facing, dir) > 0.0)
                facing = -facing;
            target = f.center + f.radius * facing;
        } else {
            const Vec3 e1 = glm::normalize(
                glm::cross(f.normal, std::abs(f.normal.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
            const Vec3 e2 = glm::cross(f.normal, e1);
            const double rr = f.radius * std::sqrt(uniform(0, 1)),
                         a = uniform(0, 2 * std::numbers::pi);
            target = centre + rr * (std::cos(a) * e1 + std::sin(a) * e2);
            facing = glm::dot(f.normal, dir) < 0.0 ? f.normal : -f.normal;
        }
        const double t0 = (fp.front - target[fp.axis]) / dir[fp.axis];
        const double t1 = (fp.back - target[fp.axis]) / dir[fp.axis];
        c.cell.centre = {target[fp.u] + t0 * dir[fp.u], target[fp.v] + t0 * dir[fp.v],
                         target[fp.u] + t1 * dir[fp.u], target[fp.v] + t1 * dir[fp.v]};
        c.scale = c.size * std::pow(10.0, uniform(logLo, logHi));
        for (double& d : c.cell.delta) d = c.scale * uniform(0.2, 1.0);

        // Material and lights, mostly on the side the face is seen from.
        LocalShading& sh = c.shading;
        sh.diffuse = color(0, 1);
        sh.specular = uniform(0, 1) < 0.8 ? color(0, 1) : Color(0.0);
        sh.roughness = uniform(0.05, 0.5);
        sh.ambient = color(0, 0.1);
        const int lights = 1 + static_cast<int>(uniform(0, 3));
        for (int i = 0; i < lights; ++i) {
            Light l;
            l.color = color(0.2, 1.0);
            const Vec3 side = uniform(0, 1) < 0.9 ? facing : unitVector();
            if (uniform(0, 1) < 0.7) {
                l.type = LightDesc::Type::Point;
                l.position = target + uniform(0.3, 4.0) * side +
                             Vec3(uniform(-2, 2), uniform(-2, 2), uniform(-2, 2));
                l.inverseSquare = uniform(0, 1) < 0.5;
            } else {
                l.type = LightDesc::Type::Directional;
                l.toLight = glm::normalize(side + 0.7 * unitVector());
            }
            sh.litLights.push_back(l);
        }
        return c;
    }

    /// A random centred point of the cell's domain.
};

RayCoords absolute(const CellRays& cell, const RayCoords& x) {
    return {cell.centre[0] + x[0], cell.centre[1] + x[1], cell.centre[2] + x[2],
            cell.centre[3] + x[3]};
}

/// Slack for the double evaluation of the reference (about 1e-15 relative).
double slack(double v) {
    return 1e-12 * (1.0 + std::abs(v));
}

struct KindStats {
    int cells = 0, bounded = 0, smallCells = 0, smallBounded = 0;
    double maxRatio = 0.0;  ///< max over samples of |f̃ − f| / error
    std::map<std::string, int> reasons;
};

TEST(RadianceBound, ContainsExactRadianceAndInterpolationError) {
    CaseGenerator gen(20240607);
    const std::array<std::pair<FaceGeometry::Kind, const char*>, 3> kinds{
        {{FaceGeometry::Kind::ConvexPolygon, "polygon"},
         {FaceGeometry::Kind::Disk, "disk"},
         {FaceGeometry::Kind::Sphere, "sphere"}}};
    constexpr int kCellsPerKind = 700;
    constexpr int kSamples = 200;
    double maxRatio = 0.0;
    for (const auto& [kind, name] : kinds) {
        KindStats st;
        for (int n = 0; n < kCellsPerKind; ++n) {
            const Case c = gen.make(kind, -4.0, -0.3);
            const bool small = c.scale < 1e-2 * c.size;
            ++st.cells;
            st.smallCells += small;
            const CellBound b = boundLocalRadiance(c.cell, c.face, c.shading);
            if (!b.bounded) {
                ASSERT_NE(b.why, nullptr);
                ++st.reasons[b.why];
                continue;
            }
            ++st.bounded;
            st.smallBounded += small;
            const auto plain = intervalLocalRadiance(c.cell, c.face, c.shading);

            std::array<Color, 16> corners;
            for (int i = 0; i < 16; ++i) {
                Vec3 p;
                corners[i] = exactRadiance(c.face, c.shading,
                                           fromCoords(c.cell.fp, cellCorner(c.cell, i)), &p);
                for (int k = 0; k < 3; ++k) {
                    ASSERT_GE(p[k], b.hitBounds.lo[k] - slack(p[k]));
                    ASSERT_LE(p[k], b.hitBounds.hi[k] + slack(p[k]));
                }
            }
            for (int s = 0; s <= kSamples; ++s) {
                // The cell's centre (where a quadratic's interpolation error peaks), then
                // random rays.
                const RayCoords x = s == 0 ? RayCoords{} : gen.point(c.cell.delta);
                Vec3 p;
                const Color f = exactRadiance(c.face, c.shading,
                                              fromCoords(c.cell.fp, absolute(c.cell, x)), &p);
                const Color interp = quadrilinear(corners, x, c.cell.delta);
                for (int k = 0; k < 3; ++k) {
                    ASSERT_GE(p[k], b.hitBounds.lo[k] - slack(p[k])) << name << " cell " << n;
                    ASSERT_LE(p[k], b.hitBounds.hi[k] + slack(p[k])) << name << " cell " << n;
                }
                for (int ch = 0; ch < 3; ++ch) {
                    ASSERT_GE(f[ch], b.range[ch].lower() - slack(f[ch])) << name << " cell " << n;
                    ASSERT_LE(f[ch], b.range[ch].upper() + slack(f[ch])) << name << " cell " << n;
                    const double err = std::abs(interp[ch] - f[ch]);
                    ASSERT_LE(err, b.error[ch] + slack(f[ch])) << name << " cell " << n;
                    // The ratio is statistics only where the bound is above rounding noise.
                    if (b.error[ch] > 1e-9 * (1.0 + std::abs(f[ch])))
                        st.maxRatio = std::max(st.maxRatio, err / b.error[ch]);
                    if (plain) {
                        ASSERT_GE(f[ch], (*plain)[ch].lower() - slack(f[ch]));
                        ASSERT_LE(f[ch], (*plain)[ch].upper() + slack(f[ch]));
                    }
                }
            }
        }
        std::cout << name << ": " << st.bounded << "/" << st.cells << " bounded ("
                  << st.smallBounded << "/" << st.smallCells
                  << " of cells under 1% of the face), max interpolation error / bound "
                  << st.maxRatio << "; not bounded:";
        for (const auto& [why, count] : st.reasons) std::cout << " " << why << " " << count;
        std::cout << "\n";
        // The bound is useful: most small cells in front of a lit face are bounded.
        EXPECT_GT(st.smallBounded, st.smallCells / 2) << name;
        maxRatio = std::max(maxRatio, st.maxRatio);
    }
    // ...and not absurdly loose somewhere (a real error reaches a fair part of it).
    EXPECT_GT(maxRatio, 0.05);
}

/// The largest per-channel errorBound and constant-interval width for a cell of the case
/// scaled to half-width h on every axis.
std::pair<double, double> boundsAt(Case c, double h) {
    c.cell.delta = {h, h, h, h};
    const CellBound b = boundLocalRadiance(c.cell, c.face, c.shading);
    const auto plain = intervalLocalRadiance(c.cell, c.face, c.shading);
    EXPECT_TRUE(b.bounded);
    EXPECT_TRUE(plain.has_value());
    double e = 0.0, w = 0.0;
    for (int ch = 0; ch < 3; ++ch) {
        e = std::max(e, b.error[ch]);
        if (plain)
            w = std::max(w, (*plain)[ch].width());
    }
    return {e, w};
}

/// A tilted square lit by a close inverse-square point light, with a glossy highlight.
Case smoothPlaneCase() {
    Case c;
    c.face.kind = FaceGeometry::Kind::ConvexPolygon;
    c.face.normal = glm::normalize(Vec3(0.2, 1.0, 0.1));
    const Vec3 e1 = glm::normalize(glm::cross(c.face.normal, Vec3(0, 0, 1)));
    const Vec3 e2 = glm::cross(c.face.normal, e1);
    for (const auto& [s, t] : {std::pair{-5.0, -5.0}, {5.0, -5.0}, {5.0, 5.0}, {-5.0, 5.0}})
        c.face.vertices.push_back(s * e1 + t * e2);
    c.cell.fp.axis = 2;
    c.cell.fp.u = 0;
    c.cell.fp.v = 1;
    c.cell.fp.sign = -1;
    c.cell.fp.front = 6.0;
    c.cell.fp.back = -6.0;
    // The line from (0.3, 4, 6) to (−0.2, −3, −6): it meets the plane near the origin.
    c.cell.centre = {0.3, 4.0, -0.2, -3.0};
    c.shading.diffuse = Color(0.8, 0.5, 0.3);
    c.shading.specular = Color(0.3, 0.3, 0.3);
    c.shading.roughness = 0.2;
    c.shading.ambient = Color(0.02);
    Light l;
    l.position = Vec3(0.5, 1.0, 0.5);
    l.color = Color(0.9);
    l.inverseSquare = true;
    c.shading.litLights.push_back(l);
    return c;
}

Case smoothSphereCase() {
    Case c = smoothPlaneCase();
    c.face = FaceGeometry();
    c.face.kind = FaceGeometry::Kind::Sphere;
    c.face.center = Vec3(0.0);
    c.face.radius = 2.0;
    c.cell.fp.front = 2.0;
    c.cell.fp.back = -2.0;
    c.cell.centre = {0.4, 0.3, 0.1, -0.2};
    c.shading.litLights[0].position = Vec3(1.0, 2.0, 4.0);
    return c;
}

// Fig. 16's argument: the linear interval bound is O(Δ²), the constant one O(Δ). Halving the
// cell divides the first by about 4 and the second by about 2.
TEST(RadianceBound, ShrinksQuadraticallyWithTheCell) {
    for (const Case& c : {smoothPlaneCase(), smoothSphereCase()}) {
        double h = 0.00625;  // about 1/600 of the distance to the light
        auto [e, w] = boundsAt(c, h);
        for (int step = 0; step < 6; ++step) {
            h *= 0.5;
            const auto [e2, w2] = boundsAt(c, h);
            EXPECT_GT(e / e2, 3.3) << "h = " << h;
            EXPECT_LT(e / e2, 4.7) << "h = " << h;
            EXPECT_GT(w / w2, 1.7) << "h = " << h;
            EXPECT_LT(w / w2, 2.3) << "h = " << h;
            EXPECT_LT(e2, w2);
            e = e2;
            w = w2;
        }
    }
}

TEST(RadianceBound, RefusesWhatItCannotBound) {
    Case c = smoothPlaneCase();
    c.cell.delta = {0.01, 0.01, 0.01, 0.01};
    ASSERT_TRUE(boundLocalRadiance(c.cell, c.face, c.shading).bounded);

    Case terminator = c;  // a light in the plane (through the origin): N·L = 0
    const Vec3 q(3.0, -0.6, 0.0);
    terminator.shading.litLights[0].position = q - glm::dot(q, c.face.normal) * c.face.normal;
    CellBound b = boundLocalRadiance(terminator.cell, terminator.face, terminator.shading);
    EXPECT_FALSE(b.bounded);
    EXPECT_STREQ(b.why, "terminator");

    Case grazing = c;  // the plane contains the cell's direction: n·I changes sign
    grazing.face.normal = Vec3(1.0, 0.0, 0.0);
    grazing.face.vertices = {Vec3(0, -5, -5), Vec3(0, 5, -5), Vec3(0, 5, 5), Vec3(0, -5, 5)};
    grazing.cell.centre = {0.1, 0.0, 0.1, 0.0};
    b = boundLocalRadiance(grazing.cell, grazing.face, grazing.shading);
    EXPECT_FALSE(b.bounded);
    EXPECT_STREQ(b.why, "grazing");

    Case silhouette = smoothSphereCase();  // rays past the sphere's rim
    silhouette.cell.centre = {2.0, 0.0, 2.0, 0.0};
    silhouette.cell.delta = {0.05, 0.05, 0.05, 0.05};
    b = boundLocalRadiance(silhouette.cell, silhouette.face, silhouette.shading);
    EXPECT_FALSE(b.bounded);
    EXPECT_STREQ(b.why, "silhouette");
    EXPECT_FALSE(intervalLocalRadiance(silhouette.cell, silhouette.face, silhouette.shading));

    Case unlit = c;  // a light behind the plane is never "lit": refused, not a silent 0
    unlit.shading.litLights[0].position = Vec3(0.0, -2.0, 0.0);
    b = boundLocalRadiance(unlit.cell, unlit.face, unlit.shading);
    EXPECT_FALSE(b.bounded);
    EXPECT_TRUE(std::isinf(b.error[0]));

    Case invalid = c;
    invalid.cell.delta[3] = -0.01;
    b = boundLocalRadiance(invalid.cell, invalid.face, invalid.shading);
    EXPECT_FALSE(b.bounded);
    EXPECT_STREQ(b.why, "invalid cell");
    EXPECT_FALSE(intervalLocalRadiance(invalid.cell, invalid.face, invalid.shading));
}

// A constant-radiance cell (ambient only, directional light on a plane) has a zero-width
// slope: the bound is rounding-sized, and the quadratic terms are exactly absent.
TEST(RadianceBound, DirectionalLightOnAPlaneIsNearlyExact) {
    Case c = smoothPlaneCase();
    c.shading.specular = Color(0.0);
    c.shading.litLights[0].type = LightDesc::Type::Directional;
    c.shading.litLights[0].toLight = glm::normalize(Vec3(0.3, 1.0, 0.2));
    c.shading.litLights[0].inverseSquare = false;
    c.cell.delta = {0.5, 0.5, 0.5, 0.5};
    const CellBound b = boundLocalRadiance(c.cell, c.face, c.shading);
    ASSERT_TRUE(b.bounded);
    const double expected =
        0.02 * 0.8 + 0.9 * 0.8 * glm::dot(c.face.normal, c.shading.litLights[0].toLight);
    EXPECT_NEAR(b.range[0].midpoint(), expected, 1e-14);
    EXPECT_LT(b.error[0], 1e-13);
    EXPECT_LT(b.range[0].width(), 1e-13);
}

TEST(RadianceBound, WithinToleranceIsTheSpecNineTest) {
    CellBound b;
    b.bounded = true;
    b.range.fill(Interval(0.5, 0.6));
    b.error.fill(0.001);
    EXPECT_TRUE(withinTolerance(b, 0.01));    // 0.001 ≤ 0.01·0.5
    EXPECT_FALSE(withinTolerance(b, 0.001));  // 0.001 > 0.0005
    EXPECT_FALSE(withinTolerance(b, 0.0));
    EXPECT_FALSE(withinTolerance(b, -1.0));

    b.error[1] = 0.0051;  // one channel over budget is enough
    EXPECT_FALSE(withinTolerance(b, 0.01));
    b.error[1] = 0.0049;
    EXPECT_TRUE(withinTolerance(b, 0.01));

    // Dark cells: the budget is ε·τ, τ = 1/255, not ε·lower(range).
    b.range.fill(Interval(0.0001, 0.001));
    b.error.fill(0.9 * 0.01 / 255.0);
    EXPECT_TRUE(withinTolerance(b, 0.01));
    b.error[2] = 1.1 * 0.01 / 255.0;
    EXPECT_FALSE(withinTolerance(b, 0.01));

    // The budget uses the lower end of the range, not its middle.
    b.range.fill(Interval(0.1, 1.0));
    b.error.fill(0.002);
    EXPECT_FALSE(withinTolerance(b, 0.01));  // 0.002 > 0.01·0.1

    b.error.fill(kInfinity);
    EXPECT_FALSE(withinTolerance(b, 0.5));
    CellBound unbounded;
    unbounded.range.fill(Interval(1.0));
    unbounded.error.fill(0.0);
    EXPECT_FALSE(withinTolerance(unbounded, 0.5));  // bounded = false wins
}

}  // namespace
}  // namespace irt
