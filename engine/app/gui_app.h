#pragma once
// The GUI application: the window's frame loop, input (mouse, keys), the
// status bar, the 3D view's labels and the help overlay, around one
// GuiSession. A frame is: wait for or poll events, run the commands queued
// by the last frame (the only place the Simulation can be replaced), step
// the simulation, draw everything from const views, swap.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "vsnet/app/gui_commands.h"
#include "vsnet/app/gui_input.h"
#include "vsnet/app/gui_panel.h"
#include "vsnet/app/gui_render.h"
#include "vsnet/app/gui_session.h"

struct GLFWwindow;

namespace vsnet {

constexpr float kPlotsHeight = 200.0f;  // [px] live plots under the 3D view
constexpr float kStatusHeight = 28.0f;  // [px] status bar at the bottom

struct GuiOptions {
  bool batch = false;         // --frames / --commands: fixed time step, no prompts, no waiting
  double speed = 1.0;         // simulated seconds per wall second
  std::string probe_path;     // --probe: the layout and camera as JSON
  bool persist_recent = false;
};

/// The view's label of the closest link-obstacle pair of this tick ("" when
/// there is none): "clearance now 332.2 mm  panda_link2 / side_box".
std::string view_clearance_label(const Clearance& now);
/// The status bar's clearance: this tick's and the least of every tick so
/// far, each named ("clearance now 332.2 mm, min so far 259.4 mm (panda_hand
/// / side_box)"; "clearance: no obstacles" in an empty world).
std::string status_clearance_text(const GuiSession& session);

class GuiApp : public GuiWindow {
 public:
  GuiApp(GLFWwindow* window, std::vector<std::string> plugin_path, GuiOptions options);
  ~GuiApp() override;

  bool init(std::string& error) { return renderer_.init(error); }
  GuiSession& session() { return session_; }
  const GuiSession& session() const { return session_; }

  /// Opens a file (a fresh run, paused) and frames the camera on it.
  bool open(const std::string& path, const std::string& variant = "");
  /// Runs one command line through the dispatcher (a command file's line).
  bool run(const std::vector<std::string>& words, std::string& error);
  /// One frame: events, queued commands, simulation, drawing, swap.
  void frame();
  /// The interactive loop until the window is closed (or quit is confirmed).
  void loop();
  /// The error of the last failed screenshot ("" when it worked).
  const std::string& screenshot_error() const { return shot_error_; }

  // ---- GuiWindow
  bool screenshot(const std::string& path, std::string& error) override;
  void frames(long long n) override;
  void set_speed(double speed) override { speed_ = speed; }
  void set_playing(bool playing) override;
  void toggle_playing() override { set_playing(!playing_); }
  bool view(const std::vector<std::string>& words, std::string& error) override;
  void quit() override { quit_requested_ = true; }

 private:
  using Clock = std::chrono::steady_clock;

  bool wait_for_events();  // true when it slept until an event
  void run_queued();
  void run_user(const std::vector<std::string>& words);
  bool needs_confirm(const std::vector<std::string>& words) const;
  void answer_confirm();
  void after_edit(const std::string& verb, bool ok);
  void advance();
  void draw_and_swap();
  void layout();
  void handle_keys();
  void handle_mouse();
  std::string pick(const ImVec2& mouse) const;
  void grab(const ImVec2& mouse);
  bool on_plane(const ImVec2& mouse, const Eigen::Vector3f& at, Eigen::Vector3f& point) const;
  void drag_handle(const ImVec2& mouse);
  bool mouse_ray(float mx, float my, Eigen::Vector3f& origin, Eigen::Vector3f& dir) const;
  void draw_status();
  void draw_overlay();
  void draw_slice_scale();
  void draw_help() const;
  void draw_rates() const;
  void fit_camera();
  void measure_rates();
  bool write_probe(std::string& error) const;
  void load_recent();
  void save_recent() const;

  GLFWwindow* window_;
  GuiOptions options_;
  GuiSession session_;
  Renderer renderer_;
  Camera camera_;
  ViewOptions view_;
  Viewport viewport_;
  PanelState panel_;
  CommandQueue commands_;
  WidgetProbe probe_;
  InputTrickle input_;
  std::optional<Handle> drag_;
  std::string hovered_;
  bool orbiting_ = false;
  bool playing_ = false, edits_pending_ = false, quit_requested_ = false, help_ = false;
  bool confirm_open_ = false, quit_confirmed_ = false;
  std::vector<std::string> confirm_command_;
  double speed_ = 1.0, tick_budget_ = 0.0;
  float scale_ = 1.0f;      // framebuffer px per window px
  int fb_w_ = 1, fb_h_ = 1, win_w_ = 1, win_h_ = 1;
  std::string shot_pending_, shot_error_;
  std::optional<RunResult> status_result_;
  long long status_revision_ = -1;
  long long frames_ = 0, busy_frames_ = 0;  // busy: frames still to draw after an event
  // frame rate and real-time factor, over the last ~0.5 s
  double fps_ = 0.0, rtf_ = 0.0, rate_sim_start_ = 0.0;
  long long rate_frames_ = 0;
  Clock::time_point start_ = Clock::now(), last_frame_ = Clock::now(), rate_start_ = Clock::now();
};

}  // namespace vsnet
