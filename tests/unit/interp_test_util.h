// SPDX-License-Identifier: MIT
//
// The interpolant renderer's options for the tests' small images, what the texture tests
// ask of a checkered face, and one GL id buffer lent to many renderers.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include "gl/id_buffer.h"
#include "interp/interp_renderer.h"
#include "scene/description.h"

namespace irt {

/// The default options with the paper's cost-model threshold (12 pixels). The tests render
/// 96×72 to 200×150 images, where the default threshold, set for full-size frames, leaves
/// too few cells built to exercise the bounds, the edits and the eviction they test.
inline InterpOptions smallImageOptions() {
    InterpOptions o;
    o.minPixels = InterpOptions::kPaperMinPixels;
    return o;
}

/// A checker whose two colours lie far apart (beyond any shading across a pixel), 6 checks
/// per unit of (u,v).
inline TextureDesc contrastChecker() {
    TextureDesc checker;
    checker.kind = TextureDesc::Kind::Checker;
    checker.checkerColors = {Color(0.9, 0.85, 0.8), Color(0.2, 0.25, 0.3)};
    checker.checkerScale = 6.0;
    return checker;
}

/// The pixels of `object` in frame f, and of them those on check edges (a neighbour of
/// the same object to the right or below in the other colour of contrastChecker() in the
/// base image), each also counted when it took `path`.
struct CheckEdgeCounts {
    std::uint64_t pixels = 0, onPath = 0, edges = 0, edgesOnPath = 0;
};
inline CheckEdgeCounts countCheckEdges(const InterpFrame& f, const Image& base, int object,
                                       PixelPath path) {
    const int w = base.width(), h = base.height();
    auto on = [&](int i, int j) { return f.pixels[size_t(j) * w + i].object == object; };
    CheckEdgeCounts n;
    for (int j = 0; j + 1 < h; ++j)
        for (int i = 0; i + 1 < w; ++i) {
            if (!on(i, j))
                continue;
            const bool taken = f.pixels[size_t(j) * w + i].path == path;
            const glm::vec3 c = base.at(i, j);
            bool edge = false;
            for (const auto& [di, dj] : {std::pair{1, 0}, std::pair{0, 1}})
                edge =
                    edge || (on(i + di, j + dj) && glm::length(base.at(i + di, j + dj) - c) > 0.3f);
            ++n.pixels;
            n.onPath += taken;
            n.edges += edge;
            n.edgesOnPath += edge && taken;
        }
    return n;
}

/// Hands a renderer a rasterizer it does not own, so that one GL context serves every
/// renderer of a test: made anew for each, the contexts' LLVM locks (llvmpipe) overflow
/// ThreadSanitizer's lock tracking.
class BorrowedRasterizer final : public IdRasterizer {
public:
    explicit BorrowedRasterizer(IdRasterizer& r) : r_(r) {}
    IdImage rasterize(int width, int height, std::span<const IdPolygon> polygons) override {
        return r_.rasterize(width, height, polygons);
    }
    std::string description() const override { return r_.description(); }

private:
    IdRasterizer& r_;
};

/// `d` moved by `offset`: its objects (under one group), camera, views, point lights,
/// paths and pinned positions. Texture files still resolve from d's folder.
inline SceneDescription movedBy(const SceneDescription& d, const Vec3& offset) {
    SceneDescription m = d;
    ObjectDesc all;
    all.name = "moved by offset";
    all.shape = GroupDesc{};
    all.transform = TransformDesc{};
    all.transform->translate = offset;
    all.children = std::move(m.objects);
    m.objects = {std::move(all)};
    auto move = [&](CameraDesc& c) {
        c.eye += offset;
        c.target += offset;
    };
    move(m.camera);
    for (ViewDesc& v : m.views) move(v.camera);
    for (LightDesc& l : m.lights)
        if (l.type == LightDesc::Type::Point)
            l.position += offset;
    for (PathDesc& p : m.paths)
        for (KeyframeDesc& k : p.keyframes) {
            k.eye += offset;
            k.target += offset;
        }
    for (AnnotationDesc& a : m.annotations)
        if (a.position)
            *a.position += offset;
    return m;
}

}  // namespace irt
