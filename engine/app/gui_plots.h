#pragma once
// The live plots under the 3D view: cross-track error, joints against their
// limits, tool speed against |v_ref|, the controller's timing, over time; replans
// are marked.

namespace vsnet {

class GuiSession;
class WidgetProbe;

/// Draws the plots' window at (x, y) of size (w, h) [px]: each plot over a
/// time axis [s], its legend wrapped within it. `probe` gets each plot's
/// rectangle ("plots.TITLE"), its legend items ("plots.TITLE.legend.LABEL")
/// and its time axis ("plots.TITLE.time_axis").
void draw_plots(const GuiSession& session, WidgetProbe& probe, float x, float y, float w, float h);

}  // namespace vsnet
