#include "vsnet/app/gui_app.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "vsnet/app/gui_plots.h"
#include "vsnet/runner/json_writer.h"

namespace vsnet {
namespace {

constexpr double kFrameTime = 1.0 / 60.0;  // [s] of wall time per frame at speed 1 (batch)
constexpr int kSettleFrames = 3;           // frames drawn after an event (ImGui's hover and popups settle)

std::filesystem::path recent_file() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  if (xdg && *xdg) return std::filesystem::path(xdg) / "vsnet" / "gui_recent.txt";
  if (home && *home) return std::filesystem::path(home) / ".config" / "vsnet" / "gui_recent.txt";
  return {};
}

bool is_edit(const std::string& verb) {
  return verb == "set" || verb == "plugin" || verb == "move" || verb == "undo" || verb == "redo";
}

}  // namespace

GuiApp::GuiApp(GLFWwindow* window, std::vector<std::string> plugin_path, GuiOptions options)
    : window_(window),
      options_(std::move(options)),
      session_(std::move(plugin_path)),
      input_(window),
      speed_(options_.speed) {
  load_recent();
}

GuiApp::~GuiApp() = default;

void GuiApp::load_recent() {
  const auto file = recent_file();
  if (!options_.persist_recent || file.empty()) return;
  std::ifstream in(file);
  std::vector<std::string> recent;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && std::filesystem::path(line).is_absolute()) recent.push_back(line);
  session_.set_recent(recent);
}

void GuiApp::save_recent() const {
  const auto file = recent_file();
  if (!options_.persist_recent || file.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  std::ofstream out(file);
  for (const auto& r : session_.recent()) out << r << '\n';
}

bool GuiApp::open(const std::string& path, const std::string& variant) {
  std::vector<std::string> words{"open", path};
  if (!variant.empty()) words.push_back(variant);
  std::string error;
  return run(words, error);
}

void GuiApp::set_playing(bool playing) {
  playing_ = playing;
  last_frame_ = Clock::now();
  tick_budget_ = 0.0;
}

namespace {

// Whether the segment a -> b passes through `box` (slab test).
bool segment_hits(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::AlignedBox3f& box) {
  float enter = 0.0f, leave = 1.0f;
  const Eigen::Vector3f d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-9f) {
      if (a[k] < box.min()[k] || a[k] > box.max()[k]) return false;
      continue;
    }
    float t0 = (box.min()[k] - a[k]) / d[k], t1 = (box.max()[k] - a[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0), leave = std::min(leave, t1);
    if (enter > leave) return false;
  }
  return true;
}

// How many of the robot's links an obstacle hides from `eye` (a link inside
// an obstacle's box counts for every eye alike).
int hidden_links(const std::vector<Eigen::Vector3f>& links, const std::vector<ObstacleMark>& marks,
                 const Eigen::Vector3f& eye) {
  int hidden = 0;
  for (const Eigen::Vector3f& link : links) {
    bool behind = false;
    for (const ObstacleMark& m : marks)
      for (const Eigen::AlignedBox3f& part : m.parts)
        if (!behind && !part.contains(link) && segment_hits(eye, link, part)) behind = true;
    hidden += behind;
  }
  return hidden;
}

// The nearest distance [m] at which every corner of `box` is inside the view
// of `camera` (its target and angles as given) with a margin, in `aspect`.
float framing_distance(Camera camera, const Eigen::AlignedBox3f& box, float aspect) {
  for (camera.distance = 0.8f; camera.distance < 12.0f; camera.distance *= 1.04f) {
    const Eigen::Matrix4f vp = camera.projection(aspect) * camera.view();
    bool inside = true;
    for (int corner = 0; corner < 8 && inside; ++corner) {
      const Eigen::Vector3f p = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(corner));
      const Eigen::Vector4f c = vp * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
      inside = c.w() > 0.05f && std::abs(c.x() / c.w()) < 0.9f && std::abs(c.y() / c.w()) < 0.88f;
    }
    if (inside) break;
  }
  return camera.distance;
}

}  // namespace

// The default camera frames the scene: it looks at the centre of the box
// around the robot and the obstacles (clipped to the map) from just far
// enough that every corner of the box is in the view, and from the side
// (of eight around it, the usual one first) where the fewest of the robot's
// links are behind an obstacle (a shelf in front hid the robot).
void GuiApp::fit_camera() {
  camera_ = Camera();
  const Eigen::AlignedBox3f box = Renderer::scene_box(session_);
  if (box.isEmpty() || !session_.sim()) return;
  camera_.target = box.center();
  layout();  // the view's aspect (before the first frame too)
  const float aspect = static_cast<float>(viewport_.width) / static_cast<float>(std::max(1, viewport_.height));
  std::vector<Eigen::Vector3f> links;
  for (const Eigen::Isometry3d& pose : session_.sim()->link_poses()) links.push_back(pose.translation().cast<float>());
  const std::vector<ObstacleMark> marks = Renderer::obstacle_marks(session_, /*with_parts=*/true);
  const Camera usual = camera_;
  int best = -1;
  for (int k = 0; k < 8 && best != 0; ++k) {
    Camera c = usual;
    // the usual side, then the others nearest to it first, each at its framing distance
    c.yaw = usual.yaw + static_cast<float>((k + 1) / 2) * (k % 2 ? 0.7853982f : -0.7853982f);
    c.distance = framing_distance(c, box, aspect);
    const int hidden = hidden_links(links, marks, c.eye());
    if (best < 0 || hidden < best) best = hidden, camera_ = c;
  }
}

bool GuiApp::run(const std::vector<std::string>& words, std::string& error) {
  if (words.empty()) return true;
  const std::string& verb = words[0];
  const bool ok = run_command(session_, this, words, error);
  if (ok && (verb == "open" || verb == "variant")) {
    // the file's own paths, paused (a new file starts paused), the camera on it
    if (verb == "open") {
      panel_.open_path = words[1];
      panel_.save_path = std::filesystem::path(words[1]).stem().string() + "_edited.yaml";
    }
    set_playing(false);
    fit_camera();
    save_recent();
  }
  if (ok && (verb == "open" || verb == "variant" || verb == "reset" || verb == "replan")) edits_pending_ = false;
  if (ok && is_edit(verb)) edits_pending_ = true;
  return ok;
}

// A command from the panel, a key or the mouse: errors go to the log, an
// edit replans at once when live replan is on, and leaving edits unsaved
// (open, variant, quit) asks first.
void GuiApp::run_user(const std::vector<std::string>& words) {
  if (needs_confirm(words)) {
    confirm_open_ = true;
    confirm_command_ = words;
    return;
  }
  std::string error;
  const bool ok = run(words, error);
  if (!ok && session_.message() != "error: " + error) session_.note(error, true);
  if (!ok) panel_.show_log = true;  // the whole reason, not a cut status line
  after_edit(words[0], ok);
}

void GuiApp::after_edit(const std::string& verb, bool ok) {
  if (!ok || !is_edit(verb) || !panel_.live_replan) return;
  std::string error;
  if (!run({"replan"}, error)) panel_.show_log = true;
}

bool GuiApp::needs_confirm(const std::vector<std::string>& words) const {
  if (options_.batch || !session_.unsaved() || confirm_open_) return false;
  return words[0] == "open" || words[0] == "variant" || words[0] == "quit";
}

void GuiApp::answer_confirm() {
  const PanelState::Confirm answer = std::exchange(panel_.confirm, PanelState::Confirm::None);
  if (answer == PanelState::Confirm::None) return;
  confirm_open_ = false;
  const std::vector<std::string> command = std::exchange(confirm_command_, {});
  if (answer == PanelState::Confirm::Cancel) return session_.note("kept the edits (" + command[0] + " cancelled)");
  std::string error;
  if (answer == PanelState::Confirm::Save && !run({"save", panel_.save_path}, error)) {
    panel_.show_log = true;
    return;  // not saved: do not throw the edits away
  }
  if (command[0] == "quit") {
    quit_confirmed_ = true;
    glfwSetWindowShouldClose(window_, GLFW_TRUE);
    return;
  }
  if (!run(command, error)) {
    if (session_.message() != "error: " + error) session_.note(error, true);
    panel_.show_log = true;
  }
}

void GuiApp::run_queued() {
  answer_confirm();
  for (const auto& words : commands_.take()) run_user(words);
  if (quit_requested_) {
    quit_requested_ = false;
    if (needs_confirm({"quit"})) {
      confirm_open_ = true;
      confirm_command_ = {"quit"};
    } else {
      glfwSetWindowShouldClose(window_, GLFW_TRUE);
    }
  }
}

void GuiApp::advance() {
  const Simulation* sim = session_.sim();
  if (!playing_ || !sim || sim->done()) return;
  const double dt = sim->scenario().sim.dt;
  if (speed_ >= kMaxSpeed) {
    // as fast as possible: keep the frame responsive (~25 ms of stepping)
    const auto until = Clock::now() + std::chrono::milliseconds(25);
    while (Clock::now() < until && session_.step(50) > 0) {
    }
    return;
  }
  const double frame_s = options_.batch ? kFrameTime : std::min(0.1, std::chrono::duration<double>(Clock::now() - last_frame_).count());
  last_frame_ = Clock::now();
  tick_budget_ += speed_ * frame_s / dt;
  const auto ticks = static_cast<long long>(tick_budget_);
  tick_budget_ -= static_cast<double>(ticks);
  session_.step(ticks);
}

// Sleeps until something happens unless the simulation runs or ImGui still
// settles: an idle window costs no CPU.
bool GuiApp::wait_for_events() {
  const Simulation* sim = session_.sim();
  const bool running = playing_ && sim && !sim->done();
  if (options_.batch || running || drag_ || orbiting_ || busy_frames_ > 0 || !commands_.empty() || input_.pending()) {
    glfwPollEvents();
    return false;
  }
  glfwWaitEvents();
  last_frame_ = Clock::now();  // the wait is not simulated time
  return true;
}

void GuiApp::frame() {
  const long long revision = session_.revision();
  const bool woken = wait_for_events();
  run_queued();
  advance();
  draw_and_swap();
  // an event (woken, or seen by the frame just drawn) or a change keeps a few
  // frames coming: a click is a press frame and a release frame
  const ImGuiIO& io = ImGui::GetIO();
  bool input = woken || input_.pending() || io.MouseDelta.x != 0 ||
               io.MouseDelta.y != 0 || io.MouseWheel != 0 || ImGui::IsAnyMouseDown();
  for (int b = 0; b < 5; ++b) input |= io.MouseReleased[b];
  if (input || session_.revision() != revision || !commands_.empty()) busy_frames_ = kSettleFrames;
  else if (busy_frames_ > 0) --busy_frames_;
}

void GuiApp::loop() {
  while (true) {
    if (glfwWindowShouldClose(window_)) {
      if (quit_confirmed_ || !needs_confirm({"quit"})) break;
      glfwSetWindowShouldClose(window_, GLFW_FALSE);
      confirm_open_ = true;
      confirm_command_ = {"quit"};
    }
    frame();
  }
}

void GuiApp::frames(long long n) {
  set_playing(true);
  for (long long f = 0; f < n; ++f) {
    glfwPollEvents();
    advance();
    draw_and_swap();
  }
  set_playing(false);
}

bool GuiApp::screenshot(const std::string& path, std::string& error) {
  shot_pending_ = path;
  advance();  // a frame like any other (it steps only while playing)
  draw_and_swap();
  error = shot_error_;
  return shot_error_.empty();
}

void GuiApp::layout() {
  glfwGetFramebufferSize(window_, &fb_w_, &fb_h_);
  glfwGetWindowSize(window_, &win_w_, &win_h_);
  scale_ = win_w_ > 0 ? static_cast<float>(fb_w_) / static_cast<float>(win_w_) : 1.0f;
  viewport_.x = static_cast<int>(kPanelWidth * scale_);
  viewport_.y = static_cast<int>((kPlotsHeight + kStatusHeight) * scale_);
  viewport_.width = std::max(1, fb_w_ - viewport_.x);
  viewport_.height = std::max(1, fb_h_ - viewport_.y);
}

void GuiApp::draw_and_swap() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  input_.deliver();
  ImGui::NewFrame();
  layout();
  probe_.clear();
  handle_keys();
  handle_mouse();
  const float w = static_cast<float>(win_w_), h = static_cast<float>(win_h_);
  PanelStatus status{playing_, speed_, edits_pending_, confirm_open_,
                   confirm_command_.empty() ? "" : (confirm_command_[0] == "quit" ? "quitting" : confirm_command_[0] + "ing")};
  draw_panel(session_, status, panel_, view_, commands_, probe_, h, kStatusHeight);
  draw_plots(session_, probe_, kPanelWidth, h - kStatusHeight - kPlotsHeight, w - kPanelWidth, kPlotsHeight);
  draw_status();
  // the log in the view's top right corner, under the rates
  draw_log(session_, panel_, probe_, w - 470.0f, 34.0f, 460.0f, 210.0f);
  draw_help();

  glViewport(0, 0, fb_w_, fb_h_);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.105f, 0.11f, 0.125f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const double clock = std::chrono::duration<double>(Clock::now() - start_).count();
  renderer_.draw(session_, camera_, view_, viewport_, clock, drag_, hovered_);
  draw_overlay();
  ImGui::Render();
  glViewport(0, 0, fb_w_, fb_h_);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

  if (!shot_pending_.empty()) {
    std::string error;
    bool ok = write_framebuffer_png(shot_pending_, fb_w_, fb_h_, error);
    if (ok && !options_.probe_path.empty() && options_.batch) ok = write_probe(error);
    shot_error_ = ok ? "" : error;
    session_.note(ok ? "wrote screenshot " + shot_pending_ : "screenshot " + shot_pending_ + ": " + error, !ok);
    if (!ok) panel_.show_log = true;
    shot_pending_.clear();
  }
  if (!options_.batch && !options_.probe_path.empty()) {
    std::string error;
    write_probe(error);
  }
  glfwSwapBuffers(window_);
  ++frames_;
  measure_rates();
}

void GuiApp::measure_rates() {
  ++rate_frames_;
  const double wall = std::chrono::duration<double>(Clock::now() - rate_start_).count();
  if (wall < 0.5) return;
  fps_ = static_cast<double>(rate_frames_) / wall;
  rtf_ = (session_.time() - rate_sim_start_) / wall;
  if (rtf_ < 0) rtf_ = 0;  // a reset went back in time
  rate_frames_ = 0;
  rate_start_ = Clock::now();
  rate_sim_start_ = session_.time();
}

void GuiApp::handle_keys() {
  const bool typing = ImGui::GetIO().WantTextInput;
  for (const auto& [key, mods] : input_.take_presses()) {
    const bool ctrl = (mods & GLFW_MOD_CONTROL) != 0, shift = (mods & GLFW_MOD_SHIFT) != 0;
    if (ctrl && key == GLFW_KEY_Q) commands_.push({"quit"});
    else if (ctrl && key == GLFW_KEY_S) commands_.push({"save", panel_.save_path});
    else if (typing) continue;  // the key is the text field's
    else if (ctrl && key == GLFW_KEY_Z) commands_.push({shift ? "redo" : "undo"});
    else if (ctrl && key == GLFW_KEY_Y) commands_.push({"redo"});
    else if (ctrl) continue;
    else if (key == GLFW_KEY_SPACE) commands_.push({"toggle"});
    else if (key == GLFW_KEY_RIGHT || key == GLFW_KEY_PERIOD) commands_.push({"step", shift ? "100" : "1"});
    else if (key == GLFW_KEY_R) commands_.push({"reset"});
    else if (key == GLFW_KEY_P) commands_.push({"replan"});
    else if (key == GLFW_KEY_C) commands_.push({"camera", "reset"});
    else if (key == GLFW_KEY_L) panel_.show_log = !panel_.show_log;
    else if (key == GLFW_KEY_H || key == GLFW_KEY_F1) help_ = !help_;
    else if (key == GLFW_KEY_ESCAPE) help_ = false, panel_.show_log = false;
  }
}

// A ray from the camera through the mouse (window pixels, origin top left).
bool GuiApp::mouse_ray(float mx, float my, Eigen::Vector3f& origin, Eigen::Vector3f& dir) const {
  const float fx = mx * scale_, fy = (static_cast<float>(win_h_) - my) * scale_;
  const float nx = 2.0f * (fx - static_cast<float>(viewport_.x)) / static_cast<float>(viewport_.width) - 1.0f;
  const float ny = 2.0f * (fy - static_cast<float>(viewport_.y)) / static_cast<float>(viewport_.height) - 1.0f;
  const Eigen::Matrix4f inv = renderer_.view_projection().inverse();
  Eigen::Vector4f a = inv * Eigen::Vector4f(nx, ny, -1.0f, 1.0f), b = inv * Eigen::Vector4f(nx, ny, 1.0f, 1.0f);
  if (std::abs(a.w()) < 1e-9f || std::abs(b.w()) < 1e-9f) return false;
  origin = a.head<3>() / a.w();
  dir = (b.head<3>() / b.w() - origin).normalized();
  return true;
}

// The handle (its name) or ring (NAME@ring) nearest the mouse within 16 px
// (8 px from a ring's line); "" when none.
std::string GuiApp::pick(const ImVec2& m) const {
  std::string best_name;
  float best = 16.0f;
  const Eigen::Vector2f mouse(m.x, m.y);
  for (const Handle& h : Renderer::handles(session_)) {
    Eigen::Vector2f px;
    if (renderer_.project(h.position, viewport_, fb_h_, px) && (px / scale_ - mouse).norm() < best)
      best = (px / scale_ - mouse).norm(), best_name = h.name;
  }
  if (!best_name.empty()) return best_name;
  best = 8.0f;
  for (const Handle& h : Renderer::handles(session_)) {
    Eigen::Vector2f a, b;
    const std::vector<Eigen::Vector3f> ring = h.ring();
    for (std::size_t i = 1; i < ring.size(); ++i) {
      if (!renderer_.project(ring[i - 1], viewport_, fb_h_, a) || !renderer_.project(ring[i], viewport_, fb_h_, b)) continue;
      a /= scale_, b /= scale_;
      const float t = std::clamp((mouse - a).dot(b - a) / std::max(1e-6f, (b - a).squaredNorm()), 0.0f, 1.0f);
      const float d = (a + t * (b - a) - mouse).norm();
      if (d < best) best = d, best_name = h.name + "@ring";
    }
  }
  return best_name;
}

// The mouse ray's point on the horizontal plane through `at`; false when parallel or behind.
bool GuiApp::on_plane(const ImVec2& m, const Eigen::Vector3f& at, Eigen::Vector3f& point) const {
  Eigen::Vector3f o, d;
  if (!mouse_ray(m.x, m.y, o, d) || std::abs(d.z()) < 1e-4f) return false;
  const float t = (at.z() - o.z()) / d.z();
  if (t <= 0) return false;
  point = o + t * d;
  return true;
}

// A click on a handle grabs it, on a ring turns it, elsewhere orbits.
void GuiApp::grab(const ImVec2& m) {
  const bool ring = hovered_.size() > 5 && hovered_.compare(hovered_.size() - 5, 5, "@ring") == 0;
  const std::string name = ring ? hovered_.substr(0, hovered_.size() - 5) : hovered_;
  if (!name.empty()) drag_ = Renderer::handle(session_, name);
  Eigen::Vector3f p;
  if (drag_ && ring && on_plane(m, drag_->position, p)) {
    drag_->turning = true;
    drag_->grab_angle = std::atan2(p.y() - drag_->position.y(), p.x() - drag_->position.x());
    drag_->yaw_at_grab = drag_->rpy.z();
  }
  orbiting_ = !drag_;
}

// Moves the dragged handle: on its horizontal plane, or (shift) vertically
// on the plane through it that faces the camera; or turns it by its ring.
void GuiApp::drag_handle(const ImVec2& m) {
  Eigen::Vector3f p;
  if (drag_->turning) {
    if (!on_plane(m, drag_->position, p)) return;
    const float angle = std::atan2(p.y() - drag_->position.y(), p.x() - drag_->position.x());
    drag_->rpy.z() = std::remainder(drag_->yaw_at_grab + angle - drag_->grab_angle, 2.0f * 3.14159265f);
    return;
  }
  if (ImGui::GetIO().KeyShift) {
    Eigen::Vector3f o, d;
    if (!mouse_ray(m.x, m.y, o, d)) return;
    Eigen::Vector3f n = camera_.eye() - drag_->position;
    n.z() = 0.0f;
    if (n.norm() < 1e-6f || std::abs(d.dot(n.normalized())) < 1e-4f) return;
    n.normalize();
    const float t = (drag_->position - o).dot(n) / d.dot(n);
    if (t > 0) drag_->position.z() = std::max(0.0f, (o + t * d).z());
  } else if (on_plane(m, drag_->position, p)) {
    drag_->position.head<2>() = p.head<2>();
  }
}

void GuiApp::handle_mouse() {
  ImGuiIO& io = ImGui::GetIO();
  const ImVec2 m = io.MousePos;
  const float fx = m.x * scale_, fy = (static_cast<float>(win_h_) - m.y) * scale_;
  const bool inside = fx >= static_cast<float>(viewport_.x) && fy >= static_cast<float>(viewport_.y) &&
                      fx < static_cast<float>(viewport_.x + viewport_.width) &&
                      fy < static_cast<float>(viewport_.y + viewport_.height);
  const bool free = inside && !io.WantCaptureMouse;
  if (!drag_) hovered_ = free && view_.handles ? pick(m) : std::string();
  if (free && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) grab(m);
  // the release frame moves it too: its moves may have come with the release
  if (drag_) drag_handle(m);
  if (drag_ && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    const Eigen::Vector3f p = drag_->position, r = drag_->rpy;
    if (drag_->turning)
      commands_.push({"set", drag_->rpy_key, "[" + format_double(r.x()) + ", " + format_double(r.y()) + ", " +
                                                 format_double(r.z()) + "]"});
    else
      commands_.push({"move", drag_->name, format_double(p.x()), format_double(p.y()), format_double(p.z())});
    drag_.reset();
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) orbiting_ = false;
  if (orbiting_) camera_.orbit(io.MouseDelta.x, io.MouseDelta.y);
  if (free && (ImGui::IsMouseDown(ImGuiMouseButton_Right) || ImGui::IsMouseDown(ImGuiMouseButton_Middle)))
    camera_.pan(io.MouseDelta.x, io.MouseDelta.y, static_cast<float>(viewport_.height) / scale_);
  if (free && io.MouseWheel != 0.0f) camera_.zoom(io.MouseWheel);
}

bool GuiApp::view(const std::vector<std::string>& words, std::string& error) {
  auto number = [&](std::size_t i, float& out) {
    double v = 0;
    if (!parse_number(words[i], v)) return false;
    out = static_cast<float>(v);
    return true;
  };
  if (words[0] == "slice") {
    if (words.size() != 2 || !number(1, view_.heat_z)) return error = "expected slice Z (m)", false;
    view_.heat_map = true;
    return true;
  }
  if (words[0] == "camera") {
    if (words.size() == 2 && words[1] == "reset") return fit_camera(), true;
    Camera c = camera_;
    const bool ok = (words.size() == 4 || words.size() == 7) && number(1, c.yaw) && number(2, c.pitch) &&
                    number(3, c.distance) && (words.size() == 4 || (number(4, c.target.x()) && number(5, c.target.y()) &&
                                                                    number(6, c.target.z())));
    if (!ok) return error = "expected camera YAW PITCH DISTANCE [X Y Z] (rad, rad, m, m) or camera reset", false;
    c.distance = std::max(0.15f, c.distance);
    camera_ = c;
    return true;
  }
  if (words.size() != 3 || (words[2] != "on" && words[2] != "off")) return error = "expected show NAME on|off", false;
  const std::map<std::string, bool*> toggles = {
      {"grid", &view_.grid},      {"obstacles", &view_.obstacles}, {"voxels", &view_.voxels},
      {"slice", &view_.heat_map}, {"waypoints", &view_.waypoints}, {"spline", &view_.curve},
      {"trace", &view_.trace},    {"frames", &view_.frames},       {"clearance", &view_.clearance},
      {"handles", &view_.handles}};
  auto it = toggles.find(words[1]);
  if (it == toggles.end())
    return error = "unknown view item \"" + words[1] +
                   "\" (grid, obstacles, voxels, slice, waypoints, spline, trace, frames, clearance, handles)",
           false;
  *it->second = words[2] == "on";
  return true;
}

}  // namespace vsnet
