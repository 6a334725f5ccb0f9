#pragma once
// The live plots under the 3D view: cross-track error, joints against their
// limits, speed against v_ref, the controller's timing; replans are marked.

namespace vsnet {

class GuiSession;

/// Draws the plots' window at (x, y) of size (w, h) [px].
void draw_plots(const GuiSession& session, float x, float y, float w, float h);

}  // namespace vsnet
