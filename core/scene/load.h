// SPDX-License-Identifier: MIT
//
// Reading a scene file (docs/scene-format.md) into a SceneDescription: the first stage of
// scene/description.h's three. The loader parses the JSON, then validates every key, type,
// range, name reference and shape (planar convex polygons, solid CSG operands) and checks
// texture paths against the scene-folder sandbox. The first problem found is thrown as an
// irt::SceneError naming the file, the JSON path, the line and column, and what was
// expected; a description that loads is one the build step can use as it stands.
// Loading never writes anything.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "scene/description.h"

namespace irt {

/// The largest image side the scene format (and every command and dialog) takes.
constexpr int kMaxImageSize = 16384;
/// The most reflection and refraction bounces below the eye ray a scene may ask for.
constexpr int kMaxTraceDepth = 64;
/// The most vertices a polygon may have. The interpolants' coverage proof tests every edge
/// of a face, so a polygon's cost grows with its edges squared: 16 000 took 10 s at 64×48.
constexpr std::size_t kMaxPolygonVertices = 1024;
/// The error bounds ε a scene (and --epsilon) may ask for: below 10⁻³ the bound ε·τ nears
/// the images' own rounding (and at 10⁻³²² it is 0), above 10 it bounds nothing.
constexpr double kMinEpsilon = 1e-3, kMaxEpsilon = 10.0;
/// Colour components lie within [0, kMaxColor], so that each stays far inside a double's
/// range; products of them (a light through a texture on a colour) may pass a float's, and
/// an image stores such a radiance as the largest float (toPixel).
constexpr double kMaxColor = 1e15;
/// Keyframe numbers lie within ±kMaxKeyframe, so that a path's span and its default frame
/// count stay exact.
constexpr double kMaxKeyframe = 1e9;

struct LoadOptions {
    bool allowOutsidePaths = false;  ///< allow texture files outside the scene's folder tree
    std::uintmax_t maxFileBytes = 64u << 20;  ///< bigger files are refused
    int maxJsonDepth = 64;                    ///< deeper JSON nesting is refused
    /// Deeper group/CSG nesting is refused. Each level is an object and its `children`, two
    /// JSON levels, so an object this deep sits at JSON depth 2 · 24 + 1 with its vertices
    /// two below: the object limit, not the JSON one, is what such a file meets.
    int maxObjectDepth = 24;
};

/// Reads and validates `file`. Throws SceneError (also for a missing, unreadable or
/// oversized file). The result's sourceFile is `file` as given.
SceneDescription loadScene(const std::filesystem::path& file, const LoadOptions& options = {});

/// Validates scene text as if read from `fileForErrorsAndPaths`: errors name that file and
/// texture paths resolve against (and are sandboxed to) its folder; the current directory
/// when the path has no folder part. Throws SceneError.
SceneDescription parseScene(std::string_view text,
                            const std::filesystem::path& fileForErrorsAndPaths,
                            const LoadOptions& options = {});

}  // namespace irt
