// SPDX-License-Identifier: MIT
//
// The plain values the viewport exchanges with the rest of the studio: its settings (from
// the preferences), the statistics of each frame (for the statistics dock), the report of
// the pixel inspector, and the debug views it can show. All are registered Qt metatypes so
// they travel through queued signals.
#pragma once

#include <optional>

#include <QMetaType>
#include <QString>

#include "metatypes.h"
#include "scene/description.h"

namespace irt::ui {

/// Which renderer the viewport runs.
enum class RenderMode { Base, Interp };

/// What the viewport shows instead of (or beside) the image.
enum class DebugView { None, Paths, Error, Bound, Reprojection, Spans, Linetree };

struct ViewportSettings {
    RenderMode mode = RenderMode::Interp;
    double epsilon = 0.1;              ///< the user's error bound (SPEC 9); refinement ends here
    int threads = 0;                   ///< render threads, 0: every core
    double navigationSpeed = 1.0;      ///< scales orbit, pan, dolly and walk
    std::size_t memoryLimitBytes = 0;  ///< interpolant cache cap, all ε steps together (0: none)
    /// A light colour edit re-weights the stored per-light radiance instead of dropping the
    /// interpolants that see the light (InterpOptions::reweightLights); a change remakes
    /// the renderers.
    bool reweightLights = true;
    /// The cost model's threshold in pixels (InterpOptions::minPixels; empty: its default);
    /// a change remakes the renderers.
    std::optional<double> minPixels;
    bool operator==(const ViewportSettings&) const = default;
};

/// The statistics of one finished frame.
struct ViewportStats {
    double fps = 0.0;      ///< finished frames per second over the last second
    double frameMs = 0.0;  ///< wall time of this frame
    int width = 0, height = 0;
    double epsilon = 0.0;  ///< the ε this frame was rendered at (0 for base frames)
    bool preview = false;  ///< the quick quarter-size base frame that opens each request
    bool refined = false;  ///< the frame is at the user's ε (or a base frame): nothing follows
    double interpolated = 0.0;  ///< fraction of pixels from an interpolant
    double slow = 0.0;          ///< fraction of pixels shaded by the base tracer
    double fast = 0.0;          ///< fraction of pixels from a reprojected cell (SPEC 5)
    double background = 0.0;    ///< fraction of pixels that hit nothing
    quint64 interpolantsBuilt = 0;
    quint64 interpolantsValid = 0;
    quint64 linetreeBytes = 0;  ///< cells and interpolants of the renderer that made the frame
    quint64 cells = 0;
    /// The frame follows a scene edit (undo and redo included): every frame from the edit
    /// up to the first refined one after it says what the edit did.
    bool edit = false;
    QString editKind;             ///< "material", "light colour", "object moved", ...
    bool editKept = false;        ///< the renderer at the user's ε was moved onto the new scene
    bool editDirect = false;      ///< the first full frame was interp at ε (no base frame)
    double editFindMs = 0.0;      ///< finding the affected interpolants (user's ε renderer)
    double editApplyMs = 0.0;     ///< diff plus applyEdit of every renderer
    quint64 editAlive = 0;        ///< valid interpolants before the edit (user's ε renderer)
    quint64 editInvalidated = 0;  ///< of those, dropped
    quint64 editReweighted = 0;   ///< of those, kept by re-weighting light colours
    quint64 editRetinted = 0;     ///< of those, kept by bounding them for a new ρ_d
    quint64 editPixelsKept = 0;   ///< of the last frame's pixels, still exact after it
    quint64 reusedPixels = 0;     ///< of this frame's pixels, taken from the last frame
    double sinceEditMs = 0.0;     ///< from the edit (Viewport::setScene) to this frame's arrival
};

/// What the pixel inspector found at one pixel.
struct PixelReport {
    int x = -1, y = -1;  ///< pixel of the rendered image
    QString object;      ///< the object the eye ray hit, empty for background
    QString path;        ///< "interpolate", "slow", "background" (or "base" in base mode)
    QString reason;      ///< slow reason and detail, empty otherwise
    QString cell;        ///< face pair, box and interpolant state of the leaf holding the ray
    double bound = 0.0;  ///< the interpolant's error bound (interpolated pixels)
    QString rayTree;     ///< the eye ray's ray tree, indented text
};

}  // namespace irt::ui

Q_DECLARE_METATYPE(irt::ui::ViewportStats)
Q_DECLARE_METATYPE(irt::ui::PixelReport)
