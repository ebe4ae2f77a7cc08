// SPDX-License-Identifier: MIT
//
// Headless OpenGL contexts for the id buffer (SPEC 5). The GL code that draws never asks
// how its context was made: it takes a loader (name → function pointer) and a context that
// can be made current on the calling thread. Two implementations come with the library,
// both loaded at run time with dlopen so that neither libEGL nor libOSMesa is a link
// dependency of irt (a machine without them still renders, without the fast path):
//   - EGL on Mesa's surfaceless platform (EGL_MESA_platform_surfaceless: no display, no
//     window system; eglGetDisplay(EGL_DEFAULT_DISPLAY) would need one), with a desktop
//     GL 3.3 core context and no surface (EGL_KHR_surfaceless_context);
//   - OSMesa (Mesa's off-screen renderer; removed in Mesa 25.1), a GL 3.3 core context made
//     current on a 1×1 client buffer, since the id buffer draws into its own framebuffer.
// The Qt studio will wrap its QOpenGLContext behind the same interface.
#pragma once

#include <functional>
#include <memory>
#include <string>

namespace irt {

/// A GL entry point as a loader returns it; cast to the function's own type before calling.
using GlProc = void (*)();
/// Resolves a GL function by name (null when the implementation has none).
using GlLoader = std::function<GlProc(const char*)>;

class GlContext {
public:
    virtual ~GlContext() = default;
    /// Makes the context current on the calling thread; false if that failed.
    virtual bool makeCurrent() = 0;
    /// Releases it from the calling thread.
    virtual void doneCurrent() = 0;
    /// The context's GL function loader (valid while the context lives).
    virtual GlLoader loader() const = 0;
    /// Which implementation this is and the GL renderer string, e.g. "EGL surfaceless: llvmpipe".
    virtual std::string description() const = 0;
};

/// An EGL context on Mesa's surfaceless platform, or null with the reason in *why.
std::unique_ptr<GlContext> createEglSurfacelessContext(std::string* why);
/// An OSMesa context (libOSMesa loaded at run time), or null with the reason in *why.
std::unique_ptr<GlContext> createOsMesaContext(std::string* why);
/// EGL surfaceless, else OSMesa; null with both reasons in *why when neither works. The
/// environment variable IRT_GL=egl|osmesa|none restricts the choice (tests, diagnosis).
std::unique_ptr<GlContext> createHeadlessContext(std::string* why);

}  // namespace irt
