// SPDX-License-Identifier: MIT
#include "gl/id_buffer.h"

#include <GL/glcorearb.h>

#include "util/error.h"
#include "util/vector_state.h"

namespace irt {

/// The GL 3.3 core entry points the id buffer uses.
struct IdBuffer::Gl {
#define IRT_GL_FUNCTIONS(X)                                      \
    X(PFNGLGETERRORPROC, GetError)                               \
    X(PFNGLVIEWPORTPROC, Viewport)                               \
    X(PFNGLCLEARCOLORPROC, ClearColor)                           \
    X(PFNGLCLEARPROC, Clear)                                     \
    X(PFNGLDISABLEPROC, Disable)                                 \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                         \
    X(PFNGLREADPIXELSPROC, ReadPixels)                           \
    X(PFNGLDRAWARRAYSPROC, DrawArrays)                           \
    X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                 \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)           \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                 \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)   \
    X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer) \
    X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)               \
    X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)         \
    X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)               \
    X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)         \
    X(PFNGLCREATESHADERPROC, CreateShader)                       \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                       \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                     \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                         \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)               \
    X(PFNGLDELETESHADERPROC, DeleteShader)                       \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                     \
    X(PFNGLATTACHSHADERPROC, AttachShader)                       \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                         \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                       \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)             \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                     \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                           \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)           \
    X(PFNGLUNIFORM2FPROC, Uniform2f)                             \
    X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                 \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)           \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                 \
    X(PFNGLGENBUFFERSPROC, GenBuffers)                           \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                     \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                           \
    X(PFNGLBUFFERDATAPROC, BufferData)                           \
    X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)         \
    X(PFNGLVERTEXATTRIBIPOINTERPROC, VertexAttribIPointer)       \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)
#define IRT_GL_MEMBER(type, name) type name = nullptr;
    IRT_GL_FUNCTIONS(IRT_GL_MEMBER)
#undef IRT_GL_MEMBER

    explicit Gl(const GlLoader& loader) {
#define IRT_GL_LOAD(type, name)                        \
    name = reinterpret_cast<type>(loader("gl" #name)); \
    if (!name)                                         \
        throw Error("id buffer: the GL context has no gl" #name);
        IRT_GL_FUNCTIONS(IRT_GL_LOAD)
#undef IRT_GL_LOAD
    }
#undef IRT_GL_FUNCTIONS
};

namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 pixel;
layout(location = 1) in uint id;
uniform vec2 size;
flat out uint cellId;
void main() {
    cellId = id;
    gl_Position = vec4(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y, 0.0, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
flat in uint cellId;
out vec4 colour;
void main() {
    uvec4 bytes = (uvec4(cellId) >> uvec4(0u, 8u, 16u, 24u)) & 255u;
    colour = vec4(bytes) / 255.0;
}
)";

/// One vertex as the buffer holds it.
struct Vertex {
    float x, y;
    std::uint32_t id;
};

}  // namespace

IdBuffer::IdBuffer(const GlLoader& loader) : gl_(std::make_unique<Gl>(loader)) {
    Gl& gl = *gl_;
    auto compile = [&](GLenum kind, const char* source) {
        const GLuint s = gl.CreateShader(kind);
        gl.ShaderSource(s, 1, &source, nullptr);
        gl.CompileShader(s);
        GLint ok = 0;
        gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            char log[1024] = {};
            gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
            gl.DeleteShader(s);
            throw Error(std::string("id buffer: shader does not compile: ") + log);
        }
        return s;
    };
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
    program_ = gl.CreateProgram();
    gl.AttachShader(program_, vs);
    gl.AttachShader(program_, fs);
    gl.LinkProgram(program_);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0;
    gl.GetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[1024] = {};
        gl.GetProgramInfoLog(program_, sizeof log, nullptr, log);
        throw Error(std::string("id buffer: shaders do not link: ") + log);
    }
    sizeUniform_ = gl.GetUniformLocation(program_, "size");
    gl.GenVertexArrays(1, &vao_);
    gl.GenBuffers(1, &vbo_);
    gl.BindVertexArray(vao_);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    gl.VertexAttribIPointer(1, 1, GL_UNSIGNED_INT, sizeof(Vertex),
                            reinterpret_cast<const void*>(offsetof(Vertex, id)));
    gl.EnableVertexAttribArray(0);
    gl.EnableVertexAttribArray(1);
    gl.BindVertexArray(0);
    if (gl.GetError() != GL_NO_ERROR)
        throw Error("id buffer: GL error while setting up");
}

IdBuffer::~IdBuffer() {
    Gl& gl = *gl_;
    gl.DeleteFramebuffers(1, &fbo_);
    gl.DeleteRenderbuffers(1, &colour_);
    gl.DeleteBuffers(1, &vbo_);
    gl.DeleteVertexArrays(1, &vao_);
    gl.DeleteProgram(program_);
}

IdImage IdBuffer::draw(int width, int height, std::span<const IdPolygon> polygons) {
    Gl& gl = *gl_;
    if (width != width_ || height != height_) {
        if (fbo_) {
            gl.DeleteFramebuffers(1, &fbo_);
            gl.DeleteRenderbuffers(1, &colour_);
        }
        gl.GenFramebuffers(1, &fbo_);
        gl.GenRenderbuffers(1, &colour_);
        gl.BindRenderbuffer(GL_RENDERBUFFER, colour_);
        gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
        gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
        gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
        if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw Error("id buffer: a " + std::to_string(width) + "x" + std::to_string(height) +
                        " RGBA8 framebuffer is not complete");
        width_ = width;
        height_ = height;
    }
    // Fan triangulation: a convex polygon's fan covers exactly its interior, and a centre
    // on a shared diagonal goes to one triangle only (GL's tie-breaking rule).
    std::vector<Vertex> vertices;
    vertices.reserve(polygons.size() * 6);
    for (const IdPolygon& p : polygons)
        for (int k = 1; k + 1 < p.count; ++k)
            for (int c : {0, k, k + 1})
                vertices.push_back({float(p.v[c].x), float(p.v[c].y), p.id});

    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl.Viewport(0, 0, width, height);
    gl.Disable(GL_DEPTH_TEST);
    gl.Disable(GL_BLEND);
    gl.Disable(GL_DITHER);
    gl.ClearColor(0, 0, 0, 0);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    if (!vertices.empty()) {
        gl.UseProgram(program_);
        gl.Uniform2f(sizeUniform_, float(width), float(height));
        gl.BindVertexArray(vao_);
        gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
        gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(Vertex)),
                      vertices.data(), GL_STREAM_DRAW);
        gl.DrawArrays(GL_TRIANGLES, 0, GLsizei(vertices.size()));
        gl.BindVertexArray(0);
    }
    FrameVector<std::uint8_t> rgba(std::size_t(width) * height * 4);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    if (gl.GetError() != GL_NO_ERROR)
        throw Error("id buffer: GL error while drawing");
    // GL's rows run bottom to top.
    IdImage ids(std::size_t(width) * height);
    for (int j = 0; j < height; ++j) {
        const std::uint8_t* row = &rgba[std::size_t(height - 1 - j) * width * 4];
        for (int i = 0; i < width; ++i) {
            const std::uint8_t* c = row + 4 * i;
            ids[std::size_t(j) * width + i] = std::uint32_t(c[0]) | std::uint32_t(c[1]) << 8 |
                                              std::uint32_t(c[2]) << 16 | std::uint32_t(c[3]) << 24;
        }
    }
    return ids;
}

GlIdRasterizer::GlIdRasterizer(std::unique_ptr<GlContext> context) : context_(std::move(context)) {
    if (!context_->makeCurrent())
        throw Error("id buffer: cannot make the GL context current");
    try {
        buffer_ = std::make_unique<IdBuffer>(context_->loader());
        // Drivers compile shaders lazily, at the first draw: pay for it here, not in a frame.
        IdPolygon warm;
        warm.id = 1;
        warm.count = 3;
        warm.v[1] = {1, 0};
        warm.v[2] = {0, 1};
        buffer_->draw(1, 1, std::span<const IdPolygon>(&warm, 1));
    } catch (...) {
        context_->doneCurrent();
        throw;
    }
    context_->doneCurrent();
}

GlIdRasterizer::~GlIdRasterizer() {
    if (context_->makeCurrent()) {
        buffer_.reset();
        context_->doneCurrent();
    } else {
        (void)buffer_.release();  // its GL names die with the context; no GL call without it
    }
}

IdImage GlIdRasterizer::rasterize(int width, int height, std::span<const IdPolygon> polygons) {
    // The driver's code may leave the AVX upper state in use (util/vector_state.h): cleared
    // once the context is released, whether the draw worked or threw.
    struct Clear {
        ~Clear() { clearUpperVectorState(); }
    } clear;
    std::lock_guard lock(mutex_);
    if (!context_->makeCurrent())
        throw Error("id buffer: cannot make the GL context current");
    struct Release {
        GlContext& c;
        ~Release() { c.doneCurrent(); }
    } release{*context_};
    return buffer_->draw(width, height, polygons);
}

std::unique_ptr<IdRasterizer> createHeadlessIdRasterizer(std::string* why) {
    std::string reason;
    auto context = createHeadlessContext(&reason);
    if (context) {
        try {
            return std::make_unique<GlIdRasterizer>(std::move(context));
        } catch (const Error& e) {
            reason = e.what();
        }
    }
    if (why)
        *why = reason;
    return nullptr;
}

}  // namespace irt
