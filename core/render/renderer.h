// SPDX-License-Identifier: MIT
//
// Frame rendering: tiles of the image spread over oneTBB worker threads. Every pixel is a
// pure function of the scene and the camera, so the image is the same for any thread
// count. Progress and cancellation go through plain interfaces (RenderObserver,
// CancelToken) that the command line prints and the studio adapts to Qt signals.
#pragma once

#include <atomic>
#include <cstdint>

#include "image/image.h"
#include "render/camera.h"
#include "render/whitted.h"

namespace irt {

/// Receives progress while a frame renders. Called from worker threads, serialised.
class RenderObserver {
public:
    virtual ~RenderObserver() = default;
    /// fraction in [0, 1]; called at most once per finished tile.
    virtual void onProgress(double fraction) = 0;
};

/// Set from any thread to stop a render early; the frame comes back incomplete.
class CancelToken {
public:
    void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
    bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }

private:
    std::atomic<bool> cancelled_{false};
};

struct RenderOptions {
    int threads = 0;    ///< 0: every core
    int tileSize = 16;  ///< pixels along a tile's side
};

/// How many pixels the base tracer shaded, of how many.
struct PixelCounts {
    std::uint64_t base = 0;
    std::uint64_t total = 0;
};

struct FrameResult {
    Image image;
    RayCounts rays;
    PixelCounts pixels;
    double wallMs = 0.0;
    bool cancelled = false;
};

/// Renders one frame with the base ray tracer.
FrameResult renderBase(const Scene& scene, const Camera& camera, const RenderOptions& options,
                       RenderObserver* observer = nullptr, const CancelToken* cancel = nullptr);

/// The number of worker threads `threads` means (0: every core).
int effectiveThreads(int threads);

}  // namespace irt
