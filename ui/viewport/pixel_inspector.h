// SPDX-License-Identifier: MIT
//
// The pixel inspector and picking: what one pixel of a finished frame shows. The eye ray
// through the pixel is traced again against the frame's scene (an immutable Scene, safe to
// trace from the GUI thread while the worker renders); the path, slow reason and bound
// come from the frame's per-pixel record (InterpFrame::pixels), the cell from the
// renderer's linetree (through ViewportFrame::lockRenderer: not while the worker renders
// with it, and not once an edit has moved it to a newer scene), and the ray tree from the
// base tracer's shading record.
#pragma once

#include "viewport/render_controller.h"
#include "viewport/viewport_types.h"

#include <QString>

namespace irt::ui {

/// The name of the object the eye ray through image point (x, y) (pixels of a
/// width × height image) hits first, or an empty string.
QString pickObject(const Scene& scene, const CameraDesc& camera, int width, int height, double x,
                   double y);

/// The report of pixel (x, y) of `frame` (inside the image).
PixelReport inspectPixel(const ViewportFrame& frame, int x, int y);

}  // namespace irt::ui
