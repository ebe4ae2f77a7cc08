// SPDX-License-Identifier: MIT
//
// Textures multiply a material's diffuse colour ρ_d at a hit's (u,v) (SPEC 1): an image
// read through OpenImageIO, or a procedural checker. Lookups are bilinear with repeat
// wrapping and no mip-mapping, as the reference tracer specifies. Images with integer
// pixels (PNG, JPEG, ...) are taken as sRGB-encoded and linearised on load; float images
// (EXR, HDR) are taken as linear.
//
// An image's decoded texels are shared: every scene built from one description (the studio
// builds one per edit, the preview another) holds the same immutable texels, and a file
// that holds the bytes of a decode some texture still holds is not decoded again
// (texture.cpp, TexelCache): its size and a 64-bit hash of its bytes decide, read at each
// build, not its times.
#pragma once

#include <memory>
#include <vector>

#include "geometry/ray.h"
#include "scene/description.h"

namespace irt {

class Texture {
public:
    /// Loads the image or sets up the checker. Throws ImageError naming the file.
    static Texture make(const std::string& name, const TextureDesc& desc);
    /// An image texture from linear RGB pixels, row 0 at the top.
    static Texture fromPixels(int width, int height, std::vector<glm::vec3> pixels);

    /// The linear RGB value at (u,v); v = 0 is the image's bottom row.
    Color lookup(const Vec2& uv) const;

    bool isChecker() const { return kind_ == TextureDesc::Kind::Checker; }
    /// Checker: the (column, row) of the check holding (u,v); lookup() is constant on each.
    std::array<long, 2> checkIndex(const Vec2& uv) const;

    /// Image: texel (x, y), wrapped like lookup() wraps (row 0 at the top).
    Color texel(int x, int y) const;

    /// Checker: its two colours and checks per unit of (u,v).
    const std::array<Color, 2>& checkerColors() const { return checker_; }
    double checkerScale() const { return checkerScale_; }

    int width() const { return width_; }
    int height() const { return height_; }

    /// Whether the two give the same value at every (u,v): the same kind, and the same
    /// texels (compared exactly, unless shared: a file rewritten on disk decodes to other
    /// texels under the same description) or the same checker.
    bool sameContent(const Texture& other) const;
    /// Whether the two images hold one decode's texels (not a copy of them).
    bool sharesTexels(const Texture& other) const;

private:
    TextureDesc::Kind kind_ = TextureDesc::Kind::Checker;
    int width_ = 0, height_ = 0;
    /// Row-major, row 0 at the top; immutable, and shared by the textures made of one decode.
    std::shared_ptr<const std::vector<glm::vec3>> pixels_;
    std::array<Color, 2> checker_{Color{0.0}, Color{1.0}};
    double checkerScale_ = 1.0;
};

}  // namespace irt
