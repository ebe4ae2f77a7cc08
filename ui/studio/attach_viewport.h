// SPDX-License-Identifier: MIT
//
// Puts the ray-traced viewport (ui/viewport/) into the main window and connects the two:
// document states and preferences flow to the viewport; picks, camera moves, frame
// statistics and messages flow back. The main window and the viewport know nothing of
// each other; this is the only place that names both.
#pragma once

namespace irt::ui {
class Viewport;
}

namespace irt::studio {

class MainWindow;

/// Installs `viewport` as the window's central widget (the window takes ownership) and
/// connects them. A camera move is one undoable edit per gesture: a drag or a flight
/// (Viewport::navigationStarted begins one), or changes less than kGesturePauseMs apart
/// (wheel notches, walking).
void attachViewport(MainWindow& window, ui::Viewport* viewport);

inline constexpr int kGesturePauseMs = 600;

}  // namespace irt::studio
