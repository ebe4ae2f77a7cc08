// SPDX-License-Identifier: MIT
//
// The paper's Fig. 16 on scenes/plane.json: along one scanline across the diffuse ground lit
// by the close inverse-square lamp, for linetree cells of one fixed size centred on each
// pixel's eye ray, the actual quadrilinear interpolation error (the largest over sampled
// rays of the cell), the linear interval bound (boundLocalRadiance) and the constant
// interval bound (the width of the same expression in plain interval arithmetic,
// intervalLocalRadiance). Writes fig16.csv and a log-scale plot fig16.png next to itself.
//
// Built with the project (target irt_fig16); run from the repository root:
//   build/release/bench/irt_fig16 bench/fig16
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "interp/radiance_bound.h"
#include "render/shading.h"

namespace {

using namespace irt;

// scenes/plane.json: the ground polygon y = 0 (normal +y), material "matte" (ρ_d = 0.8),
// ambient 0.02, the lamp at (0, 1, −2), colour 0.9, inverse-square falloff; the camera at
// (0, 4, 6) looking at (0, 0, −2). The eye rays of the image's middle scanline meet the
// ground near z = −2 and travel along −z, so they live in the ground's −z face pair:
// front face z = 8 (the bounds' far z), back face z = −12, u = x, v = y.
const Vec3 kEye(0.0, 4.0, 6.0);
constexpr double kFront = 8.0, kBack = -12.0;
/// Half-width of the cells: a depth-8 cell of the face pair's 60-wide x extent.
constexpr double kHalfWidth = 60.0 / 512.0;

FaceGeometry ground() {
    FaceGeometry f;
    f.kind = FaceGeometry::Kind::ConvexPolygon;
    f.normal = Vec3(0.0, 1.0, 0.0);
    f.vertices = {Vec3(-10, 0, 8), Vec3(10, 0, 8), Vec3(10, 0, -12), Vec3(-10, 0, -12)};
    return f;
}

LocalShading matte() {
    LocalShading s;
    s.diffuse = Color(0.8);
    s.ambient = Color(0.02);
    Light lamp;
    lamp.type = LightDesc::Type::Point;
    lamp.position = Vec3(0.0, 1.0, -2.0);
    lamp.color = Color(0.9);
    lamp.inverseSquare = true;
    s.litLights.push_back(lamp);
    return s;
}

/// The base tracer's radiance (red channel) for the line of coordinates x on the ground.
double exactRadiance(const FacePair& fp, const RayCoords& x, const LocalShading& sh) {
    const Ray line = fromCoords(fp, x);
    const Vec3 n(0.0, 1.0, 0.0);
    const Vec3 p = line.at(-line.origin.y / line.dir.y);
    const Vec3 I = glm::normalize(line.dir);
    const Vec3 N = glm::dot(n, I) < 0.0 ? n : -n;
    double c = sh.ambient.x * sh.diffuse.x;
    for (const Light& l : sh.litLights) {
        const Vec3 d = l.position - p;
        const double dist = glm::length(d);
        const double nl = wardDiffuse(N, I, d / dist);
        if (nl > 0.0)
            c += l.color.x / (dist * dist) * sh.diffuse.x * nl;
    }
    return c;
}

/// The largest |interpolated − exact| over a 5⁴ grid and 2000 random rays of the cell.
double actualError(const CellRays& cell, const LocalShading& sh, std::mt19937_64& rng) {
    std::array<double, 16> corner;
    for (int i = 0; i < 16; ++i) corner[i] = exactRadiance(cell.fp, cellCorner(cell, i), sh);
    auto errorAt = [&](const RayCoords& s) {  // s ∈ [−1, 1]⁴, the cell's normalised point
        RayCoords x;
        double interp = 0.0;
        for (int j = 0; j < 4; ++j) x[j] = cell.centre[j] + s[j] * cell.delta[j];
        for (int i = 0; i < 16; ++i) {
            double w = 1.0;
            for (int j = 0; j < 4; ++j) w *= (i >> j) & 1 ? 0.5 * (1 + s[j]) : 0.5 * (1 - s[j]);
            interp += w * corner[i];
        }
        return std::abs(interp - exactRadiance(cell.fp, x, sh));
    };
    double worst = 0.0;
    for (int g = 0; g < 625; ++g) {
        RayCoords s;
        for (int j = 0, k = g; j < 4; ++j, k /= 5) s[j] = -1.0 + 0.5 * (k % 5);
        worst = std::max(worst, errorAt(s));
    }
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int r = 0; r < 2000; ++r)
        worst = std::max(worst, errorAt({u(rng), u(rng), u(rng), u(rng)}));
    return worst;
}

struct Row {
    double x, actual, linear, constant, radiance;
};

/// An RGB canvas with lines and text, written through OpenImageIO.
class Canvas {
public:
    Canvas(int w, int h) : buf_(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT)) {
        const float white[3] = {1, 1, 1};
        OIIO::ImageBufAlgo::fill(buf_, white);
    }
    void dot(int x, int y, const std::array<float, 3>& c) {
        if (x >= 0 && y >= 0 && x < buf_.spec().width && y < buf_.spec().height)
            buf_.setpixel(x, y, c.data());
    }
    /// A line `thick` pixels wide (a square brush along the segment).
    void line(double x0, double y0, double x1, double y1, const std::array<float, 3>& c,
              int thick = 1) {
        const int steps = 1 + static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0)));
        for (int i = 0; i <= steps; ++i) {
            const double t = static_cast<double>(i) / steps;
            const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0)));
            const int y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
            for (int dx = -(thick / 2); dx <= (thick - 1) / 2; ++dx)
                for (int dy = -(thick / 2); dy <= (thick - 1) / 2; ++dy) dot(x + dx, y + dy, c);
        }
    }
    /// Text, where OpenImageIO has a font (the plot stays readable without).
    void text(int x, int y, const std::string& s, const std::array<float, 3>& c, int size = 14) {
        OIIO::ImageBufAlgo::render_text(buf_, x, y, s, size, "DejaVuSans",
                                        OIIO::cspan<float>(c.data(), 3));
    }
    bool write(const std::string& path) { return buf_.write(path, OIIO::TypeDesc::UINT8); }

private:
    OIIO::ImageBuf buf_;
};

void plot(const std::vector<Row>& rows, const std::string& path) {
    constexpr int W = 960, H = 600, left = 90, right = 30, top = 60, bottom = 70;
    Canvas cv(W, H);
    double lo = 1e300, hi = 0.0;
    for (const Row& r : rows)
        for (double v : {r.actual, r.linear, r.constant})
            if (v > 0.0) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
    const double dLo = std::floor(std::log10(lo)), dHi = std::ceil(std::log10(hi));
    const double xLo = rows.front().x, xHi = rows.back().x;
    auto px = [&](double x) { return left + (x - xLo) / (xHi - xLo) * (W - left - right); };
    auto py = [&](double v) {
        return H - bottom - (std::log10(v) - dLo) / (dHi - dLo) * (H - top - bottom);
    };
    const std::array<float, 3> black{0, 0, 0}, grey{0.85f, 0.85f, 0.85f};
    for (double d = dLo; d <= dHi; d += 1.0) {
        const double y = py(std::pow(10.0, d));
        cv.line(left, y, W - right, y, grey);
        cv.line(left - 6, y, left, y, black);
        cv.text(12, static_cast<int>(y) + 5, "1e" + std::to_string(static_cast<int>(d)), black);
    }
    for (int x = static_cast<int>(std::ceil(xLo)); x <= xHi; ++x) {
        cv.line(px(x), H - bottom, px(x), H - bottom + 6, black);
        cv.text(static_cast<int>(px(x)) - 6, H - bottom + 24, std::to_string(x), black);
    }
    cv.line(left, top, left, H - bottom, black, 2);
    cv.line(left, H - bottom, W - right, H - bottom, black, 2);
    const std::array<std::array<float, 3>, 3> colours{
        {{0.85f, 0.1f, 0.1f}, {0.1f, 0.25f, 0.9f}, {0.1f, 0.6f, 0.15f}}};
    for (std::size_t i = 1; i < rows.size(); ++i) {
        const Row &a = rows[i - 1], &b = rows[i];
        const std::array<std::pair<double, double>, 3> seg{
            {{a.actual, b.actual}, {a.linear, b.linear}, {a.constant, b.constant}}};
        for (int k = 0; k < 3; ++k)
            if (seg[k].first > 0.0 && seg[k].second > 0.0)
                cv.line(px(a.x), py(seg[k].first), px(b.x), py(seg[k].second), colours[k], 2);
    }
    char title[160];
    std::snprintf(title, sizeof title,
                  "Fig. 16, scenes/plane.json: cells of half-width %.3f along the scanline "
                  "through z = -2",
                  kHalfWidth);
    cv.text(left, 30, title, black, 16);
    cv.text(left + 20, top + 20, "actual interpolation error", colours[0]);
    cv.text(left + 20, top + 40, "linear interval bound", colours[1]);
    cv.text(left + 20, top + 60, "constant interval bound", colours[2]);
    cv.text(W / 2 - 150, H - 20, "x of the ground point the cell's centre ray hits", black);
    if (!cv.write(path))
        std::cerr << "cannot write " << path << "\n";
}

}  // namespace

int main(int argc, char** argv) {
    const std::string outDir = argc > 1 ? argv[1] : ".";
    FacePair fp;
    fp.index = 5;
    fp.axis = 2;
    fp.sign = -1;
    fp.u = 0;
    fp.v = 1;
    fp.front = kFront;
    fp.back = kBack;
    const FaceGeometry face = ground();
    const LocalShading shading = matte();
    std::mt19937_64 rng(16);

    std::vector<Row> rows;
    std::ofstream csv(outDir + "/fig16.csv");
    csv << "ground_x,a,b,c,d,radiance,actual_error,linear_interval_bound,"
           "constant_interval_bound\n";
    for (int i = 0; i <= 220; ++i) {
        // The eye ray towards the ground point (X, 0, −2), X across the image's width.
        const double X = -5.5 + 11.0 * i / 220.0;
        const Vec3 dir = Vec3(X, 0.0, -2.0) - kEye;
        const double sFront = (kFront - kEye.z) / dir.z, sBack = (kBack - kEye.z) / dir.z;
        CellRays cell;
        cell.fp = fp;
        cell.centre = {kEye.x + sFront * dir.x, kEye.y + sFront * dir.y, kEye.x + sBack * dir.x,
                       kEye.y + sBack * dir.y};
        cell.delta = {kHalfWidth, kHalfWidth, kHalfWidth, kHalfWidth};
        const CellBound b = boundLocalRadiance(cell, face, shading);
        const auto plain = intervalLocalRadiance(cell, face, shading);
        Row r{X, actualError(cell, shading, rng), b.bounded ? b.error[0] : NAN,
              plain ? (*plain)[0].width() : NAN, exactRadiance(fp, cell.centre, shading)};
        rows.push_back(r);
        csv << X << "," << cell.centre[0] << "," << cell.centre[1] << "," << cell.centre[2] << ","
            << cell.centre[3] << "," << r.radiance << "," << r.actual << "," << r.linear << ","
            << r.constant << "\n";
    }
    plot(rows, outDir + "/fig16.png");
    return 0;
}
