// SPDX-License-Identifier: MIT
#include "render/texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include <OpenImageIO/hash.h>

#include "image/image.h"
#include "util/error.h"

namespace irt {
namespace {

int wrap(int i, int n) {
    const int r = i % n;
    return r < 0 ? r + n : r;
}

/// Decoded texels stay in the floats they are decoded to (half the memory of Colors); a
/// lookup widens them.
using Texels = std::vector<glm::vec3>;

/// What a file holds, told apart without keeping its bytes: its size and a 64-bit xxHash
/// of them, chained over 4 MiB chunks (OpenImageIO's XXH64). Reading and hashing a 38 MB
/// PNG from the page cache takes milliseconds, against a second or more to decode it. The
/// bytes themselves decide, not the file's times: a same-size rewrite keeps its times on
/// file systems with coarse or no change times (FAT, sshfs), through mmap, or when a
/// program sets them back, and NFS answers stat() from a cache (an open revalidates).
struct FileDigest {
    std::uint64_t size = 0, hash = 0;
    bool operator==(const FileDigest&) const = default;

    /// nullopt when the file cannot be read (the decode then says why).
    static std::optional<FileDigest> of(const std::filesystem::path& path) {
        std::ifstream in(path, std::ios::binary);
        if (!in)
            return std::nullopt;
        FileDigest d;
        std::vector<char> chunk(std::size_t(4) << 20);
        while (in) {
            in.read(chunk.data(), std::streamsize(chunk.size()));
            const auto n = std::size_t(in.gcount());
            if (n == 0)
                break;
            d.size += n;
            d.hash = OIIO::xxhash::XXH64(chunk.data(), n, d.hash);
        }
        if (in.bad())
            return std::nullopt;
        return d;
    }
};

/// The texels decoded from each file, by resolved path, while some texture holds them
/// (weak references: the cache keeps nothing alive). Every thread that builds scenes uses
/// it (the studio's viewport, preview and image render): the map is under the mutex, and
/// the texels are immutable.
class TexelCache {
public:
    static TexelCache& instance() {
        static TexelCache cache;
        return cache;
    }
    /// The texels of the file at `path` if it is as it was when they were kept.
    std::shared_ptr<const Texels> find(const std::string& path, const FileDigest& id, int& width,
                                       int& height) {
        std::lock_guard lock(mutex_);
        const auto it = entries_.find(path);
        if (it == entries_.end() || !(it->second.id == id))
            return nullptr;
        width = it->second.width;
        height = it->second.height;
        return it->second.texels.lock();
    }
    void keep(const std::string& path, const FileDigest& id, int width, int height,
              const std::shared_ptr<const Texels>& texels) {
        std::lock_guard lock(mutex_);
        std::erase_if(entries_, [](const auto& e) { return e.second.texels.expired(); });
        entries_[path] = {id, width, height, texels};
    }

private:
    struct Entry {
        FileDigest id;
        int width = 0, height = 0;
        std::weak_ptr<const Texels> texels;
    };
    std::mutex mutex_;
    std::map<std::string, Entry> entries_;
};

/// Reads the image's texels and checks them. Throws ImageError naming the file and texture.
Texels decode(const std::string& name, const TextureDesc& desc, int& width, int& height) {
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
    width = img.width();
    height = img.height();
    return Texels(img.pixels().begin(), img.pixels().end());
}

}  // namespace

Texture Texture::fromPixels(int width, int height, std::vector<glm::vec3> pixels) {
    if (width <= 0 || height <= 0 || pixels.size() != size_t(width) * size_t(height))
        throw ImageError("texture: pixel count does not match its size");
    Texture t;
    t.kind_ = TextureDesc::Kind::File;
    t.width_ = width;
    t.height_ = height;
    t.pixels_ = std::make_shared<const Texels>(std::move(pixels));
    return t;
}

bool Texture::sharesTexels(const Texture& other) const {
    return pixels_ && pixels_ == other.pixels_;
}

bool Texture::sameContent(const Texture& other) const {
    if (kind_ != other.kind_)
        return false;
    if (isChecker())
        return checker_ == other.checker_ && checkerScale_ == other.checkerScale_;
    return width_ == other.width_ && height_ == other.height_ &&
           (sharesTexels(other) || *pixels_ == *other.pixels_);
}

Texture Texture::make(const std::string& name, const TextureDesc& desc) {
    if (desc.kind == TextureDesc::Kind::Checker) {
        Texture t;
        t.kind_ = TextureDesc::Kind::Checker;
        t.checker_ = desc.checkerColors;
        t.checkerScale_ = desc.checkerScale;
        return t;
    }
    // A file that holds the bytes of a decode some texture still holds is not decoded again.
    const std::string key = desc.resolvedPath.string();
    const std::optional<FileDigest> before = FileDigest::of(desc.resolvedPath);
    Texture t;
    t.kind_ = TextureDesc::Kind::File;
    if (before)
        t.pixels_ = TexelCache::instance().find(key, *before, t.width_, t.height_);
    if (!t.pixels_) {
        t.pixels_ = std::make_shared<const Texels>(decode(name, desc, t.width_, t.height_));
        // Kept only when the file held the same bytes before and after its decode, so the
        // texels are those bytes' (a writer busy with it in between leaves it unkept).
        const std::optional<FileDigest> after = FileDigest::of(desc.resolvedPath);
        if (before && after && *before == *after)
            TexelCache::instance().keep(key, *after, t.width_, t.height_, t.pixels_);
    }
    return t;
}

Color Texture::texel(int x, int y) const {
    return Color((*pixels_)[size_t(wrap(y, height_)) * width_ + size_t(wrap(x, width_))]);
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
