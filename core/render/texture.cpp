// SPDX-License-Identifier: MIT
#include "render/texture.h"

#include <cmath>
#include <sstream>

#include "image/image.h"
#include "util/error.h"

namespace irt {
namespace {

int wrap(int i, int n) {
    const int r = i % n;
    return r < 0 ? r + n : r;
}

}  // namespace

Texture Texture::fromPixels(int width, int height, std::vector<Color> pixels) {
    if (width <= 0 || height <= 0 || pixels.size() != size_t(width) * size_t(height))
        throw ImageError("texture: pixel count does not match its size");
    Texture t;
    t.kind_ = TextureDesc::Kind::File;
    t.width_ = width;
    t.height_ = height;
    t.pixels_ = std::move(pixels);
    return t;
}

bool Texture::sameContent(const Texture& other) const {
    if (kind_ != other.kind_)
        return false;
    if (isChecker())
        return checker_ == other.checker_ && checkerScale_ == other.checkerScale_;
    return width_ == other.width_ && height_ == other.height_ && pixels_ == other.pixels_;
}

Texture Texture::make(const std::string& name, const TextureDesc& desc) {
    if (desc.kind == TextureDesc::Kind::Checker) {
        Texture t;
        t.kind_ = TextureDesc::Kind::Checker;
        t.checker_ = desc.checkerColors;
        t.checkerScale_ = desc.checkerScale;
        return t;
    }
    Image img;
    try {
        img = readImage(desc.resolvedPath);
    } catch (const ImageError& e) {
        throw ImageError(std::string(e.what()) + " (texture '" + name + "')");
    }
    // A texel is a diffuse reflectance: a colour like any other (scene_reader's kMaxColor).
    for (size_t p = 0; p < img.pixels().size(); ++p)
        for (int k = 0; k < 3; ++k) {
            const float v = img.pixels()[p][k];
            if (!(v >= 0.0f && v <= 1e15f))
                throw ImageError(desc.resolvedPath.string() + ": pixel (" +
                                 std::to_string(p % size_t(img.width())) + ", " +
                                 std::to_string(p / size_t(img.width())) + ") channel " +
                                 std::to_string(k) + " is " + (std::ostringstream() << v).str() +
                                 ": a texture's values must be finite, from 0 to 1e15 (texture '" +
                                 name + "')");
        }
    std::vector<Color> pixels(img.pixels().begin(), img.pixels().end());
    return fromPixels(img.width(), img.height(), std::move(pixels));
}

Color Texture::texel(int x, int y) const {
    return pixels_[size_t(wrap(y, height_)) * width_ + size_t(wrap(x, width_))];
}

std::array<long, 2> Texture::checkIndex(const Vec2& uv) const {
    return {long(std::floor(uv.x * checkerScale_)), long(std::floor(uv.y * checkerScale_))};
}

Color Texture::lookup(const Vec2& uv) const {
    if (kind_ == TextureDesc::Kind::Checker) {
        const auto [col, row] = checkIndex(uv);
        return checker_[(col + row) & 1];
    }
    // Texel centres sit at half-integers; v = 0 is the bottom row.
    const double x = uv.x * width_ - 0.5;
    const double y = (1.0 - uv.y) * height_ - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const double tx = x - fx, ty = y - fy;
    const int x0 = int(fx), y0 = int(fy);
    return (1 - tx) * (1 - ty) * texel(x0, y0) + tx * (1 - ty) * texel(x0 + 1, y0) +
           (1 - tx) * ty * texel(x0, y0 + 1) + tx * ty * texel(x0 + 1, y0 + 1);
}

}  // namespace irt
