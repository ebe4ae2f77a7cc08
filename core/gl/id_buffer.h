// SPDX-License-Identifier: MIT
//
// The id buffer of SPEC 5: convex polygons in pixel coordinates, each with a 32-bit id,
// drawn by OpenGL into an off-screen RGBA8 framebuffer of the image size (R = the id's low
// byte … A = its high byte; 0 = nothing drawn) and read back as one id per pixel.
//
// Geometry. The polygons arrive already projected: the reprojection (interp/reprojection.h)
// maps each clipped back face through the camera's own projection (render/camera.h) in
// double precision and clips it to the image. GL only rasterises, with its pixel-centre
// rule: pixel (i, j), i from the left and j from the top, is covered when its centre
// (i + ½, j + ½), the point the CPU eye ray goes through, is inside. Where polygons
// overlap, the one drawn later wins.
//
// Contexts. IdBuffer works in whatever context is current when it is made, used and
// destroyed, reaching GL only through the loader it was given (so the Qt studio can hand in
// QOpenGLContext::getProcAddress). GlIdRasterizer owns a headless context (gl/gl_context.h)
// and makes it current on the calling thread around each draw, under a mutex: any thread
// may call it, one at a time.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "geometry/ray.h"
#include "gl/gl_context.h"
#include "util/frame_memory.h"

namespace irt {

/// A convex polygon in pixel coordinates (x right, y down) and its id (non-zero).
struct IdPolygon {
    static constexpr int kMaxVertices = 12;
    std::uint32_t id = 0;
    int count = 0;
    std::array<Vec2, kMaxVertices> v{};
};

/// One id per pixel, row-major, top row first. Frame-sized: its block is kept for the next
/// frame's (util/frame_memory.h), whose pages then need not fault in again.
using IdImage = FrameVector<std::uint32_t>;

/// Anything that turns id polygons into an id image.
class IdRasterizer {
public:
    virtual ~IdRasterizer() = default;
    virtual IdImage rasterize(int width, int height, std::span<const IdPolygon> polygons) = 0;
    virtual std::string description() const = 0;
};

/// The GL objects of the id buffer; every call needs its context current.
class IdBuffer {
public:
    /// Loads the GL functions and compiles the shaders; throws irt::Error if the context
    /// lacks OpenGL 3.3 core functionality.
    explicit IdBuffer(const GlLoader& loader);
    ~IdBuffer();
    IdBuffer(const IdBuffer&) = delete;
    IdBuffer& operator=(const IdBuffer&) = delete;

    /// Clears a width × height framebuffer to 0, draws the polygons in order and reads the
    /// ids back, row-major with the top row first.
    IdImage draw(int width, int height, std::span<const IdPolygon> polygons);

private:
    struct Gl;
    std::unique_ptr<Gl> gl_;
    unsigned program_ = 0, vao_ = 0, vbo_ = 0, fbo_ = 0, colour_ = 0;
    int sizeUniform_ = -1;
    int width_ = 0, height_ = 0;
};

/// An IdRasterizer over a context of its own.
class GlIdRasterizer final : public IdRasterizer {
public:
    /// Throws irt::Error when the context cannot be made current or lacks GL 3.3.
    explicit GlIdRasterizer(std::unique_ptr<GlContext> context);
    ~GlIdRasterizer() override;
    IdImage rasterize(int width, int height, std::span<const IdPolygon> polygons) override;
    std::string description() const override { return context_->description(); }

private:
    std::mutex mutex_;  ///< one draw at a time: the context is current on one thread
    std::unique_ptr<GlContext> context_;
    std::unique_ptr<IdBuffer> buffer_;
};

/// A GlIdRasterizer over createHeadlessContext(), or null with the reason in *why.
std::unique_ptr<IdRasterizer> createHeadlessIdRasterizer(std::string* why);

}  // namespace irt
