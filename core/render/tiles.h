// SPDX-License-Identifier: MIT
//
// The tile loop every frame renderer shares: square tiles of the image handed to oneTBB's
// parallel_for in a task_arena of the requested thread count, progress reported under one
// mutex after each tile, and the cancel token polled before each tile. Each tile is
// handled by exactly one task, so per-tile state needs no locks.
#pragma once

#include <algorithm>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "render/renderer.h"
#include "util/parallel.h"

namespace irt {

/// A tile's index and its pixel range [x0, x1) × [y0, y1).
struct Tile {
    int index = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

inline int tileCount(int width, int height, int tileSize) {
    const int ts = std::max(1, tileSize);
    return ((width + ts - 1) / ts) * ((height + ts - 1) / ts);
}

/// Calls fn(const Tile&) for every tile of a width × height image.
template <typename F>
void forEachTile(int width, int height, const RenderOptions& options, RenderObserver* observer,
                 const CancelToken* cancel, F&& fn) {
    const int ts = std::max(1, options.tileSize);
    const int tilesX = (width + ts - 1) / ts;
    const int count = tileCount(width, height, ts);
    std::mutex progressMutex;
    int done = 0;  ///< guarded by progressMutex
    tbb::task_arena arena(effectiveThreads(options.threads));
    arenaExecute(arena, [&] {
        parallelFor(tbb::blocked_range<int>(0, count, 1), [&](const auto& range) {
            for (int t = range.begin(); t != range.end(); ++t) {
                if (cancel && cancel->cancelled())
                    return;
                Tile tile;
                tile.index = t;
                tile.x0 = (t % tilesX) * ts;
                tile.y0 = (t / tilesX) * ts;
                tile.x1 = std::min(tile.x0 + ts, width);
                tile.y1 = std::min(tile.y0 + ts, height);
                fn(tile);
                if (observer) {
                    std::lock_guard lock(progressMutex);
                    observer->onProgress(double(++done) / count);
                }
            }
        });
    });
}

}  // namespace irt
