#include "vsnet/app/gui.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "vsnet/app/cli_args.h"
#include "vsnet/app/gui_render.h"
#include "vsnet/app/gui_session.h"
#include "vsnet/runner/json_writer.h"
#include "vsnet/runner/setup.h"

namespace vsnet {

const char* const kGuiHelp =
    "usage: vsnet gui [SCENARIO.yaml] [--variant V] [--frames N --screenshot FILE.png]\n"
    "                 [--commands FILE] [--speed X] [--size WxH] [--samples N] [--probe FILE.json]\n"
    "                 [--plugin-path DIR]...\n"
    "The interactive desktop simulator: the 3D view (robot, obstacles, map, distance-field\n"
    "slice, path, spline, tool trace, goal and approach frames, contacts, clearance), a panel\n"
    "(open, variants, plugins and their parameters, goal and obstacles, replan, play, speed,\n"
    "save, screenshot) and live plots, over the same runner as `vsnet run`. Without a file it\n"
    "opens the bundled default scenario.\n"
    "--frames N      render N frames while simulating (speed X, 1 by default: 1/60 s of\n"
    "                simulated time per frame at X=1), save --screenshot and exit; for tests\n"
    "                under xvfb-run -a -s \"-screen 0 1280x800x24\"\n"
    "--commands FILE run a command file first, one per line: open PATH [VARIANT] |\n"
    "                variant NAME | set KEY VALUE | plugin STAGE NAME | move goal|OBSTACLE X Y Z |\n"
    "                replan | reset | step N | run | save FILE.yaml | result FILE.json |\n"
    "                screenshot FILE.png | frames N | speed X | play | pause |\n"
    "                show grid|obstacles|voxels|slice|waypoints|spline|trace|frames|clearance|\n"
    "                handles on|off | slice Z | camera YAW PITCH DISTANCE [X Y Z]; then exit\n"
    "                (unless --frames is given too). A bad line exits 2.\n"
    "--samples N     multisampling (default 4, 0 with --frames / --commands: software GL)\n"
    "--probe FILE    with each screenshot, write the camera (view_projection, viewport) and\n"
    "                the robot's q as JSON, so tests can find the robot in the image\n"
    "exit: 0 done, 2 bad input or no display, 3 internal fault\n";

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kExitOk = 0, kExitUsage = 2, kExitFault = 3;
constexpr float kPanelWidth = 410.0f;   // [px] control panel on the left
constexpr float kPlotsHeight = 200.0f;  // [px] live plots under the 3D view
constexpr float kStatusHeight = 28.0f;  // [px] status bar at the bottom
constexpr double kFrameTime = 1.0 / 60.0;  // [s] of wall time per frame at speed 1 (--frames)
constexpr double kReplanInterval = 0.3;    // [s] least wall time between live replans while dragging

// GLFW reports errors through a C callback; keep the last one for the message.
std::string g_glfw_error;
void on_glfw_error(int code, const char* text) { g_glfw_error = std::to_string(code) + ": " + text; }

std::string value_text(const ParamValue& v) {
  switch (v.type) {
    case ParamValue::Type::Number: return format_double(v.number);
    case ParamValue::Type::Bool: return v.boolean ? "true" : "false";
    case ParamValue::Type::NumberList: {
      std::string s = "[";
      for (std::size_t i = 0; i < v.numbers.size(); ++i) s += (i ? ", " : "") + format_double(v.numbers[i]);
      return s + "]";
    }
    case ParamValue::Type::String: return v.text;
  }
  return v.text;
}

std::vector<std::string> split_choices(const char* choices) {
  std::vector<std::string> out;
  std::stringstream ss(choices ? choices : "");
  for (std::string c; std::getline(ss, c, '|');) out.push_back(c);
  return out;
}

std::filesystem::path recent_file() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  if (xdg && *xdg) return std::filesystem::path(xdg) / "vsnet" / "gui_recent.txt";
  if (home && *home) return std::filesystem::path(home) / ".config" / "vsnet" / "gui_recent.txt";
  return {};
}

ImU32 rgba(float r, float g, float b, float a = 1.0f) { return ImGui::ColorConvertFloat4ToU32(ImVec4(r, g, b, a)); }

struct Series {
  const std::vector<float>* values;
  ImU32 colour;
  const char* label;
};

// A compact multi-series line plot drawn with ImGui's draw list (PlotLines
// draws one series only): frame, grid, reference lines, legend, last values.
void plot(const char* title, const std::vector<Series>& series, float y_min, float y_max, const char* unit,
          const ImVec2& size, const std::vector<std::pair<float, ImU32>>& reference_lines = {}) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton(title, size);
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  dl->AddRectFilled(p0, p1, rgba(0.075f, 0.08f, 0.095f), 3.0f);
  dl->AddRect(p0, p1, rgba(0.25f, 0.27f, 0.31f), 3.0f);
  if (y_min >= y_max) {  // autoscale from 0 (or below)
    y_min = 0.0f, y_max = 0.0f;
    for (const auto& s : series)
      for (float v : *s.values) y_max = std::max(y_max, v), y_min = std::min(y_min, v);
    if (y_max <= y_min) y_max = y_min + 1e-6f;
    y_max += 0.08f * (y_max - y_min);
  }
  const float left = p0.x + 6.0f, right = p1.x - 6.0f, top = p0.y + 40.0f, bottom = p1.y - 16.0f;
  auto to_y = [&](float v) { return bottom - (std::clamp(v, y_min, y_max) - y_min) / (y_max - y_min) * (bottom - top); };
  for (int i = 0; i <= 4; ++i) {
    const float y = top + (bottom - top) * static_cast<float>(i) / 4.0f;
    dl->AddLine(ImVec2(left, y), ImVec2(right, y), rgba(0.18f, 0.19f, 0.22f));
  }
  for (const auto& [v, c] : reference_lines) dl->AddLine(ImVec2(left, to_y(v)), ImVec2(right, to_y(v)), c, 1.5f);
  for (const auto& s : series) {
    const std::size_t n = s.values->size();
    if (n < 2) continue;
    const int width = static_cast<int>(right - left);
    const std::size_t step = std::max<std::size_t>(1, n / static_cast<std::size_t>(std::max(1, width)));
    std::vector<ImVec2> pts;
    for (std::size_t i = 0; i < n; i += step)
      pts.emplace_back(left + (right - left) * static_cast<float>(i) / static_cast<float>(n - 1), to_y((*s.values)[i]));
    pts.emplace_back(right, to_y(s.values->back()));
    dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), s.colour, 0, 1.5f);
  }
  char text[128];
  dl->AddText(ImVec2(p0.x + 6, p0.y + 4), rgba(0.85f, 0.87f, 0.9f), title);
  // legend: the series' labels and last values, on the title row after the title
  float x = p0.x + 12.0f + ImGui::CalcTextSize(title).x;
  for (const auto& s : series) {
    if (series.size() > 3) std::snprintf(text, sizeof text, "%s", s.label);
    else std::snprintf(text, sizeof text, "%s %.3g", s.label, s.values->empty() ? 0.0 : double(s.values->back()));
    dl->AddText(ImVec2(x, p0.y + 4), s.colour, text);
    x += ImGui::CalcTextSize(text).x + 8.0f;
  }
  std::snprintf(text, sizeof text, "%.3g %s", double(y_max), unit);
  dl->AddText(ImVec2(left, top - 17), rgba(0.5f, 0.52f, 0.56f), text);
  std::snprintf(text, sizeof text, "%.3g", double(y_min));
  dl->AddText(ImVec2(left, bottom + 1), rgba(0.5f, 0.52f, 0.56f), text);
}

void apply_style(ImGuiIO& io) {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0.0f;
  s.FrameRounding = 3.0f;
  s.GrabRounding = 3.0f;
  s.WindowBorderSize = 0.0f;
  s.FramePadding = ImVec2(6, 3);
  s.ItemSpacing = ImVec2(7, 5);
  s.IndentSpacing = 14.0f;
  ImVec4* c = s.Colors;
  c[ImGuiCol_WindowBg] = ImVec4(0.105f, 0.11f, 0.125f, 1.0f);
  c[ImGuiCol_ChildBg] = ImVec4(0.09f, 0.095f, 0.11f, 1.0f);
  c[ImGuiCol_FrameBg] = ImVec4(0.17f, 0.18f, 0.21f, 1.0f);
  c[ImGuiCol_FrameBgHovered] = ImVec4(0.23f, 0.25f, 0.29f, 1.0f);
  c[ImGuiCol_FrameBgActive] = ImVec4(0.26f, 0.30f, 0.36f, 1.0f);
  c[ImGuiCol_Header] = ImVec4(0.18f, 0.22f, 0.28f, 1.0f);
  c[ImGuiCol_HeaderHovered] = ImVec4(0.22f, 0.30f, 0.40f, 1.0f);
  c[ImGuiCol_HeaderActive] = ImVec4(0.24f, 0.36f, 0.50f, 1.0f);
  c[ImGuiCol_Button] = ImVec4(0.20f, 0.27f, 0.36f, 1.0f);
  c[ImGuiCol_ButtonHovered] = ImVec4(0.26f, 0.38f, 0.52f, 1.0f);
  c[ImGuiCol_ButtonActive] = ImVec4(0.30f, 0.46f, 0.64f, 1.0f);
  c[ImGuiCol_CheckMark] = ImVec4(0.45f, 0.72f, 1.0f, 1.0f);
  c[ImGuiCol_SliderGrab] = ImVec4(0.40f, 0.62f, 0.90f, 1.0f);
  c[ImGuiCol_TitleBgActive] = ImVec4(0.14f, 0.17f, 0.22f, 1.0f);
  c[ImGuiCol_Separator] = ImVec4(0.24f, 0.26f, 0.30f, 1.0f);
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (std::filesystem::exists(font)) io.Fonts->AddFontFromFileTTF(font, 15.0f);
}

class GuiApp {
 public:
  GuiApp(GLFWwindow* window, std::vector<std::string> plugin_path) : window_(window), session_(std::move(plugin_path)) {}

  bool init(std::string& error) { return renderer_.init(error); }
  GuiSession& session() { return session_; }

  void set_speed(double speed) { speed_ = speed; }
  void set_playing(bool playing) { playing_ = playing; }
  void set_probe(const std::string& path) { probe_path_ = path; }
  void set_persist_recent(bool persist) { persist_recent_ = persist; }
  void set_fixed_step(bool fixed) { fixed_step_ = fixed; }
  void set_paths(const std::string& scenario) {
    open_path_ = scenario;
    const std::string stem = std::filesystem::path(scenario).stem().string();
    save_path_ = stem + "_edited.yaml";
  }

  void load_recent() {
    const auto file = recent_file();
    if (!persist_recent_ || file.empty()) return;
    std::ifstream in(file);
    std::vector<std::string> recent;
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) recent.push_back(line);
    session_.set_recent(recent);
  }

  void save_recent() {
    const auto file = recent_file();
    if (!persist_recent_ || file.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    std::ofstream out(file);
    for (const auto& r : session_.recent()) out << r << '\n';
  }

  bool open(const std::string& path, const std::string& variant = "") {
    const bool ok = session_.open(path, variant);
    if (ok) {
      set_paths(path);
      edits_pending_ = false;
      save_recent();
    }
    return ok;
  }

  /// One frame: input, simulation, panel, 3D view, screenshot, swap.
  /// Returns false when a screenshot failed.
  bool frame(std::string& error) {
    glfwPollEvents();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();

    int fb_w = 0, fb_h = 0, win_w = 0, win_h = 0;
    glfwGetFramebufferSize(window_, &fb_w, &fb_h);
    glfwGetWindowSize(window_, &win_w, &win_h);
    const float scale = win_w > 0 ? static_cast<float>(fb_w) / static_cast<float>(win_w) : 1.0f;
    viewport_.x = static_cast<int>(kPanelWidth * scale);
    viewport_.y = static_cast<int>((kPlotsHeight + kStatusHeight) * scale);
    viewport_.width = std::max(1, fb_w - viewport_.x);
    viewport_.height = std::max(1, fb_h - viewport_.y);

    handle_mouse(scale, win_h);
    advance();
    if (replan_wanted_ && seconds_since(last_replan_) > kReplanInterval) replan_now();
    draw_panel(static_cast<float>(win_w), static_cast<float>(win_h));
    draw_plots(static_cast<float>(win_w), static_cast<float>(win_h));
    draw_status(static_cast<float>(win_w), static_cast<float>(win_h));

    glViewport(0, 0, fb_w, fb_h);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.105f, 0.11f, 0.125f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const double clock = std::chrono::duration<double>(Clock::now() - start_).count();
    renderer_.draw(session_, camera_, view_, viewport_, clock, drag_, hovered_);
    draw_overlay(scale, win_h);
    ImGui::Render();
    glViewport(0, 0, fb_w, fb_h);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

    bool ok = true;
    if (!screenshot_pending_.empty()) {
      ok = write_framebuffer_png(screenshot_pending_, fb_w, fb_h, error);
      if (ok && !probe_path_.empty()) ok = write_probe(fb_w, fb_h, error);
      message_ = ok ? "screenshot " + screenshot_pending_ : error;
      screenshot_pending_.clear();
    }
    glfwSwapBuffers(window_);
    ++frames_;
    return ok;
  }

  void request_screenshot(const std::string& path) { screenshot_pending_ = path; }

  /// `show NAME on|off` and `slice Z`: the View toggles, for command files.
  bool view_command(const std::vector<std::string>& words, std::string& error) {
    if (words[0] == "slice") {
      if (words.size() != 2) return error = "expected slice Z (m)", false;
      view_.heat_map = true;
      view_.heat_z = static_cast<float>(std::atof(words[1].c_str()));
      return true;
    }
    if (words.size() != 3 || (words[2] != "on" && words[2] != "off"))
      return error = "expected show NAME on|off", false;
    const std::map<std::string, bool*> toggles = {
        {"grid", &view_.grid},       {"obstacles", &view_.obstacles}, {"voxels", &view_.voxels},
        {"slice", &view_.heat_map},  {"waypoints", &view_.waypoints}, {"spline", &view_.curve},
        {"trace", &view_.trace},     {"frames", &view_.frames},       {"clearance", &view_.clearance},
        {"handles", &view_.handles}};
    auto it = toggles.find(words[1]);
    if (it == toggles.end())
      return error = "unknown view item \"" + words[1] + "\" (grid, obstacles, voxels, slice, waypoints, spline, "
                     "trace, frames, clearance, handles)", false;
    *it->second = words[2] == "on";
    return true;
  }

  /// `camera YAW PITCH DISTANCE [X Y Z]` (rad, rad, m, target m).
  bool camera_command(const std::vector<std::string>& words, std::string& error) {
    if (words.size() != 4 && words.size() != 7) return error = "expected camera YAW PITCH DISTANCE [X Y Z]", false;
    camera_.yaw = static_cast<float>(std::atof(words[1].c_str()));
    camera_.pitch = static_cast<float>(std::atof(words[2].c_str()));
    camera_.distance = std::max(0.15f, static_cast<float>(std::atof(words[3].c_str())));
    if (words.size() == 7)
      camera_.target = Eigen::Vector3f(static_cast<float>(std::atof(words[4].c_str())),
                                       static_cast<float>(std::atof(words[5].c_str())),
                                       static_cast<float>(std::atof(words[6].c_str())));
    return true;
  }

 private:
  static double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

  // ---------------------------------------------------------------- running
  void advance() {
    const Simulation* sim = session_.sim();
    if (!playing_ || !sim || sim->done()) return;
    const double dt = sim->scenario().sim.dt;
    if (speed_ >= kMaxSpeed) {
      // as fast as possible: keep the frame responsive (~25 ms of stepping)
      const auto until = Clock::now() + std::chrono::milliseconds(25);
      while (Clock::now() < until && !session_.sim()->done()) session_.step(50);
      return;
    }
    const double frame_s = fixed_step_ ? kFrameTime : std::min(0.1, seconds_since(last_frame_));
    last_frame_ = Clock::now();
    tick_budget_ += speed_ * frame_s / dt;
    const long long ticks = static_cast<long long>(tick_budget_);
    tick_budget_ -= static_cast<double>(ticks);
    session_.step(ticks);
  }

  void replan_now() {
    replan_wanted_ = false;
    last_replan_ = Clock::now();
    if (session_.replan()) edits_pending_ = false;
  }

  // An edit was made: replan now (live) or remember it for the Replan button.
  void edited(bool immediate) {
    edits_pending_ = true;
    if (!live_replan_) return;
    if (immediate) replan_now();
    else replan_wanted_ = true;
  }

  // ---------------------------------------------------------------- mouse
  // A ray from the camera through the mouse (window pixels, origin top left).
  bool mouse_ray(float mx, float my, float scale, int win_h, Eigen::Vector3f& origin, Eigen::Vector3f& dir) const {
    const float fx = mx * scale, fy = (static_cast<float>(win_h) - my) * scale;
    const float nx = 2.0f * (fx - static_cast<float>(viewport_.x)) / static_cast<float>(viewport_.width) - 1.0f;
    const float ny = 2.0f * (fy - static_cast<float>(viewport_.y)) / static_cast<float>(viewport_.height) - 1.0f;
    const Eigen::Matrix4f inv = renderer_.view_projection().inverse();
    Eigen::Vector4f a = inv * Eigen::Vector4f(nx, ny, -1.0f, 1.0f), b = inv * Eigen::Vector4f(nx, ny, 1.0f, 1.0f);
    if (std::abs(a.w()) < 1e-9f || std::abs(b.w()) < 1e-9f) return false;
    origin = a.head<3>() / a.w();
    dir = (b.head<3>() / b.w() - origin).normalized();
    return true;
  }

  void handle_mouse(float scale, int win_h) {
    ImGuiIO& io = ImGui::GetIO();
    const ImVec2 m = io.MousePos;
    const float fx = m.x * scale, fy = (static_cast<float>(win_h) - m.y) * scale;
    const bool inside = fx >= static_cast<float>(viewport_.x) && fy >= static_cast<float>(viewport_.y) &&
                        fx < static_cast<float>(viewport_.x + viewport_.width) &&
                        fy < static_cast<float>(viewport_.y + viewport_.height);
    const bool free = inside && !io.WantCaptureMouse;

    // hover: the nearest handle within 14 px
    hovered_.clear();
    if (free && view_.handles && !drag_) {
      float best = 14.0f;
      for (const Handle& h : Renderer::handles(session_)) {
        Eigen::Vector2f px;
        if (!renderer_.project(h.position, viewport_, static_cast<int>(static_cast<float>(win_h) * scale), px)) continue;
        const float d = (px / scale - Eigen::Vector2f(m.x, m.y)).norm();
        if (d < best) best = d, hovered_ = h.name;
      }
    }
    if (free && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      if (!hovered_.empty()) {
        for (const Handle& h : Renderer::handles(session_))
          if (h.name == hovered_) drag_ = h;
      } else {
        orbiting_ = true;
      }
    }
    if (drag_ && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      Eigen::Vector3f o, d;
      if (mouse_ray(m.x, m.y, scale, win_h, o, d)) {
        if (io.KeyShift) {
          // vertical: the plane through the handle facing the camera horizontally
          Eigen::Vector3f n = camera_.eye() - drag_->position;
          n.z() = 0.0f;
          if (n.norm() > 1e-6f && std::abs(d.dot(n.normalized())) > 1e-4f) {
            n.normalize();
            const float t = (drag_->position - o).dot(n) / d.dot(n);
            if (t > 0) drag_->position.z() = std::max(0.0f, (o + t * d).z());
          }
        } else if (std::abs(d.z()) > 1e-4f) {
          const float t = (drag_->position.z() - o.z()) / d.z();
          if (t > 0) {
            const Eigen::Vector3f p = o + t * d;
            drag_->position.x() = p.x(), drag_->position.y() = p.y();
          }
        }
      }
    }
    if (drag_ && ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
      if (session_.move(drag_->name, drag_->position.cast<double>())) edited(true);
      drag_.reset();
    }
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) orbiting_ = false;
    if (orbiting_) camera_.orbit(io.MouseDelta.x, io.MouseDelta.y);
    if (free && (ImGui::IsMouseDown(ImGuiMouseButton_Right) || ImGui::IsMouseDown(ImGuiMouseButton_Middle)))
      camera_.pan(io.MouseDelta.x, io.MouseDelta.y, static_cast<float>(viewport_.height) / scale);
    if (free && io.MouseWheel != 0.0f) camera_.zoom(io.MouseWheel);
    if (!io.WantCaptureKeyboard && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space))) playing_ = !playing_;
  }

  // ---------------------------------------------------------------- panel
  void draw_panel(float win_w, float win_h) {
    (void)win_w;
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth, win_h - kStatusHeight));
    ImGui::Begin("vsnet", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoBringToFrontOnFocus);
    ImGui::TextColored(ImVec4(0.55f, 0.78f, 1.0f, 1.0f), "vsnet");
    ImGui::SameLine();
    ImGui::TextDisabled("virtual security net simulator %s", VSNET_VERSION);
    if (const Simulation* sim = session_.sim()) {
      ImGui::Text("%s", sim->scenario().name.c_str());
      ImGui::SameLine();
      ImGui::TextDisabled("variant %s", session_.edited().variant.c_str());
    }
    ImGui::Separator();
    draw_file_section();
    draw_run_section();
    draw_pipeline_section();
    draw_world_section();
    draw_view_section();
    ImGui::End();
  }

  void draw_file_section() {
    if (!ImGui::CollapsingHeader("Scenario", ImGuiTreeNodeFlags_DefaultOpen)) return;
    ImGui::SetNextItemWidth(-70);
    const bool enter = ImGui::InputText("##open", &open_path_, ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SameLine();
    if (ImGui::Button("Open", ImVec2(-1, 0)) || enter) open(open_path_);
    const auto& recent = session_.recent();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::BeginCombo("##recent", "recent files")) {
      for (const auto& r : recent)
        if (ImGui::Selectable(r.c_str())) {
          const std::string path = r;  // open() reorders the list
          open(path);
          break;
        }
      ImGui::EndCombo();
    }
    // variants
    const std::string current = session_.edited().variant;
    ImGui::SetNextItemWidth(-70);
    if (ImGui::BeginCombo("variant", current.c_str())) {
      std::vector<std::string> names{"base"};
      names.insert(names.end(), session_.variant_names().begin(), session_.variant_names().end());
      for (const auto& v : names)
        if (ImGui::Selectable(v.c_str(), v == current) && v != current) {
          if (session_.select_variant(v)) edits_pending_ = false;
        }
      ImGui::EndCombo();
    }
    ImGui::SetNextItemWidth(-70);
    ImGui::InputText("##save", &save_path_);
    ImGui::SameLine();
    if (ImGui::Button("Save", ImVec2(-1, 0))) session_.save(save_path_);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("writes the scenario of the current run (with its start pose):\n"
                        "vsnet run on it reproduces this run");
    ImGui::SetNextItemWidth(-70);
    ImGui::InputText("##shot", &shot_path_);
    ImGui::SameLine();
    if (ImGui::Button("PNG", ImVec2(-1, 0))) request_screenshot(shot_path_);
  }

  void draw_run_section() {
    if (!ImGui::CollapsingHeader("Run", ImGuiTreeNodeFlags_DefaultOpen)) return;
    const Simulation* sim = session_.sim();
    const float w = (ImGui::GetContentRegionAvail().x - 4 * ImGui::GetStyle().ItemSpacing.x) / 5.0f;
    if (ImGui::Button(playing_ ? "Pause" : "Play", ImVec2(w, 0))) playing_ = !playing_;
    ImGui::SameLine();
    if (ImGui::Button("Step", ImVec2(w, 0))) session_.step(1);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("one control tick");
    ImGui::SameLine();
    if (ImGui::Button("+100", ImVec2(w, 0))) session_.step(100);
    ImGui::SameLine();
    if (ImGui::Button("Reset", ImVec2(w, 0)) && session_.reset()) edits_pending_ = false;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("restart the edited scenario from its initial_q");
    ImGui::SameLine();
    if (edits_pending_) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.62f, 0.42f, 0.12f, 1.0f));
    if (ImGui::Button("Replan", ImVec2(w, 0))) replan_now();
    if (edits_pending_) ImGui::PopStyleColor();
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("rebuild map, distance field, path and run from the current pose\nwith the edited scenario");
    // speed: log slider 0.1x .. 100x, the far right = as fast as possible
    float log_speed = static_cast<float>(std::log10(std::min(speed_, 100.0)));
    const bool max = speed_ >= kMaxSpeed;
    char label[32];
    std::snprintf(label, sizeof label, max ? "max" : "%.2gx", speed_);
    ImGui::SetNextItemWidth(-70);
    if (ImGui::SliderFloat("##speed", &log_speed, -1.0f, 2.0f, label)) speed_ = std::pow(10.0, double(log_speed));
    ImGui::SameLine();
    bool max_box = max;
    if (ImGui::Checkbox("max", &max_box)) speed_ = max_box ? kMaxSpeed : 1.0;
    ImGui::Checkbox("live replan on edits", &live_replan_);
    if (sim) {
      ImGui::TextDisabled("t = %.3f s   task %zu/%zu   path %zu waypoints", sim->time(), sim->task_index() + 1,
                          sim->scenario().tasks.size(), sim->path().waypoints.size());
    }
  }

  void draw_params(Stage stage, const PluginInfo& info) {
    const PluginConfig& config = session_.edited().pipeline[stage];
    if (info.param_count == 0) {
      ImGui::TextDisabled("no parameters");
      return;
    }
    if (!ImGui::BeginTable("params", 3, ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_RowBg)) return;
    ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthStretch, 1.1f);
    ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 1.4f);
    ImGui::TableSetupColumn("unit", ImGuiTableColumnFlags_WidthStretch, 0.6f);
    for (std::size_t i = 0; i < info.param_count; ++i) {
      const ParamSpec& p = info.params[i];
      const ParamEntry* entry = config.find(p.name);
      const std::string text = entry ? value_text(entry->value) : p.default_value;
      const std::string key = std::string("pipeline.") + to_string(stage) + ".params." + p.name;
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      if (entry) ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.45f, 1.0f), "%s", p.name);
      else ImGui::TextUnformatted(p.name);
      if (ImGui::IsItemHovered()) {
        std::string tip = std::string(p.doc) + "\ndefault " + p.default_value;
        if (std::isfinite(p.min) || std::isfinite(p.max))
          tip += ", range [" + format_double(p.min) + ", " + format_double(p.max) + "]";
        if (p.choices) tip += std::string(", one of ") + p.choices;
        ImGui::SetTooltip("%s", tip.c_str());
      }
      ImGui::TableSetColumnIndex(1);
      ImGui::SetNextItemWidth(-1);
      ImGui::PushID(p.name);
      std::optional<std::string> changed;
      switch (p.type) {
        case ParamType::Number: {
          double v = std::strtod(text.c_str(), nullptr);
          ImGui::InputDouble("##v", &v, 0.0, 0.0, "%.6g");
          if (ImGui::IsItemDeactivatedAfterEdit()) changed = format_double(std::clamp(v, p.min, p.max));
          break;
        }
        case ParamType::Integer: {
          int v = std::atoi(text.c_str());
          ImGui::InputInt("##v", &v);
          if (ImGui::IsItemDeactivatedAfterEdit())
            changed = std::to_string(static_cast<int>(std::clamp(double(v), p.min, p.max)));
          break;
        }
        case ParamType::Bool: {
          bool v = text == "true";
          if (ImGui::Checkbox("##v", &v)) changed = v ? "true" : "false";
          break;
        }
        case ParamType::String: {
          const auto choices = split_choices(p.choices);
          if (!choices.empty()) {
            if (ImGui::BeginCombo("##v", text.c_str())) {
              for (const auto& c : choices)
                if (ImGui::Selectable(c.c_str(), c == text) && c != text) changed = c;
              ImGui::EndCombo();
            }
            break;
          }
          [[fallthrough]];
        }
        case ParamType::Vector: {
          std::string& buffer = text_buffers_[key];
          if (!ImGui::IsItemActive() && buffer.empty()) buffer = text;
          ImGui::InputText("##v", &buffer);
          if (ImGui::IsItemDeactivatedAfterEdit()) changed = buffer, buffer.clear();
          break;
        }
      }
      ImGui::PopID();
      ImGui::TableSetColumnIndex(2);
      ImGui::TextDisabled("%s", p.unit);
      if (changed && session_.set(key, *changed)) edited(true);
    }
    ImGui::EndTable();
  }

  void draw_pipeline_section() {
    if (!ImGui::CollapsingHeader("Pipeline", ImGuiTreeNodeFlags_DefaultOpen)) return;
    const PluginRegistry& registry = session_.registry();
    for (Stage stage : kStages) {
      ImGui::PushID(static_cast<int>(stage));
      const std::string current = session_.edited().pipeline[stage].plugin;
      ImGui::AlignTextToFramePadding();
      ImGui::TextUnformatted(to_string(stage));
      ImGui::SameLine(95);
      ImGui::SetNextItemWidth(-1);
      if (ImGui::BeginCombo("##plugin", current.c_str())) {
        for (const LoadedPlugin* p : registry.of_kind(to_kind(stage))) {
          if (ImGui::Selectable(p->info->name, current == p->info->name) && current != p->info->name) {
            if (session_.set_plugin(stage, p->info->name)) edited(true);
          }
          if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s %s\n%s", p->info->name, p->info->version, p->info->description);
        }
        ImGui::EndCombo();
      }
      if (const LoadedPlugin* p = registry.lookup(to_kind(stage), current)) {
        if (ImGui::TreeNode("parameters")) {
          draw_params(stage, *p->info);
          ImGui::TreePop();
        }
      }
      ImGui::PopID();
    }
  }

  void draw_world_section() {
    if (!ImGui::CollapsingHeader("Goal and obstacles", ImGuiTreeNodeFlags_DefaultOpen)) return;
    Scenario s = session_.edited();
    bool changed = false, released = false;
    auto drag3 = [&](const char* label, Vec3& v, double speed, double lo, double hi) {
      ImGui::SetNextItemWidth(-60);
      changed |= ImGui::DragScalarN(label, ImGuiDataType_Double, v.data(), 3, static_cast<float>(speed), &lo, &hi, "%.3f");
      released |= ImGui::IsItemDeactivatedAfterEdit();
    };
    for (std::size_t t = 0; t < s.tasks.size(); ++t) {
      ImGui::PushID(static_cast<int>(t));
      TaskConfig& task = s.tasks[t];
      ImGui::TextDisabled(s.tasks.size() > 1 ? "task %zu goal (tool pose)" : "goal (tool pose)", t + 1);
      drag3("xyz m", task.goal.xyz, 0.002, -3.0, 3.0);
      drag3("rpy rad", task.goal.rpy, 0.01, -6.3, 6.3);
      ImGui::SetNextItemWidth(-60);
      double lo = 0.0, hi = 1.0;
      changed |= ImGui::DragScalar("approach m", ImGuiDataType_Double, &task.approach.distance, 0.002f, &lo, &hi, "%.3f");
      released |= ImGui::IsItemDeactivatedAfterEdit();
      ImGui::PopID();
    }
    for (std::size_t i = 0; i < s.world.obstacles.size(); ++i) {
      ObstacleConfig& o = s.world.obstacles[i];
      ImGui::PushID(static_cast<int>(100 + i));
      if (ImGui::TreeNode(o.name.c_str())) {
        if (o.kind != ObstacleConfig::Kind::Octomap) {
          drag3("xyz m", o.pose.xyz, 0.002, -3.0, 3.0);
          drag3("rpy rad", o.pose.rpy, 0.01, -6.3, 6.3);
        }
        double lo = 0.002, hi = 5.0;
        ImGui::SetNextItemWidth(-60);
        if (o.kind == ObstacleConfig::Kind::Box) {
          drag3("size m", o.size, 0.002, lo, hi);
        } else if (o.kind == ObstacleConfig::Kind::Sphere || o.kind == ObstacleConfig::Kind::Cylinder) {
          changed |= ImGui::DragScalar("radius m", ImGuiDataType_Double, &o.radius, 0.001f, &lo, &hi, "%.3f");
          released |= ImGui::IsItemDeactivatedAfterEdit();
          if (o.kind == ObstacleConfig::Kind::Cylinder) {
            ImGui::SetNextItemWidth(-60);
            changed |= ImGui::DragScalar("length m", ImGuiDataType_Double, &o.length, 0.002f, &lo, &hi, "%.3f");
            released |= ImGui::IsItemDeactivatedAfterEdit();
          }
        } else {
          ImGui::TextDisabled("octomap %s", o.octomap.c_str());
        }
        ImGui::TreePop();
      }
      ImGui::PopID();
    }
    ImGui::TextDisabled("or drag the blue handles in the view (shift: height)");
    if (changed && session_.commit(s)) edited(false);
    if (released) edited(true);
  }

  void draw_view_section() {
    if (!ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) return;
    if (ImGui::BeginTable("toggles", 3)) {
      auto toggle = [](const char* label, bool* v) {
        ImGui::TableNextColumn();
        ImGui::Checkbox(label, v);
      };
      toggle("grid", &view_.grid), toggle("obstacles", &view_.obstacles), toggle("voxels", &view_.voxels);
      toggle("waypoints", &view_.waypoints), toggle("spline", &view_.curve), toggle("trace", &view_.trace);
      toggle("frames", &view_.frames), toggle("clearance", &view_.clearance), toggle("handles", &view_.handles);
      ImGui::EndTable();
    }
    ImGui::Checkbox("distance slice", &view_.heat_map);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    float lo = 0.0f, hi = 1.3f;
    if (const Simulation* sim = session_.sim()) {
      lo = static_cast<float>(sim->scenario().map.bounds.min[2]);
      hi = static_cast<float>(sim->scenario().map.bounds.max[2]);
    }
    ImGui::SliderFloat("##heat", &view_.heat_z, lo, hi, "z = %.2f m");
    ImGui::SetNextItemWidth(-1);
    ImGui::SliderFloat("##heatmax", &view_.heat_max, 0.05f, 1.0f, "colour scale %.2f m");
    if (ImGui::Button("Reset camera")) camera_ = Camera();
  }

  void draw_plots(float win_w, float win_h) {
    ImGui::SetNextWindowPos(ImVec2(kPanelWidth, win_h - kStatusHeight - kPlotsHeight));
    ImGui::SetNextWindowSize(ImVec2(win_w - kPanelWidth, kPlotsHeight));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(6, 6));
    ImGui::Begin("plots", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoBringToFrontOnFocus);
    const PlotHistory& h = session_.history();
    const float gap = ImGui::GetStyle().ItemSpacing.x;
    const ImVec2 size((ImGui::GetContentRegionAvail().x - 3 * gap) / 4.0f, ImGui::GetContentRegionAvail().y);
    plot("cross-track", {{&h.cross_track, rgba(0.35f, 0.85f, 0.95f), "m"}}, 0, 0, "m", size);
    ImGui::SameLine();
    // joints normalised to their limits: 0 = lower, 1 = upper
    normalised_.resize(h.q.size());
    if (const Simulation* sim = session_.sim()) {
      const auto& limits = sim->model().limits();
      for (std::size_t j = 0; j < h.q.size() && j < limits.size(); ++j) {
        normalised_[j].resize(h.q[j].size());
        const float lo = static_cast<float>(limits[j].lower), span = static_cast<float>(limits[j].upper - limits[j].lower);
        for (std::size_t i = 0; i < h.q[j].size(); ++i) normalised_[j][i] = (h.q[j][i] - lo) / span;
      }
    }
    const ImU32 joint_colours[] = {rgba(0.95f, 0.35f, 0.3f), rgba(0.95f, 0.65f, 0.25f), rgba(0.9f, 0.9f, 0.3f),
                                          rgba(0.4f, 0.9f, 0.4f),   rgba(0.3f, 0.8f, 0.95f),  rgba(0.5f, 0.55f, 1.0f),
                                          rgba(0.85f, 0.5f, 0.95f)};
    const char* joint_labels[] = {"1", "2", "3", "4", "5", "6", "7", "8", "9"};
    std::vector<Series> joints;
    for (std::size_t j = 0; j < normalised_.size() && j < 9; ++j)
      joints.push_back({&normalised_[j], joint_colours[j % 7], joint_labels[j]});
    plot("joints / limits", joints, -0.05f, 1.05f, "", size,
         {{0.0f, rgba(0.9f, 0.25f, 0.2f, 0.8f)}, {1.0f, rgba(0.9f, 0.25f, 0.2f, 0.8f)}});
    ImGui::SameLine();
    plot("speed vs v_ref", {{&h.v_ref, rgba(0.6f, 0.6f, 0.65f), "v_ref"}, {&h.speed, rgba(0.95f, 0.55f, 0.25f), "|v|"}},
         0, 0, "m/s", size);
    ImGui::SameLine();
    plot("controller us", {{&h.controller_p50, rgba(0.4f, 0.9f, 0.5f), "p50"},
                           {&h.controller_p99, rgba(0.95f, 0.8f, 0.3f), "p99"}},
         0, 0, "us", size);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("the runner's controller timing so far (median, 99th percentile)\n"
                        "GUI-measured tick: %.1f us",
                        h.tick_us.empty() ? 0.0 : double(h.tick_us.back()));
    ImGui::End();
    ImGui::PopStyleVar();
  }

  void draw_status(float win_w, float win_h) {
    ImGui::SetNextWindowPos(ImVec2(0, win_h - kStatusHeight));
    ImGui::SetNextWindowSize(ImVec2(win_w, kStatusHeight));
    ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.075f, 0.08f, 0.09f, 1.0f));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(10, 5));
    ImGui::Begin("status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove);
    if (const Simulation* sim = session_.sim()) {
      const RunResult& r = status_result();
      const bool done = sim->done();
      const ImVec4 colour = !done ? ImVec4(0.45f, 0.72f, 1.0f, 1.0f)
                            : r.success() ? ImVec4(0.4f, 0.9f, 0.45f, 1.0f) : ImVec4(1.0f, 0.4f, 0.35f, 1.0f);
      ImGui::TextColored(colour, "%s", done ? to_string(r.status) : (playing_ ? "running" : "paused"));
      ImGui::SameLine();
      ImGui::Text("t %.3f s   success %s   contacts %zu   min clearance %.1f mm (%s / %s)   cross-track max %.1f mm",
                  sim->time(), done ? (r.success() ? "yes" : "no") : "-", r.contacts.size(),
                  1000.0 * (std::isfinite(r.min_clearance_m) ? r.min_clearance_m : 0.0), r.min_clearance_link.c_str(),
                  r.min_clearance_obstacle.c_str(), 1000.0 * r.cross_track_max_m);
      ImGui::SameLine();
      const std::string& msg = !session_.message().empty() ? session_.message() : message_;
      ImGui::TextColored(session_.error().empty() ? ImVec4(0.6f, 0.62f, 0.66f, 1.0f) : ImVec4(1.0f, 0.45f, 0.4f, 1.0f),
                         "  %s", (r.message.empty() || !done ? msg : r.message).c_str());
    } else {
      ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s",
                         session_.error().empty() ? "open a scenario" : session_.error().c_str());
    }
    ImGui::End();
    ImGui::PopStyleVar();
    ImGui::PopStyleColor();
  }

  // result() sorts the timing samples: while playing, refresh the text every
  // 10 frames; at once when paused, stepped by hand or replanned
  const RunResult& status_result() {
    const Simulation* sim = session_.sim();
    const bool stale = !cached_result_ || cached_generation_ != session_.generation() || cached_time_ != sim->time();
    if (stale && (!playing_ || frames_ - cached_frame_ >= 10 || sim->done() || cached_generation_ != session_.generation())) {
      cached_result_ = sim->result();
      cached_generation_ = session_.generation();
      cached_time_ = sim->time();
      cached_frame_ = frames_;
    }
    return *cached_result_;
  }

  // Labels in the 3D view: the clearance of the closest pair, handle names, hints.
  void draw_overlay(float scale, int win_h) {
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const Simulation* sim = session_.sim();
    const int fb_h = static_cast<int>(static_cast<float>(win_h) * scale);
    const ImVec2 corner(static_cast<float>(viewport_.x) / scale + 10.0f, 10.0f);
    dl->AddText(corner, rgba(0.62f, 0.65f, 0.7f),
                "left drag: orbit   right drag: pan   wheel: zoom   space: play/pause");
    if (!sim) return;
    const Clearance& cl = sim->clearance();
    if (view_.clearance && std::isfinite(cl.distance) && cl.link_index >= 0) {
      Eigen::Vector2f px;
      const Eigen::Vector3f mid = (0.5 * (cl.point_robot + cl.point_obstacle)).cast<float>();
      if (renderer_.project(mid, viewport_, fb_h, px)) {
        char text[96];
        std::snprintf(text, sizeof text, "%.1f mm  %s / %s", cl.distance * 1000.0, cl.link.c_str(), cl.obstacle.c_str());
        const ImVec2 p(px.x() / scale + 8.0f, px.y() / scale - 8.0f);
        const ImVec2 sz = ImGui::CalcTextSize(text);
        dl->AddRectFilled(ImVec2(p.x - 3, p.y - 1), ImVec2(p.x + sz.x + 3, p.y + sz.y + 1), rgba(0, 0, 0, 0.55f), 3.0f);
        dl->AddText(p, rgba(0.95f, 0.95f, 0.95f), text);
      }
    }
    const std::string label = drag_ ? drag_->name : hovered_;
    if (!label.empty()) {
      for (const Handle& h : Renderer::handles(session_)) {
        if (h.name != label) continue;
        Eigen::Vector2f px;
        const Eigen::Vector3f p = drag_ ? drag_->position : h.position;
        if (!renderer_.project(p, viewport_, fb_h, px)) continue;
        char text[128];
        std::snprintf(text, sizeof text, "%s  (%.3f, %.3f, %.3f)", label.c_str(), p.x(), p.y(), p.z());
        dl->AddText(ImVec2(px.x() / scale + 12.0f, px.y() / scale + 4.0f), rgba(1.0f, 0.9f, 0.4f), text);
      }
    }
    for (const Contact& c : sim->contacts()) {
      Eigen::Vector2f px;
      if (!renderer_.project(c.position.cast<float>(), viewport_, fb_h, px)) continue;
      char text[96];
      std::snprintf(text, sizeof text, "contact %s / %s", c.link.c_str(), c.obstacle.c_str());
      dl->AddText(ImVec2(px.x() / scale + 10.0f, px.y() / scale), rgba(1.0f, 0.35f, 0.3f), text);
    }
  }

  bool write_probe(int fb_w, int fb_h, std::string& error) const {
    std::ostringstream out;
    const Eigen::Matrix4f& m = renderer_.view_projection();
    out << "{\"width\": " << fb_w << ", \"height\": " << fb_h << ", \"viewport\": {\"x\": " << viewport_.x
        << ", \"y\": " << viewport_.y << ", \"width\": " << viewport_.width << ", \"height\": " << viewport_.height
        << "}, \"view_projection\": [";
    for (int i = 0; i < 16; ++i) out << (i ? ", " : "") << format_double(m.data()[i]);  // column-major
    out << "], \"q\": [";
    if (const Simulation* sim = session_.sim()) {
      const Eigen::VectorXd& q = sim->state().q;
      for (int i = 0; i < q.size(); ++i) out << (i ? ", " : "") << format_double(q[i]);
      out << "], \"t\": " << format_double(sim->time());
    } else {
      out << "], \"t\": 0";
    }
    out << "}\n";
    std::ofstream file(probe_path_);
    file << out.str();
    if (!file) {
      error = probe_path_ + ": cannot write";
      return false;
    }
    return true;
  }

  static constexpr double kMaxSpeed = 1e9;

  GLFWwindow* window_;
  GuiSession session_;
  Renderer renderer_;
  Camera camera_;
  ViewOptions view_;
  Viewport viewport_;
  std::optional<Handle> drag_;
  std::string hovered_;
  bool orbiting_ = false;
  bool playing_ = false, fixed_step_ = false, live_replan_ = true, edits_pending_ = false, replan_wanted_ = false;
  bool persist_recent_ = false;
  double speed_ = 1.0, tick_budget_ = 0.0;
  std::string open_path_, save_path_ = "scenario_edited.yaml", shot_path_ = "vsnet.png", probe_path_;
  std::string screenshot_pending_, message_;
  std::map<std::string, std::string> text_buffers_;
  std::vector<std::vector<float>> normalised_;
  std::optional<RunResult> cached_result_;
  int cached_generation_ = -1;
  double cached_time_ = -1.0;
  long long frames_ = 0, cached_frame_ = 0;
  Clock::time_point start_ = Clock::now(), last_frame_ = Clock::now(), last_replan_ = Clock::now();
};

struct CommandLine {
  int line = 0;
  std::vector<std::string> words;
};

std::vector<CommandLine> read_commands(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError(path + ": cannot read the command file");
  std::vector<CommandLine> out;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    auto words = split_command(line);
    if (!words.empty()) out.push_back({n, std::move(words)});
  }
  return out;
}

std::string default_scenario() {
  // the bundled assets: <assets>/robots/panda.urdf -> <assets>/scenarios/default.yaml
  const std::filesystem::path urdf = bundled_urdf_path();
  return (urdf.parent_path().parent_path() / "scenarios" / "default.yaml").string();
}

}  // namespace

int gui_command(int argc, char** argv) {
  const Args args = parse_args(argc, argv, 2,
                               {"frames", "screenshot", "commands", "speed", "size", "variant", "plugin-path", "probe", "samples"}, {});
  if (args.positional.size() > 1) throw UsageError("gui takes at most one scenario file");
  const long long frames = args.has("frames") ? parse_positive_int(args, "frames", 1) : 0;
  if (args.has("screenshot") && !frames && !args.has("commands"))
    throw UsageError("--screenshot needs --frames N (or use the screenshot command in --commands)");
  const double speed = args.has("speed") ? parse_positive_double(args, "speed", 1.0) : 1.0;
  int width = 1280, height = 800;
  if (args.has("size") && std::sscanf(args.get("size").c_str(), "%dx%d", &width, &height) != 2)
    throw UsageError("--size expects WxH, e.g. 1280x800, got \"" + args.get("size") + "\"");
  if (width < 640 || height < 480) throw UsageError("--size must be at least 640x480");
  const std::vector<CommandLine> commands = args.has("commands") ? read_commands(args.get("commands")) : std::vector<CommandLine>{};
  const bool batch = frames > 0 || args.has("commands");
  const std::string scenario = args.positional.empty() ? default_scenario() : args.positional[0];

  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) {
    std::fprintf(stderr, "error: cannot open a window (%s); without a display run it under xvfb-run -a vsnet gui ...\n",
                 g_glfw_error.c_str());
    return kExitUsage;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  // multisampling is cheap on a GPU and slow in software GL (Xvfb): off for batch runs
  const int samples = args.has("samples") ? std::atoi(args.get("samples").c_str()) : (batch ? 0 : 4);
  glfwWindowHint(GLFW_SAMPLES, std::clamp(samples, 0, 16));
  GLFWwindow* window = glfwCreateWindow(width, height, "vsnet", nullptr, nullptr);
  if (!window) {
    glfwWindowHint(GLFW_SAMPLES, 0);  // some software GL stacks have no multisampled visual
    window = glfwCreateWindow(width, height, "vsnet", nullptr, nullptr);
  }
  if (!window) {
    std::fprintf(stderr, "error: cannot create an OpenGL 3.3 core window (%s)\n", g_glfw_error.c_str());
    glfwTerminate();
    return kExitUsage;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(batch ? 0 : 1);
  glEnable(GL_MULTISAMPLE);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // a fixed layout: nothing to remember in the working directory
  apply_style(io);
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int code = kExitOk;
  {
    GuiApp app(window, PluginRegistry::default_search_path(args.all("plugin-path")));
    std::string error;
    if (!app.init(error)) {
      std::fprintf(stderr, "error: OpenGL 3.3 core set-up failed: %s\n", error.c_str());
      code = kExitFault;
    }
    app.set_persist_recent(!batch);
    app.set_fixed_step(batch);
    app.set_speed(speed);
    if (args.has("probe")) app.set_probe(args.get("probe"));
    app.load_recent();
    if (code == kExitOk && !app.open(scenario, args.get("variant"))) {
      std::fprintf(stderr, "error: %s\n", app.session().error().c_str());
      // interactive: show the window with the error and the path field
      if (batch) code = kExitUsage;
    }
    app.set_paths(scenario);

    // the command file, one line per frame so screenshots show its state
    const std::string command_file = args.get("commands");
    for (std::size_t i = 0; code == kExitOk && i < commands.size(); ++i) {
      const auto& words = commands[i].words;
      auto bad = [&](const std::string& what) {
        std::fprintf(stderr, "error: %s:%d: %s\n", command_file.c_str(), commands[i].line, what.c_str());
        code = kExitUsage;
      };
      const std::string& verb = words[0];
      if (verb == "screenshot") {
        if (words.size() != 2) { bad("expected screenshot FILE.png"); break; }
        app.request_screenshot(words[1]);
        if (!app.frame(error)) { bad(error); break; }
      } else if (verb == "frames") {
        const long long n = words.size() == 2 ? std::atoll(words[1].c_str()) : 0;
        if (n <= 0) { bad("expected frames N (N > 0)"); break; }
        app.set_playing(true);
        for (long long f = 0; f < n; ++f) app.frame(error);
        app.set_playing(false);
      } else if (verb == "speed") {
        const double s = words.size() == 2 ? std::atof(words[1].c_str()) : 0.0;
        if (!(s > 0)) { bad("expected speed X (X > 0, e.g. 0.1 or 10)"); break; }
        app.set_speed(s);
      } else if (verb == "play" || verb == "pause") {
        app.set_playing(verb == "play");
      } else if (verb == "show" || verb == "slice" || verb == "camera") {
        if (!(verb == "camera" ? app.camera_command(words, error) : app.view_command(words, error))) { bad(error); break; }
      } else if (!run_session_command(app.session(), words, error)) {
        bad(error);
        break;
      } else {
        app.frame(error);
      }
    }

    if (code == kExitOk && frames > 0) {
      app.set_playing(true);
      for (long long f = 0; f < frames; ++f) {
        if (f == frames - 1 && args.has("screenshot")) app.request_screenshot(args.get("screenshot"));
        if (!app.frame(error)) {
          std::fprintf(stderr, "error: %s\n", error.c_str());
          code = kExitUsage;
          break;
        }
      }
      if (code == kExitOk && args.has("screenshot")) std::fprintf(stderr, "wrote %s\n", args.get("screenshot").c_str());
      if (const Simulation* sim = app.session().sim())
        std::printf("%s t=%.3f s after %lld frames\n", sim->done() ? to_string(sim->result().status) : "running",
                    sim->time(), frames);
    } else if (code == kExitOk && !batch) {
      while (!glfwWindowShouldClose(window)) app.frame(error);
    }
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}

}  // namespace vsnet
