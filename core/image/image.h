// SPDX-License-Identifier: MIT
//
// Images of linear RGB radiance (float), and writing them: EXR keeps the linear values
// unclamped; PNG (8-bit) gets the display transform, clamp then sRGB encode (SPEC 1).
// Writes are atomic: a temporary file in the same folder, renamed on success, so an
// existing file is never left half-written.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include <glm/common.hpp>
#include <glm/vec3.hpp>
#include <limits>

#include "util/atomic_file.h"
#include "util/frame_memory.h"

namespace irt {

/// A radiance as an image holds it: in float, a value beyond a float's range (3.4e38, which
/// a colour of 1e15 lit by a light of 1e15 through a texture of 1e15 passes) at the largest
/// float, so that no image holds an infinity. Clamping keeps |a − b| ≤ ε·max(b, τ) for the
/// clamped a and b wherever it held for the radiances.
inline glm::vec3 toPixel(const glm::dvec3& radiance) {
    return glm::vec3(glm::min(radiance, glm::dvec3(std::numeric_limits<float>::max())));
}

class Image {
public:
    Image() = default;
    Image(int width, int height)
        : width_(width), height_(height), pixels_(size_t(width) * height) {}

    int width() const { return width_; }
    int height() const { return height_; }
    glm::vec3& at(int i, int j) { return pixels_[size_t(j) * width_ + i]; }
    const glm::vec3& at(int i, int j) const { return pixels_[size_t(j) * width_ + i]; }
    const FrameVector<glm::vec3>& pixels() const { return pixels_; }
    FrameVector<glm::vec3>& pixels() { return pixels_; }

private:
    int width_ = 0, height_ = 0;
    FrameVector<glm::vec3> pixels_;  ///< row-major, row 0 at the top
};

/// The 8-bit sRGB encoding of a linear value, after clamping to [0, 1] (NaN: 0). By table:
/// bitwise encodeSrgb8Formula, 2–3× faster.
unsigned char encodeSrgb8(float linear);
/// The same by the sRGB formula, a pow per call: the reference the table is built from.
unsigned char encodeSrgb8Formula(float linear);

/// Whether `path`'s extension names a format writeImage() supports (.png, .exr).
bool isWritableImagePath(const std::filesystem::path& path);

/// Writes `image` to `path` (.png or .exr) atomically. Throws ImageError naming the file.
void writeImage(const Image& image, const std::filesystem::path& path);
/// writeImage's first half: the image encoded and written beside `path`, to be committed
/// with the other outputs of a command (util/atomic_file.h). Throws ImageError.
StagedFile stageImage(const Image& image, const std::filesystem::path& path);

/// Reads an image as linear RGB (8-bit formats are linearised from sRGB). Throws
/// ImageError naming the file.
Image readImage(const std::filesystem::path& path);
/// readImage of `bytes`, the contents of the file at `path` (whose name picks the format),
/// decoded from memory, so that the pixels are exactly those bytes'. nullopt when the
/// format's reader cannot read from memory, or the bytes do not decode (readImage of the
/// path then says why).
std::optional<Image> readImageFromMemory(const std::filesystem::path& path, std::string_view bytes);

}  // namespace irt
