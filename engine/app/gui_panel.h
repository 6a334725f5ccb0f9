#pragma once
// The control panel on the left (scenario, run, pipeline, goal and obstacles,
// view), the unsaved-changes prompt and the message log. It reads a const session
// and queues command lines (gui_commands.h); the app runs them after the
// frame. It never calls anything that can replace the Simulation, so no view
// it reads can dangle (the Reset/Replan crash of issue 20 cannot come back).

#include <map>
#include <utility>
#include <string>
#include <vector>

#include <imgui.h>

#include "vsnet/app/gui_render.h"

namespace vsnet {

class GuiSession;

/// An ImGui colour from components in [0, 1].
inline ImU32 rgba(float r, float g, float b, float a = 1.0f) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(r, g, b, a));
}

/// Command lines queued by the panel, keys and the mouse during one frame.
class CommandQueue {
 public:
  void push(std::vector<std::string> words) { lines_.push_back(std::move(words)); }
  std::vector<std::vector<std::string>> take() { return std::exchange(lines_, {}); }
  bool empty() const { return lines_.empty(); }

 private:
  std::vector<std::vector<std::string>> lines_;
};

/// The window rectangles [px, window coordinates, origin top left] of the
/// widgets drawn this frame, by name ("run.reset"), for --probe: real-input
/// tests find the widgets from the GUI's own layout.
class WidgetProbe {
 public:
  struct Rect {
    float x = 0, y = 0, w = 0, h = 0;
  };
  /// Records the last ImGui item under `name`.
  void note(const std::string& name);
  void note_rect(const std::string& name, const ImVec2& min, const ImVec2& max);
  void clear() { rects_.clear(); }
  const std::map<std::string, Rect>& rects() const { return rects_; }

 private:
  std::map<std::string, Rect> rects_;
};

/// What the app shows in the panel but owns.
struct PanelStatus {
  bool playing = false;
  double speed = 1.0;
  bool edits_pending = false;  // edits made since the last replan or reset
  bool confirm_open = false;   // the unsaved-changes prompt is up
  std::string confirm_what;    // what it asks about ("open ...", "quit")
};

/// The panel's own state (text being typed, toggles); the panel edits it in place.
struct PanelState {
  std::string open_path, save_path = "scenario_edited.yaml", shot_path = "vsnet.png";
  bool live_replan = true;
  std::map<std::string, std::string> text_buffers;  // vector / string parameters being typed
  std::size_t log_seen = 0;                         // log entries shown (scrolls on new ones)
  bool show_log = false;                            // the message log window
  enum class Confirm { None, Save, Discard, Cancel } confirm = Confirm::None;
};

constexpr float kPanelWidth = 410.0f;  // [px] control panel on the left
constexpr double kMaxSpeed = 1e9;      // the "max" speed: as fast as the frame allows

/// The run's progress through its tasks as the panel shows it: "task 1/2"
/// while running, "task 2/2 reached" (or the failure) once done.
std::string task_progress(const GuiSession& session);

/// Draws the panel (full height minus `bottom` px) and the prompt.
void draw_panel(const GuiSession& session, const PanelStatus& status, PanelState& state, ViewOptions& view,
                CommandQueue& commands, WidgetProbe& probe, float window_height, float bottom);

/// The message log: every status message in full, over the 3D view at
/// (x, y, w, h) [px] while state.show_log.
void draw_log(const GuiSession& session, PanelState& state, WidgetProbe& probe, float x, float y, float w, float h);

}  // namespace vsnet
