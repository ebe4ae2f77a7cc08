// SPDX-License-Identifier: MIT
#include "render/texture.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string_view>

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

/// What a file held, told apart without keeping its bytes: its size and a 64-bit xxHash of
/// them (OpenImageIO's XXH64, chained over chunks of kChunk bytes). The bytes decide, not
/// the file's times: a same-size rewrite keeps its times on file systems with coarse or no
/// change times (FAT, sshfs), through mmap, or when a program sets them back, and NFS
/// answers stat() from a cache.
struct FileDigest {
    static constexpr std::size_t kChunk = std::size_t(1) << 20;
    std::uint64_t size = 0, hash = 0;
    bool operator==(const FileDigest&) const = default;

    void add(const char* data, std::size_t n) {
        hash = OIIO::xxhash::XXH64(data, n, hash);
        size += n;
    }
    static FileDigest of(std::string_view bytes) {
        FileDigest d;
        for (std::size_t at = 0; at < bytes.size(); at += kChunk)
            d.add(bytes.data() + at, std::min(kChunk, bytes.size() - at));
        return d;
    }
};

/// Files larger than this are decoded from their path and not shared (not held in memory
/// whole as well as decoded): 8192² texels of 8 bits in 4 channels, uncompressed.
constexpr std::uint64_t kMaxSharedFileBytes = std::uint64_t(256) << 20;

/// The regular file at `path`, open for reading (closed with the object); no descriptor
/// when it cannot be opened. Throws ImageError for what is not a regular file: reading a
/// FIFO would wait for a writer.
class OpenFile {
public:
    OpenFile(const std::filesystem::path& path, const std::string& name)
        : fd_(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)) {
        struct stat st {};
        if (fd_ >= 0 && ::fstat(fd_, &st) == 0) {
            if (!S_ISREG(st.st_mode)) {
                ::close(fd_);
                throw ImageError(path.string() +
                                 ": cannot read image: not a regular file (texture '" + name +
                                 "')");
            }
            tooLarge_ = std::uint64_t(st.st_size) > kMaxSharedFileBytes;
        }
    }
    ~OpenFile() {
        if (fd_ >= 0)
            ::close(fd_);
    }
    OpenFile(const OpenFile&) = delete;
    OpenFile& operator=(const OpenFile&) = delete;
    /// Open, and not too large to share (a file over kMaxSharedFileBytes is not read whole).
    bool isSharable() const { return fd_ >= 0 && !tooLarge_; }

    /// Reads it from the start, handing `sink` chunks of FileDigest::kChunk bytes (the last
    /// one may be short); false on a read error, or past kMaxSharedFileBytes.
    template <typename Sink>
    bool readChunks(std::vector<char>& chunk, Sink&& sink) const {
        if (::lseek(fd_, 0, SEEK_SET) != 0)
            return false;
        chunk.resize(FileDigest::kChunk);
        std::uint64_t total = 0;
        for (;;) {
            std::size_t filled = 0;
            while (filled < chunk.size()) {
                const ssize_t n = ::read(fd_, chunk.data() + filled, chunk.size() - filled);
                if (n < 0 && errno == EINTR)
                    continue;
                if (n < 0)
                    return false;
                if (n == 0)
                    break;
                filled += std::size_t(n);
            }
            total += filled;
            if (total > kMaxSharedFileBytes)
                return false;
            if (filled > 0)
                sink(chunk.data(), filled);
            if (filled < chunk.size())
                return true;
        }
    }

private:
    int fd_;
    bool tooLarge_ = false;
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

/// The image's texels, checked. Throws ImageError naming the file and texture.
Texels checkedTexels(const Image& img, const std::string& name, const TextureDesc& desc) {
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
    return Texels(img.pixels().begin(), img.pixels().end());
}

/// readImage, with the texture's name added to its errors.
Image readTextureFile(const std::string& name, const TextureDesc& desc) {
    try {
        return readImage(desc.resolvedPath);
    } catch (const ImageError& e) {
        throw ImageError(std::string(e.what()) + " (texture '" + name + "')");
    }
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
    // A texture whose file holds the bytes of a decode some texture still holds shares it.
    // The decode kept is exactly the bytes it is kept under, whatever a writer does to the
    // file meanwhile: they are read whole, then hashed and decoded.
    const std::string key = desc.resolvedPath.string();
    Texture t;
    t.kind_ = TextureDesc::Kind::File;
    const OpenFile file(desc.resolvedPath, name);
    std::vector<char> chunk;
    // First the digest alone, chunk by chunk (a fresh buffer of the whole file would cost a
    // page fault per 4 KiB, more than the hash).
    FileDigest now;
    if (file.isSharable() &&
        file.readChunks(chunk, [&](const char* data, std::size_t n) { now.add(data, n); })) {
        t.pixels_ = TexelCache::instance().find(key, now, t.width_, t.height_);
        if (t.pixels_)
            return t;
    }
    std::optional<std::string> bytes;
    if (file.isSharable()) {
        bytes.emplace();
        if (!file.readChunks(chunk,
                             [&](const char* data, std::size_t n) { bytes->append(data, n); }))
            bytes.reset();
    }
    const FileDigest digest = bytes ? FileDigest::of(*bytes) : FileDigest{};
    std::optional<Image> img =
        bytes ? readImageFromMemory(desc.resolvedPath, *bytes) : std::nullopt;
    const bool fromBytes = img.has_value();
    if (!img)  // too large, unreadable, or a format read only from its path: not shared
        img = readTextureFile(name, desc);
    t.width_ = img->width();
    t.height_ = img->height();
    t.pixels_ = std::make_shared<const Texels>(checkedTexels(*img, name, desc));
    if (fromBytes)
        TexelCache::instance().keep(key, digest, t.width_, t.height_, t.pixels_);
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
