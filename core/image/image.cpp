// SPDX-License-Identifier: MIT
#include "image/image.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <string>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "util/atomic_file.h"
#include "util/error.h"

namespace irt {
namespace {

std::string lowerExtension(const std::filesystem::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}

float decodeSrgb(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

/// OpenImageIO's error text on one line: it keeps one line per message its plugin gave
/// (a bad PNG gives three), and irt's messages are one line each (file: place: what).
std::string oneLine(const std::string& oiioError) {
    std::string out;
    size_t from = 0;
    while (from <= oiioError.size()) {
        size_t to = oiioError.find('\n', from);
        if (to == std::string::npos)
            to = oiioError.size();
        std::string line = oiioError.substr(from, to - from);
        while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back())))
            line.pop_back();
        if (!line.empty())
            out += (out.empty() ? "" : "; ") + line;
        from = to + 1;
    }
    return out.empty() ? "unknown error" : out;
}

}  // namespace

unsigned char encodeSrgb8Formula(float linear) {
    float c = std::isnan(linear) ? 0.0f : std::clamp(linear, 0.0f, 1.0f);
    c = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return static_cast<unsigned char>(std::lround(c * 255.0f));
}

namespace {

/// encodeSrgb8Formula by table, bitwise the same: a value in (0, 1) is bucketed by the top
/// bits of its float (2⁻⁹ relative width; an 8-bit code spans ≥ 2⁻⁷), and each bucket holds
/// its first value's code and the first float in it whose code is one more (found by
/// bisection on the formula, which is monotonic). A 1200×900 frame's channels took 30–43 ms
/// with a pow each, and take 9–19 ms so (smooth or random values).
class SrgbTable {
public:
    static constexpr int kShift = 14;

    SrgbTable() {
        const std::uint32_t last = std::bit_cast<std::uint32_t>(1.0f) >> kShift;
        code_.resize(last);
        step_.resize(last);
        formula_.resize(last);
        for (std::uint32_t b = 0; b < last; ++b) {
            const std::uint32_t lo = b << kShift, hi = ((b + 1) << kShift) - 1;
            const unsigned char first = encodeSrgb8Formula(std::bit_cast<float>(lo));
            const unsigned char end = encodeSrgb8Formula(std::bit_cast<float>(hi));
            code_[b] = first;
            step_[b] = std::numeric_limits<float>::infinity();
            if (end == first)
                continue;
            if (end != first + 1) {
                formula_[b] = true;  // never on this curve; the formula stays right anyway
                continue;
            }
            std::uint32_t a = lo, z = hi;  // code(a) = first, code(z) = first + 1
            while (z - a > 1) {
                const std::uint32_t m = a + (z - a) / 2;
                (encodeSrgb8Formula(std::bit_cast<float>(m)) == first ? a : z) = m;
            }
            step_[b] = std::bit_cast<float>(z);
        }
    }

    unsigned char encode(float linear) const {
        if (!(linear > 0.0f))  // NaN too
            return 0;
        if (linear >= 1.0f)
            return 255;
        const std::uint32_t b = std::bit_cast<std::uint32_t>(linear) >> kShift;
        if (formula_[b])
            return encodeSrgb8Formula(linear);
        return static_cast<unsigned char>(code_[b] + (linear >= step_[b] ? 1 : 0));
    }

private:
    std::vector<unsigned char> code_;
    std::vector<float> step_;
    std::vector<bool> formula_;
};

}  // namespace

unsigned char encodeSrgb8(float linear) {
    static const SrgbTable table;
    return table.encode(linear);
}

bool isWritableImagePath(const std::filesystem::path& path) {
    const std::string e = lowerExtension(path);
    return e == ".png" || e == ".exr";
}

void writeImage(const Image& image, const std::filesystem::path& path) {
    StagedFile staged = stageImage(image, path);
    try {
        staged.commit();
    } catch (const ImageError&) {
        throw;
    } catch (const Error& e) {
        throw ImageError(e.what());
    }
}

StagedFile stageImage(const Image& image, const std::filesystem::path& path) {
    if (!isWritableImagePath(path))
        throw ImageError(path.string() + ": unsupported image type (use .png or .exr)");
    // Encoded in memory, then staged by StagedFile, which checks every write: OIIO's PNG
    // writer does not report a full disk, and would leave a truncated file.
    const bool png = lowerExtension(path) == ".png";
    const std::string name = path.filename().string();
    auto out = OIIO::ImageOutput::create(name);
    if (!out || !out->supports("ioproxy"))
        throw ImageError(
            path.string() + ": cannot write: " +
            (out ? "the image writer cannot write to memory" : oneLine(OIIO::geterror())));
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput memory(encoded);
    OIIO::ImageSpec spec(image.width(), image.height(), 3,
                         png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    bool ok = out->set_ioproxy(&memory) && out->open(name, spec);
    if (ok && png) {
        std::vector<unsigned char> bytes(image.pixels().size() * 3);
        for (size_t p = 0; p < image.pixels().size(); ++p)
            for (int k = 0; k < 3; ++k) bytes[p * 3 + k] = encodeSrgb8(image.pixels()[p][k]);
        ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    } else if (ok) {
        ok = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels().data());
    }
    const std::string why = ok ? std::string() : oneLine(out->geterror());
    ok = out->close() && ok;
    if (!ok)
        throw ImageError(path.string() + ": cannot write: " + why);
    try {
        return StagedFile(
            path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
    } catch (const Error& e) {
        throw ImageError(e.what());
    }
}

namespace {

/// How images are opened: a texture's colour is its own, whatever its alpha, so it is read
/// unpremultiplied (OIIO multiplies a PNG's colour by its alpha unless told not to).
OIIO::ImageSpec readConfig() {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    return config;
}

/// Reads the pixels of the image `in` has open (the file at `path`, which names it).
Image readOpened(OIIO::ImageInput* in, const std::filesystem::path& path) {
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw ImageError(path.string() + ": image has no pixels");
    if (spec.depth != 1)
        throw ImageError(path.string() + ": a volume image (depth " + std::to_string(spec.depth) +
                         ") is not a texture");
    // 8192 x 8192 texels at most: a small file (a PNG of one grey) can decode to gigabytes.
    if (size_t(spec.width) * size_t(spec.height) > (size_t(1) << 26) || spec.nchannels > 64)
        throw ImageError(path.string() + ": image is too large (" + std::to_string(spec.width) +
                         "x" + std::to_string(spec.height) + "x" + std::to_string(spec.nchannels) +
                         "; at most 8192x8192 pixels and 64 channels)");
    // Read in the file's own format, then convert: a read that converts makes OIIO allocate
    // a 64 MB buffer of scanlines, whatever the image's height (ImageInput::read_scanlines).
    const size_t values = size_t(spec.width) * spec.height * spec.nchannels;
    std::vector<float> raw(values);
    const bool oneFormat = spec.channelformats.empty();
    std::vector<unsigned char> native(oneFormat ? spec.image_bytes() : 0);
    const bool read =
        oneFormat ? in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeUnknown, native.data())
                  : in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, raw.data());
    if (!read)
        throw ImageError(path.string() + ": cannot read image: " + oneLine(in->geterror()));
    if (oneFormat && !OIIO::convert_pixel_values(spec.format, native.data(), OIIO::TypeDesc::FLOAT,
                                                 raw.data(), int(values)))
        throw ImageError(path.string() + ": cannot convert its pixels from " + spec.format.c_str() +
                         " to float");
    const bool encoded = !spec.format.is_floating_point();
    // Grey (and grey with alpha) gives all three channels its one value; alpha is ignored.
    const bool grey = spec.nchannels < 3;
    Image img(spec.width, spec.height);
    for (size_t p = 0; p < img.pixels().size(); ++p)
        for (int k = 0; k < 3; ++k) {
            const float v = raw[p * spec.nchannels + (grey ? 0 : k)];
            img.pixels()[p][k] = encoded ? decodeSrgb(v) : v;
        }
    return img;
}

/// OpenImageIO's GIF reader allocates the canvas of the file's logical screen when it
/// opens it, before its spec can be checked: a 29-byte GIF of 65535² asked for 4 GB. The
/// screen's size is in the first 10 bytes, so it is checked here first.
void refuseAHugeGifScreen(std::string_view head, const std::filesystem::path& path) {
    if (head.size() < 10 || (head.substr(0, 6) != "GIF87a" && head.substr(0, 6) != "GIF89a"))
        return;
    const auto u16 = [&](std::size_t at) {
        return std::size_t(static_cast<unsigned char>(head[at])) |
               std::size_t(static_cast<unsigned char>(head[at + 1])) << 8;
    };
    const std::size_t w = u16(6), h = u16(8);
    if (w * h > (std::size_t(1) << 26))
        throw ImageError(path.string() + ": image is too large (a GIF screen of " +
                         std::to_string(w) + "x" + std::to_string(h) +
                         "; at most 8192x8192 pixels)");
}

/// `read` (an open and read through OpenImageIO), its library's own exceptions (a failed
/// allocation, a length error) as the file's ImageError.
template <typename F>
auto guarded(const std::filesystem::path& path, F&& read) {
    try {
        return read();
    } catch (const ImageError&) {
        throw;
    } catch (const std::exception& e) {
        throw ImageError(path.string() + ": cannot read image: " + e.what());
    }
}

}  // namespace

Image readImage(const std::filesystem::path& path) {
    // Opening a FIFO (or a device) would wait for a writer: only a regular file is read.
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
        throw ImageError(path.string() + ": cannot read image: not a regular file");
    {
        std::ifstream file(path, std::ios::binary);
        char head[10] = {};
        file.read(head, sizeof head);
        refuseAHugeGifScreen(std::string_view(head, std::size_t(file.gcount())), path);
    }
    return guarded(path, [&] {
        const OIIO::ImageSpec config = readConfig();
        auto in = OIIO::ImageInput::open(path.string(), &config);
        if (!in)
            throw ImageError(path.string() + ": cannot read image: " + oneLine(OIIO::geterror()));
        return readOpened(in.get(), path);
    });
}

std::optional<Image> readImageFromMemory(const std::filesystem::path& path,
                                         std::string_view bytes) {
    OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
    OIIO::ImageSpec config = readConfig();
    // With a configuration, OpenImageIO 2.4's open() opens the file by its name unless the
    // configuration itself names the proxy (its "oiio:ioproxy" attribute).
    void* proxyPointer = &proxy;
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxyPointer);
    try {
        refuseAHugeGifScreen(bytes.substr(0, 10), path);
        return guarded(path, [&]() -> std::optional<Image> {
            auto in = OIIO::ImageInput::open(path.string(), &config, &proxy);
            // A reader that cannot read from memory may have opened the file by its name.
            if (!in || !in->supports("ioproxy")) {
                (void)OIIO::geterror();  // not this caller's error: the path's read says its own
                return std::nullopt;
            }
            return readOpened(in.get(), path);
        });
    } catch (const ImageError&) {
        return std::nullopt;
    }
}

}  // namespace irt
