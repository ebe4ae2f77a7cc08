// SPDX-License-Identifier: MIT
//
// The GL id buffer (SPEC 5) on both headless contexts: ids survive the RGBA8 round trip,
// and the buffer drawn from random reprojected cells agrees with the direct CPU answer
// (the last cell in draw order whose cell holds the pixel's eye ray) except at pixel
// centres within float rounding of an edge. Skipped, with the reason, where no context
// can be made.
#include <gtest/gtest.h>

#include "gl/gl_context.h"
#include "gl/id_buffer.h"
#include "reproj_test_util.h"

namespace irt {
namespace {

using testing::edgeDistance;
using testing::randomView;
using testing::rayInCell;
using testing::Rng;

std::unique_ptr<IdRasterizer> rasterizerFrom(std::unique_ptr<GlContext> context) {
    return context ? std::make_unique<GlIdRasterizer>(std::move(context)) : nullptr;
}

void idsRoundTrip(IdRasterizer& r) {
    // Two triangles' worth of quads with ids that use every byte.
    std::vector<IdPolygon> polys(2);
    polys[0].id = 0x01020304u;
    polys[0].count = 4;
    polys[0].v = {Vec2{0, 0}, Vec2{8, 0}, Vec2{8, 4}, Vec2{0, 4}};
    polys[1].id = 0xfffffffeu;
    polys[1].count = 3;
    polys[1].v[0] = {0, 4};
    polys[1].v[1] = {8, 4};
    polys[1].v[2] = {8, 12};
    const auto ids = r.rasterize(8, 12, polys);
    ASSERT_EQ(ids.size(), 8u * 12u);
    EXPECT_EQ(ids[0], 0x01020304u);  // top-left: the first quad (y down)
    EXPECT_EQ(ids[3 * 8 + 7], 0x01020304u);
    EXPECT_EQ(ids[4 * 8 + 7], 0xfffffffeu);  // below the quad, right: the triangle
    EXPECT_EQ(ids[11 * 8 + 0], 0u);          // bottom-left: nothing drawn
    EXPECT_EQ(ids[11 * 8 + 7], 0xfffffffeu);
}

void agreesWithCpu(IdRasterizer& r) {
    Rng rng(99);
    const int w = 96, h = 72;
    std::uint64_t covered = 0, disagreements = 0;
    for (int trial = 0; trial < 40; ++trial) {
        // Several cells of several objects, drawn in order: where they overlap the last wins.
        std::vector<testing::RandomView> views;
        std::vector<IdPolygon> polys;
        const auto first = randomView(rng, w, h);
        for (int k = 0; k < 8; ++k) {
            auto v = k == 0 ? first : randomView(rng, w, h);
            v.camera = first.camera;  // one camera for the frame
            const auto face = reprojectedFace(v.fp, v.lo, v.hi, v.camera.eye(), true);
            if (!face)
                continue;
            const IdPolygon p = pixelPolygon(*face, v.camera, std::uint32_t(polys.size() + 1));
            if (p.count == 0)
                continue;
            views.push_back(v);
            polys.push_back(p);
        }
        const auto ids = r.rasterize(w, h, polys);
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                std::uint32_t cpu = 0;
                double nearest = kInfinity;
                for (size_t k = 0; k < views.size(); ++k) {
                    if (rayInCell(views[k].fp, views[k].lo, views[k].hi, first.camera, i, j))
                        cpu = std::uint32_t(k + 1);
                    nearest = std::min(nearest, edgeDistance(polys[k], {i + 0.5, j + 0.5}));
                }
                covered += cpu != 0;
                if (ids[size_t(j) * w + i] != cpu) {
                    ++disagreements;
                    ASSERT_LT(nearest, 1e-3)
                        << "trial " << trial << " pixel " << i << "," << j << ": GL "
                        << ids[size_t(j) * w + i] << ", CPU " << cpu;
                }
            }
    }
    EXPECT_GT(covered, 1000u);
    EXPECT_LT(disagreements, 20u);
}

TEST(ReprojGl, EglIdBufferAgreesWithTheCpu) {
    std::string why;
    auto r = rasterizerFrom(createEglSurfacelessContext(&why));
    if (!r)
        GTEST_SKIP() << "no EGL surfaceless context: " << why;
    EXPECT_NE(r->description().find("EGL"), std::string::npos);
    idsRoundTrip(*r);
    agreesWithCpu(*r);
}

TEST(ReprojGl, OsMesaIdBufferAgreesWithTheCpu) {
    std::string why;
    auto r = rasterizerFrom(createOsMesaContext(&why));
    if (!r)
        GTEST_SKIP() << "no OSMesa context: " << why;
    EXPECT_NE(r->description().find("OSMesa"), std::string::npos);
    idsRoundTrip(*r);
    agreesWithCpu(*r);
}

TEST(ReprojGl, SizeChangesAndEmptyFrames) {
    std::string why;
    auto r = createHeadlessIdRasterizer(&why);
    if (!r)
        GTEST_SKIP() << "no GL context: " << why;
    EXPECT_EQ(r->rasterize(5, 3, {}), IdImage(15, 0u));
    IdPolygon all;
    all.id = 7;
    all.count = 4;
    all.v = {Vec2{-1, -1}, Vec2{40, -1}, Vec2{40, 40}, Vec2{-1, 40}};
    const std::vector<IdPolygon> one{all};
    EXPECT_EQ(r->rasterize(33, 17, one), IdImage(33 * 17, 7u));
    EXPECT_EQ(r->rasterize(5, 3, one), IdImage(15, 7u));
}

}  // namespace
}  // namespace irt
