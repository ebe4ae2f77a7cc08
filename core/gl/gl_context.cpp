// SPDX-License-Identifier: MIT
#include "gl/gl_context.h"

#include <dlfcn.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#define EGL_NO_X11
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

namespace irt {
namespace {

/// dlopen the first of `names` that loads; RTLD_LOCAL keeps its gl* symbols out of the
/// global namespace (libOSMesa exports its own GL, which must not clash with libGL's).
/// Handles are never closed: GL drivers do not survive being unloaded.
void* openFirst(std::initializer_list<const char*> names) {
    for (const char* n : names)
        if (void* h = dlopen(n, RTLD_NOW | RTLD_LOCAL))
            return h;
    return nullptr;
}

template <typename F>
F symbol(void* lib, const char* name) {
    return reinterpret_cast<F>(dlsym(lib, name));
}

/// The GL_RENDERER string of the current context, through `loader`.
std::string rendererName(const GlLoader& loader) {
    using GetString = const unsigned char* (*)(unsigned);
    auto getString = reinterpret_cast<GetString>(loader("glGetString"));
    const unsigned char* s = getString ? getString(0x1F01 /* GL_RENDERER */) : nullptr;
    return s ? reinterpret_cast<const char*>(s) : "unknown renderer";
}

/// libEGL's entry points, loaded once.
struct EglApi {
    PFNEGLGETPROCADDRESSPROC getProcAddress = nullptr;
    PFNEGLQUERYSTRINGPROC queryString = nullptr;
    PFNEGLINITIALIZEPROC initialize = nullptr;
    PFNEGLBINDAPIPROC bindApi = nullptr;
    PFNEGLCHOOSECONFIGPROC chooseConfig = nullptr;
    PFNEGLCREATECONTEXTPROC createContext = nullptr;
    PFNEGLDESTROYCONTEXTPROC destroyContext = nullptr;
    PFNEGLMAKECURRENTPROC makeCurrent = nullptr;
    PFNEGLGETERRORPROC getError = nullptr;
    PFNEGLGETPLATFORMDISPLAYEXTPROC getPlatformDisplay = nullptr;

    static const EglApi* get(std::string* why) {
        static const EglApi api = [] {
            EglApi a;
            void* lib = openFirst({"libEGL.so.1", "libEGL.so"});
            if (!lib)
                return a;
            a.getProcAddress = symbol<PFNEGLGETPROCADDRESSPROC>(lib, "eglGetProcAddress");
            a.queryString = symbol<PFNEGLQUERYSTRINGPROC>(lib, "eglQueryString");
            a.initialize = symbol<PFNEGLINITIALIZEPROC>(lib, "eglInitialize");
            a.bindApi = symbol<PFNEGLBINDAPIPROC>(lib, "eglBindAPI");
            a.chooseConfig = symbol<PFNEGLCHOOSECONFIGPROC>(lib, "eglChooseConfig");
            a.createContext = symbol<PFNEGLCREATECONTEXTPROC>(lib, "eglCreateContext");
            a.destroyContext = symbol<PFNEGLDESTROYCONTEXTPROC>(lib, "eglDestroyContext");
            a.makeCurrent = symbol<PFNEGLMAKECURRENTPROC>(lib, "eglMakeCurrent");
            a.getError = symbol<PFNEGLGETERRORPROC>(lib, "eglGetError");
            if (a.getProcAddress)
                a.getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
                    a.getProcAddress("eglGetPlatformDisplayEXT"));
            return a;
        }();
        if (!api.getProcAddress || !api.queryString || !api.initialize || !api.bindApi ||
            !api.chooseConfig || !api.createContext || !api.destroyContext || !api.makeCurrent ||
            !api.getError) {
            *why = "libEGL.so.1 not found or incomplete";
            return nullptr;
        }
        return &api;
    }
};

class EglContext final : public GlContext {
public:
    EglContext(const EglApi& api, EGLDisplay display, EGLContext context)
        : api_(api), display_(display), context_(context) {}
    // The display stays initialised: EGL displays are per process, and eglTerminate would
    // also end every other context on it.
    ~EglContext() override { api_.destroyContext(display_, context_); }
    bool makeCurrent() override {
        return api_.makeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_TRUE;
    }
    void doneCurrent() override {
        api_.makeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    GlLoader loader() const override {
        const EglApi* api = &api_;
        return
            [api](const char* name) { return reinterpret_cast<GlProc>(api->getProcAddress(name)); };
    }
    std::string description() const override { return "EGL surfaceless: " + renderer_; }
    std::string renderer_;

private:
    const EglApi& api_;
    EGLDisplay display_;
    EGLContext context_;
};

/// libOSMesa's entry points, loaded once.
struct OsMesaApi {
    using CreateAttribs = OSMesaContext (*)(const int*, OSMesaContext);
    using MakeCurrent = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
    using Destroy = void (*)(OSMesaContext);
    using GetProc = OSMESAproc (*)(const char*);
    CreateAttribs createAttribs = nullptr;
    MakeCurrent makeCurrent = nullptr;
    Destroy destroy = nullptr;
    GetProc getProcAddress = nullptr;

    static const OsMesaApi* get(std::string* why) {
        static const OsMesaApi api = [] {
            OsMesaApi a;
            void* lib = openFirst({"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"});
            if (!lib)
                return a;
            a.createAttribs = symbol<CreateAttribs>(lib, "OSMesaCreateContextAttribs");
            a.makeCurrent = symbol<MakeCurrent>(lib, "OSMesaMakeCurrent");
            a.destroy = symbol<Destroy>(lib, "OSMesaDestroyContext");
            a.getProcAddress = symbol<GetProc>(lib, "OSMesaGetProcAddress");
            return a;
        }();
        if (!api.createAttribs || !api.makeCurrent || !api.destroy || !api.getProcAddress) {
            *why = "libOSMesa not found (Mesa 25.1 and later no longer ship it)";
            return nullptr;
        }
        return &api;
    }
};

class OsMesaGlContext final : public GlContext {
public:
    OsMesaGlContext(const OsMesaApi& api, OSMesaContext context) : api_(api), context_(context) {}
    ~OsMesaGlContext() override { api_.destroy(context_); }
    bool makeCurrent() override {
        return api_.makeCurrent(context_, buffer_, GL_UNSIGNED_BYTE, 1, 1) == GL_TRUE;
    }
    void doneCurrent() override { api_.makeCurrent(nullptr, nullptr, 0, 0, 0); }
    GlLoader loader() const override {
        const OsMesaApi* api = &api_;
        return
            [api](const char* name) { return reinterpret_cast<GlProc>(api->getProcAddress(name)); };
    }
    std::string description() const override { return "OSMesa: " + renderer_; }
    std::string renderer_;

private:
    const OsMesaApi& api_;
    OSMesaContext context_;
    unsigned char buffer_[4] = {};  ///< the 1×1 client colour buffer OSMesa requires
};

}  // namespace

std::unique_ptr<GlContext> createEglSurfacelessContext(std::string* why) {
    std::string dummy;
    if (!why)
        why = &dummy;
    const EglApi* api = EglApi::get(why);
    if (!api)
        return nullptr;
    const char* ext = api->queryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!ext || !std::strstr(ext, "EGL_MESA_platform_surfaceless") || !api->getPlatformDisplay) {
        *why = "EGL has no surfaceless platform (EGL_MESA_platform_surfaceless)";
        return nullptr;
    }
    EGLDisplay display =
        api->getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !api->initialize(display, &major, &minor)) {
        *why = "eglInitialize failed on the surfaceless platform";
        return nullptr;
    }
    if (!api->bindApi(EGL_OPENGL_API)) {
        *why = "EGL cannot bind the desktop OpenGL API";
        return nullptr;
    }
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!api->chooseConfig(display, configAttribs, &config, 1, &configs) || configs < 1)
        config = nullptr;  // EGL_KHR_no_config_context: the id buffer brings its own FBO
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     3,
                                     EGL_CONTEXT_MINOR_VERSION,
                                     3,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                     EGL_NONE};
    EGLContext context = api->createContext(display, config, EGL_NO_CONTEXT, contextAttribs);
    if (context == EGL_NO_CONTEXT) {
        *why = "eglCreateContext (OpenGL 3.3 core) failed, error 0x" + [](unsigned e) {
            char b[16];
            std::snprintf(b, sizeof b, "%04x", e);
            return std::string(b);
        }(unsigned(api->getError()));
        return nullptr;
    }
    auto out = std::make_unique<EglContext>(*api, display, context);
    if (!out->makeCurrent()) {
        *why = "eglMakeCurrent without a surface failed";
        return nullptr;
    }
    out->renderer_ = rendererName(out->loader());
    out->doneCurrent();
    return out;
}

std::unique_ptr<GlContext> createOsMesaContext(std::string* why) {
    std::string dummy;
    if (!why)
        why = &dummy;
    const OsMesaApi* api = OsMesaApi::get(why);
    if (!api)
        return nullptr;
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    OSMesaContext context = api->createAttribs(attribs, nullptr);
    if (!context) {
        *why = "OSMesaCreateContextAttribs (OpenGL 3.3 core) failed";
        return nullptr;
    }
    auto out = std::make_unique<OsMesaGlContext>(*api, context);
    if (!out->makeCurrent()) {
        *why = "OSMesaMakeCurrent failed";
        return nullptr;
    }
    out->renderer_ = rendererName(out->loader());
    out->doneCurrent();
    return out;
}

std::unique_ptr<GlContext> createHeadlessContext(std::string* why) {
    const char* env = std::getenv("IRT_GL");
    const std::string choice = env ? env : "";
    if (!choice.empty() && choice != "egl" && choice != "osmesa" && choice != "none") {
        if (why)
            *why = "IRT_GL is '" + choice + "'; expected egl, osmesa or none (or unset)";
        return nullptr;
    }
    const std::string skipped = "not tried (IRT_GL=" + choice + ")";
    std::string eglWhy = skipped, osWhy = skipped;
    if (choice.empty() || choice == "egl")
        if (auto c = createEglSurfacelessContext(&eglWhy))
            return c;
    if (choice.empty() || choice == "osmesa")
        if (auto c = createOsMesaContext(&osWhy))
            return c;
    if (why)
        *why = "EGL: " + eglWhy + "; OSMesa: " + osWhy;
    return nullptr;
}

}  // namespace irt
