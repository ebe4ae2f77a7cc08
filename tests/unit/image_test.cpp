// SPDX-License-Identifier: MIT
// Image output (PNG display transform, EXR linear), texture lookups, atomic writes.
#include <sys/stat.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "file_size_limit.h"
#include "image/image.h"
#include "render/texture.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace irt {
namespace {
namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("irt-test-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

std::string readAll(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

TEST(Image, SrgbEncodingClampsAndEncodes) {
    EXPECT_EQ(encodeSrgb8(-1.0f), 0);
    EXPECT_EQ(encodeSrgb8(0.0f), 0);
    EXPECT_EQ(encodeSrgb8(1.0f), 255);
    EXPECT_EQ(encodeSrgb8(7.0f), 255);
    EXPECT_EQ(encodeSrgb8(0.5f), 188);  // 1.055·0.5^(1/2.4) − 0.055 = 0.7354
    EXPECT_EQ(encodeSrgb8(std::nanf("")), 0);
}

// The table encodes bitwise as the formula does: on every float in [0, 1] where the code
// changes within 2^14 neighbours (each change exhaustively), on every 61st float elsewhere,
// and on the values outside.
TEST(Image, SrgbTableMatchesTheFormulaBitwise) {
    auto same = [](std::uint32_t bits) {
        const float x = std::bit_cast<float>(bits);
        return encodeSrgb8(x) == encodeSrgb8Formula(x);
    };
    const std::uint32_t one = std::bit_cast<std::uint32_t>(1.0f);
    std::uint64_t mismatches = 0, changes = 0;
    for (std::uint32_t lo = 0; lo < one; lo += 1u << 14) {
        const std::uint32_t hi = lo + (1u << 14) - 1;
        if (encodeSrgb8Formula(std::bit_cast<float>(lo)) ==
            encodeSrgb8Formula(std::bit_cast<float>(hi))) {
            for (std::uint32_t b = lo; b <= hi; b += 61) mismatches += !same(b);
            mismatches += !same(hi);
            continue;
        }
        ++changes;
        for (std::uint32_t b = lo; b <= hi; ++b) mismatches += !same(b);
    }
    EXPECT_EQ(changes, 255u);  // every code boundary was checked exhaustively
    EXPECT_EQ(mismatches, 0u);
    for (float x : {-0.0f, -1e-30f, -2.0f, 1.0f, std::nextafter(1.0f, 0.0f), 1.5f, 1e30f,
                    std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                    std::numeric_limits<float>::denorm_min(), std::nanf("")})
        EXPECT_EQ(encodeSrgb8(x), encodeSrgb8Formula(x)) << x;
}

TEST(Image, ExrKeepsLinearUnclampedRadiance) {
    const fs::path dir = tempDir("exr");
    Image img(3, 2);
    img.at(0, 0) = {2.5f, 0.125f, 0.0f};
    img.at(2, 1) = {0.3f, 17.0f, 1e-4f};
    writeImage(img, dir / "a.exr");
    const Image back = readImage(dir / "a.exr");
    ASSERT_EQ(back.width(), 3);
    ASSERT_EQ(back.height(), 2);
    EXPECT_EQ(back.at(0, 0), img.at(0, 0));
    EXPECT_EQ(back.at(2, 1), img.at(2, 1));
    fs::remove_all(dir);
}

TEST(Image, PngRoundTripsThroughSrgb) {
    const fs::path dir = tempDir("png");
    Image img(2, 1);
    img.at(0, 0) = {0.5f, 1.0f, 3.0f};
    img.at(1, 0) = {0.0f, 0.2f, 0.9f};
    writeImage(img, dir / "a.png");
    const Image back = readImage(dir / "a.png");
    for (int i = 0; i < 2; ++i)
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(back.at(i, 0)[k], std::min(img.at(i, 0)[k], 1.0f), 0.01f);
    fs::remove_all(dir);
}

// Textures come in the file's own format, converted after the read: 16-bit and grey PNGs
// decode like 8-bit RGB ones, and grey with alpha is grey (alpha ignored, colour not
// multiplied by it).
TEST(Image, SixteenBitAndGreyPngsDecode) {
    const fs::path dir = tempDir("png16");
    for (const int channels : {1, 2, 3}) {
        const std::string file = (dir / ("c" + std::to_string(channels) + ".png")).string();
        auto out = OIIO::ImageOutput::create(file);
        ASSERT_TRUE(out);
        const OIIO::ImageSpec spec(2, 1, channels, OIIO::TypeDesc::UINT16);
        ASSERT_TRUE(out->open(file, spec));
        std::vector<std::uint16_t> values(size_t(2 * channels));
        for (size_t v = 0; v < values.size(); ++v)
            values[v] = std::uint16_t(v % 2 == 0 ? 65535 : 32768 + 1000 * v);
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT16, values.data()));
        out->close();
        const Image back = readImage(file);
        ASSERT_EQ(back.width(), 2);
        for (int i = 0; i < 2; ++i)
            for (int k = 0; k < 3; ++k) {
                const std::uint16_t v = values[size_t(i * channels + (channels < 3 ? 0 : k))];
                const float c = float(v) / 65535.0f;  // sRGB-encoded, as PNGs are
                const float linear =
                    c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
                EXPECT_NEAR(back.at(i, 0)[k], linear, 1e-5f);
            }
    }
    fs::remove_all(dir);
}

TEST(Image, FailedWriteLeavesOldFileAndNoTemporary) {
    const fs::path dir = tempDir("fail");
    writeFileAtomic(dir / "keep.png", "old contents");
    EXPECT_THROW(writeImage(Image(1, 1), dir / "missing" / "x.png"), Error);
    EXPECT_THROW(writeImage(Image(1, 1), dir / "x.tiff"), ImageError);
    EXPECT_EQ(readAll(dir / "keep.png"), "old contents");
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1);
    fs::remove_all(dir);
}

TEST(Image, ReadingGarbageIsAnImageErrorNamingTheFile) {
    const fs::path dir = tempDir("garbage");
    writeFileAtomic(dir / "bad.png", "this is not a png");
    try {
        readImage(dir / "bad.png");
        FAIL() << "expected ImageError";
    } catch (const ImageError& e) {
        EXPECT_NE(std::string(e.what()).find("bad.png"), std::string::npos);
    }
    fs::remove_all(dir);
}

TEST(Image, AGifOfAHugeScreenIsRefusedBeforeItIsDecoded) {
    // 29 bytes: a GIF's header, its logical screen and its trailer. OpenImageIO allocates
    // the screen when it opens the file: 65535² threw a length error past every handler
    // (an "internal error" with no file named), 40000² took 2 GB (the fuzz review).
    const fs::path dir = tempDir("gifscreen");
    for (int side : {65535, 40000, 8193}) {
        std::string gif = "GIF89a";
        gif += char(side & 0xff);
        gif += char(side >> 8);
        gif += char(side & 0xff);
        gif += char(side >> 8);
        gif += std::string("\0\0\0", 3);
        gif += std::string(15, '\0');
        gif += char(0x3b);
        writeFileAtomic(dir / "screen.gif", gif);
        for (bool fromMemory : {false, true}) {
            SCOPED_TRACE(side);
            if (fromMemory) {
                EXPECT_FALSE(readImageFromMemory(dir / "screen.gif", gif));
                continue;
            }
            try {
                readImage(dir / "screen.gif");
                ADD_FAILURE() << "read";
            } catch (const ImageError& e) {
                EXPECT_NE(std::string(e.what()).find("screen.gif: image is too large"),
                          std::string::npos)
                    << e.what();
            }
        }
    }
    fs::remove_all(dir);
}

TEST(AtomicFile, ReplacesContents) {
    const fs::path dir = tempDir("atomic");
    writeFileAtomic(dir / "f.txt", "one");
    writeFileAtomic(dir / "f.txt", "two");
    EXPECT_EQ(readAll(dir / "f.txt"), "two");
    // A name near the 255-byte limit still gets a temporary file.
    const fs::path longName = dir / (std::string(250, 'n') + ".txt");
    writeFileAtomic(longName, "long");
    EXPECT_EQ(readAll(longName), "long");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
    fs::remove_all(dir);
}

TEST(AtomicFile, NeverReplacesAPipeADeviceLinkOrAFolder) {
    // Renaming over them would turn a FIFO, or /dev/null reached through a link, into a
    // regular file (found by a bad-input hunt: --stats on a device node).
    const fs::path dir = tempDir("atomic-special");
    ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
    fs::create_symlink("/dev/null", dir / "null-link");
    fs::create_directory(dir / "folder");
    for (const char* name : {"fifo", "null-link", "folder"}) {
        try {
            writeFileAtomic(dir / name, "x");
            ADD_FAILURE() << name << " was replaced";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    }
    EXPECT_EQ(fs::status(dir / "fifo").type(), fs::file_type::fifo);
    EXPECT_TRUE(fs::is_symlink(dir / "null-link"));
    EXPECT_TRUE(fs::is_directory(dir / "folder"));
    EXPECT_EQ(fs::status("/dev/null").type(), fs::file_type::character);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);
    fs::remove_all(dir);
}

TEST(AtomicFile, WritesThroughASymbolicLinkAndKeepsIt) {
    // A scene or image reached through a link (a shared library of scenes) is saved where
    // the link points, as an editor saves; renaming over the link replaced it with a copy.
    const fs::path dir = tempDir("atomic-link");
    fs::create_directories(dir / "library" / "sub");
    writeFileAtomic(dir / "library" / "scene.json", "old");
    fs::create_symlink("library/scene.json", dir / "link.json");   // relative
    fs::create_symlink(dir / "link.json", dir / "sub-link.json");  // a link to a link
    fs::create_symlink("../absent.json", dir / "library" / "sub" / "dangling.json");
    writeFileAtomic(dir / "sub-link.json", "new");
    EXPECT_EQ(readAll(dir / "library" / "scene.json"), "new");
    EXPECT_TRUE(fs::is_symlink(dir / "link.json"));
    EXPECT_TRUE(fs::is_symlink(dir / "sub-link.json"));
    // A dangling link creates the file it names, relative to the link's own folder.
    writeFileAtomic(dir / "library" / "sub" / "dangling.json", "made");
    EXPECT_EQ(readAll(dir / "library" / "absent.json"), "made");
    EXPECT_TRUE(fs::is_symlink(dir / "library" / "sub" / "dangling.json"));
    // No temporary is left anywhere.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir / "library"), fs::directory_iterator()), 3);
    // A loop is an error naming the file, and writes nothing.
    fs::create_symlink("loop-b", dir / "loop-a");
    fs::create_symlink("loop-a", dir / "loop-b");
    try {
        writeFileAtomic(dir / "loop-a", "x");
        ADD_FAILURE() << "a link loop was written";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("loop-a: cannot write: too many levels"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 5);
    fs::remove_all(dir);
}

TEST(AtomicFile, StagedFilesReplaceTheirTargetsOnlyWhenCommitted) {
    const fs::path dir = tempDir("staged");
    writeFileAtomic(dir / "a.txt", "old a");
    writeFileAtomic(dir / "b.txt", "old b");
    {
        StagedFile a(dir / "a.txt", "new a");
        EXPECT_EQ(readAll(dir / "a.txt"), "old a");  // written beside it, not over it
        EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);
        // The second output cannot be written: the first is then dropped, uncommitted.
        irt::testing::withFileSizeLimit(
            4, [&] { EXPECT_THROW(StagedFile(dir / "b.txt", "new b, too long"), Error); });
    }
    EXPECT_EQ(readAll(dir / "a.txt"), "old a");
    EXPECT_EQ(readAll(dir / "b.txt"), "old b");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
    std::vector<StagedFile> both;
    both.emplace_back(dir / "a.txt", "new a");
    both.emplace_back(dir / "b.txt", "new b");
    for (StagedFile& f : both) f.commit();
    EXPECT_EQ(readAll(dir / "a.txt"), "new a");
    EXPECT_EQ(readAll(dir / "b.txt"), "new b");
    both.clear();  // committed: nothing left to remove
    EXPECT_EQ(readAll(dir / "a.txt"), "new a");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
    fs::remove_all(dir);
}

TEST(Image, AWriteThatRunsOutOfSpaceFailsAndKeepsTheOldFile) {
    // RLIMIT_FSIZE makes write() fail part-way (EFBIG), as a full disk would. OIIO's PNG
    // writer does not report that, so a PNG written straight to disk was truncated and
    // reported as saved.
    const fs::path dir = tempDir("image-full");
    Image image(64, 48);
    for (size_t p = 0; p < image.pixels().size(); ++p)
        image.pixels()[p] = Color(double(p % 97) / 97.0, double(p % 13) / 13.0, 0.5);
    for (const char* name : {"old.png", "old.exr"}) {
        const fs::path file = dir / name;
        writeFileAtomic(file, "old contents");
        bool threw = false;
        irt::testing::withFileSizeLimit(1024, [&] {
            try {
                writeImage(image, file);
            } catch (const ImageError& e) {
                threw = true;
                EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
            }
        });
        EXPECT_TRUE(threw) << name;
        EXPECT_EQ(readAll(file), "old contents") << name;
    }
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
    fs::remove_all(dir);
}

TEST(Texture, CheckerAlternates) {
    TextureDesc d;
    d.kind = TextureDesc::Kind::Checker;
    d.checkerColors = {Color(0.1), Color(0.9)};
    d.checkerScale = 4;
    const Texture t = Texture::make("c", d);
    EXPECT_EQ(t.lookup({0.1, 0.1}), Color(0.1));
    EXPECT_EQ(t.lookup({0.3, 0.1}), Color(0.9));
    EXPECT_EQ(t.lookup({0.3, 0.3}), Color(0.1));
    EXPECT_EQ(t.lookup({-0.1, 0.1}), Color(0.9));
}

// A texel is a reflectance like any colour of the scene: a float file's NaN, infinity,
// negative or huge value is refused, naming the file, the texel and the texture; so is an
// image that would decode to more than 8192 x 8192 texels, whatever its file's size.
TEST(Texture, RefusesValuesNoColourMayHaveAndImagesTooLarge) {
    const fs::path dir = tempDir("texvalues");
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    for (const float bad : {nan, inf, -inf, -0.5f, 1e16f}) {
        Image img(3, 2);
        img.at(2, 1) = {0.5f, bad, 0.5f};
        writeImage(img, dir / "t.exr");
        TextureDesc d;
        d.kind = TextureDesc::Kind::File;
        d.resolvedPath = dir / "t.exr";
        try {
            Texture::make("wood", d);
            ADD_FAILURE() << "accepted " << bad;
        } catch (const ImageError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("t.exr: pixel (2, 1) channel 1 is "), std::string::npos) << what;
            EXPECT_NE(what.find("(texture 'wood')"), std::string::npos) << what;
        }
    }
    Image ok(1, 1);
    ok.at(0, 0) = {0.0f, 1e15f, 3.0f};
    writeImage(ok, dir / "ok.exr");
    TextureDesc d;
    d.kind = TextureDesc::Kind::File;
    d.resolvedPath = dir / "ok.exr";
    EXPECT_EQ(Texture::make("ok", d).lookup({0.5, 0.5}).z, 3.0);
    // 8193 x 8192 grey, 8-bit: 64 MiB of texels in a file of a few hundred KB.
    {
        const std::string file = (dir / "big.png").string();
        auto out = OIIO::ImageOutput::create(file);
        ASSERT_TRUE(out);
        ASSERT_TRUE(out->open(file, OIIO::ImageSpec(8193, 8192, 1, OIIO::TypeDesc::UINT8)));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8,
                                     std::vector<std::uint8_t>(size_t(8193) * 8192, 128).data()));
        out->close();
    }
    try {
        readImage(dir / "big.png");
        ADD_FAILURE() << "read an image of 8193 x 8192";
    } catch (const ImageError& e) {
        EXPECT_NE(std::string(e.what()).find("big.png: image is too large (8193x8192x1"),
                  std::string::npos)
            << e.what();
    }
    fs::remove_all(dir);
}

/// Writes a 4 × 4 binary PPM of one 8-bit colour at `path`, in place (the same inode, and
/// the same size whatever the colour).
void writeFlatInPlace(const fs::path& path, unsigned char r, unsigned char g, unsigned char b) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << "P6\n4 4\n255\n";
    for (int i = 0; i < 16; ++i) out << r << g << b;
}

TEST(Texture, ScenesShareTheTexelsOfAFileThatHoldsTheSameBytes) {
    const fs::path dir = tempDir("texshare");
    TextureDesc d;
    d.kind = TextureDesc::Kind::File;
    d.resolvedPath = dir / "wood.ppm";
    writeFlatInPlace(d.resolvedPath, 128, 128, 128);
    // A texture made of it shares the decode of one that still holds it.
    const Texture first = Texture::make("wood", d);
    const Texture shared = Texture::make("wood", d);
    EXPECT_TRUE(shared.sharesTexels(first));
    EXPECT_TRUE(shared.sameContent(first));

    // Rewritten in place at once with other texels of the same size, its time set back as
    // cp -p does (on a file system with coarse or no change times, nothing else would
    // tell): the next texture has the new texels.
    const auto modified = fs::last_write_time(d.resolvedPath);
    const auto size = fs::file_size(d.resolvedPath);
    writeFlatInPlace(d.resolvedPath, 230, 25, 25);
    fs::last_write_time(d.resolvedPath, modified);
    ASSERT_EQ(fs::file_size(d.resolvedPath), size);
    const Texture red = Texture::make("wood", d);
    EXPECT_FALSE(red.sharesTexels(first));
    EXPECT_FALSE(red.sameContent(first));
    EXPECT_GT(red.texel(0, 0).x, 0.75);
    EXPECT_NEAR(first.texel(0, 0).x, 0.216, 0.01);  // what a scene built before holds stays

    // A FIFO in its place is refused at once (opening it to read would wait for a writer).
    const fs::path fifo = dir / "pipe.ppm";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    TextureDesc p = d;
    p.resolvedPath = fifo;
    try {
        Texture::make("pipe", p);
        ADD_FAILURE() << "read a FIFO";
    } catch (const ImageError& e) {
        EXPECT_NE(std::string(e.what()).find("pipe.ppm: cannot read image: not a regular file"),
                  std::string::npos)
            << e.what();
    }

    // Put back as it was: its first texels again.
    writeFlatInPlace(d.resolvedPath, 128, 128, 128);
    const Texture back = Texture::make("wood", d);
    EXPECT_FALSE(back.sharesTexels(red));
    EXPECT_TRUE(back.sameContent(first));
    fs::remove_all(dir);
}

TEST(Image, ReadFromMemoryDecodesTheBytesGivenNotTheFile) {
    // The texture cache keeps a decode under the digest of the bytes it was given: a decode
    // of the file as it is by then would be kept under the wrong bytes.
    const fs::path dir = tempDir("frommemory");
    for (const char* ext : {".png", ".exr", ".ppm"}) {
        const fs::path a = dir / (std::string("a") + ext), b = dir / (std::string("b") + ext);
        Image small(8, 8), wide(16, 4);
        for (auto& p : small.pixels()) p = {0.8f, 0.1f, 0.1f};
        for (auto& p : wide.pixels()) p = {0.1f, 0.1f, 0.8f};
        if (std::string(ext) == ".ppm") {
            std::ofstream(a, std::ios::binary) << "P6\n8 8\n255\n" << std::string(8 * 8 * 3, 'x');
            std::ofstream(b, std::ios::binary) << "P6\n16 4\n255\n" << std::string(16 * 4 * 3, 'y');
        } else {
            writeImage(small, a);
            writeImage(wide, b);
        }
        const std::string bytes = readAll(a);
        const std::optional<Image> got = readImageFromMemory(b, bytes);  // b holds the other
        ASSERT_TRUE(got) << ext;
        EXPECT_EQ(got->width(), 8) << ext;
        EXPECT_EQ(got->height(), 8) << ext;
        // And with no file at the path at all.
        const std::optional<Image> none =
            readImageFromMemory(dir / (std::string("gone") + ext), bytes);
        ASSERT_TRUE(none) << ext;
        EXPECT_EQ(none->width(), 8) << ext;
    }
    fs::remove_all(dir);
}

TEST(Texture, BilinearBetweenTexelCentresWithBottomRowAtVZero) {
    // 2x2: top row red/green, bottom row blue/white.
    const Texture t = Texture::fromPixels(2, 2, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}});
    auto near = [](const Color& a, const Color& b) { return glm::length(a - b) < 1e-12; };
    EXPECT_TRUE(near(t.lookup({0.25, 0.25}), Color(0, 0, 1)));     // bottom-left texel centre
    EXPECT_TRUE(near(t.lookup({0.75, 0.75}), Color(0, 1, 0)));     // top-right
    EXPECT_TRUE(near(t.lookup({0.5, 0.25}), Color(0.5, 0.5, 1)));  // between the bottom two
    EXPECT_TRUE(near(t.lookup({0.5, 0.5}), Color(0.5, 0.5, 0.5)));
}

}  // namespace
}  // namespace irt
