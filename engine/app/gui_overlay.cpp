// The GuiApp's read-only views: the status bar, the labels and rates over the
// 3D view, the help overlay and the --probe file.
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vsnet/app/gui_app.h"
#include "vsnet/runner/json_writer.h"

namespace vsnet {
namespace {

// The help overlay: (key, what it does) pairs.
const char* const kShortcuts[][2] = {
    {"space", "play / pause"},        {"right or .", "one tick (shift: 100)"},
    {"r", "reset"},                   {"p", "replan"},
    {"c", "camera reset"},            {"l", "message log"},
    {"ctrl+z, ctrl+y", "undo, redo"}, {"ctrl+s", "save"},
    {"ctrl+q", "quit"},               {"h or F1", "this help"},
    {"left drag", "orbit"},           {"right drag", "pan"},
    {"wheel", "zoom"},                {"drag a handle", "move goal / obstacle (shift: height)"},
    {"number field", "click, type, Enter"}, {"Esc", "close help and log"}};

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    if (static_cast<unsigned char>(ch) < 0x20) continue;
    out += ch;
  }
  return out + "\"";
}

std::string millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", 1000.0 * metres);
  return text;
}

}  // namespace

std::string view_clearance_label(const Clearance& now) {
  if (!std::isfinite(now.distance) || now.link_index < 0) return "";
  return "clearance now " + millimetres(now.distance) + "  " + now.link + " / " + now.obstacle;
}

std::string status_clearance_text(const GuiSession& session) {
  const Simulation* sim = session.sim();
  if (!sim) return "";
  const Clearance& now = sim->clearance();
  const PlotHistory& hist = session.history();
  if (sim->obstacles().empty()) return "clearance: no obstacles";
  std::string text = std::isfinite(now.distance) && now.link_index >= 0
                         ? "clearance now " + millimetres(now.distance)
                         : std::string("clearance now: none in range");
  if (std::isfinite(hist.min_clearance_m))
    text += ", min so far " + millimetres(hist.min_clearance_m) + " (" + hist.min_clearance_link + " / " +
            hist.min_clearance_obstacle + ")";
  return text;
}

void GuiApp::draw_status() {
  const float w = static_cast<float>(win_w_), h = static_cast<float>(win_h_);
  ImGui::SetNextWindowPos(ImVec2(0, h - kStatusHeight));
  ImGui::SetNextWindowSize(ImVec2(w, kStatusHeight));
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.075f, 0.08f, 0.09f, 1.0f));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(10, 5));
  ImGui::Begin("status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove);
  if (const Simulation* sim = session_.sim()) {
    const bool done = sim->done();
    // the result is final once done; until then everything shown comes from the state and the history
    if (done && status_revision_ != session_.revision()) status_result_ = sim->result(), status_revision_ = session_.revision();
    const bool success = done && status_result_->success();
    const ImVec4 colour = !done ? ImVec4(0.45f, 0.72f, 1.0f, 1.0f)
                          : success ? ImVec4(0.4f, 0.9f, 0.45f, 1.0f) : ImVec4(1.0f, 0.4f, 0.35f, 1.0f);
    ImGui::TextColored(colour, "%s", done ? to_string(status_result_->status) : (playing_ ? "running" : "paused"));
    ImGui::SameLine();
    const PlotHistory& hist = session_.history();
    // the clearance of this tick and the least of every tick so far, each named
    ImGui::Text("t %.3f s   contacts %zu   %s   cross-track max %.1f mm", session_.time(),
                done ? status_result_->contacts.size() : sim->contacts().size(),
                status_clearance_text(session_).c_str(), 1000.0 * hist.cross_track_max_m);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("clearance now: the closest link-obstacle pair of this tick (drawn in the view)\n"
                        "min so far: the least clearance of every tick since the reset");
  } else {
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "open a scenario");
  }
  ImGui::SameLine();
  // the last message; the whole text (and every earlier one) in the log
  const bool error = !session_.log().empty() && session_.log().back().error;
  const float room = ImGui::GetContentRegionAvail().x - 80.0f;
  ImGui::PushStyleColor(ImGuiCol_Text, error ? ImVec4(1.0f, 0.45f, 0.4f, 1.0f) : ImVec4(0.6f, 0.62f, 0.66f, 1.0f));
  ImGui::PushClipRect(ImGui::GetCursorScreenPos(), ImVec2(ImGui::GetCursorScreenPos().x + room, h), true);
  ImGui::TextUnformatted(session_.message().c_str());
  ImGui::PopClipRect();
  ImGui::PopStyleColor();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s\n(click: message log)", session_.message().c_str());
  if (ImGui::IsItemClicked()) panel_.show_log = !panel_.show_log;
  ImGui::SameLine(w - 76.0f);
  if (ImGui::SmallButton(panel_.show_log ? "hide log" : "log")) panel_.show_log = !panel_.show_log;
  probe_.note("status.log");
  ImGui::End();
  ImGui::PopStyleVar();
  ImGui::PopStyleColor();
}

void GuiApp::draw_rates() const {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  char text[128];
  if (playing_) std::snprintf(text, sizeof text, "sim t %.2f s   RTF %.2f   %.0f fps", session_.time(), rtf_, fps_);
  else std::snprintf(text, sizeof text, "sim t %.2f s   paused", session_.time());
  const ImVec2 size = ImGui::CalcTextSize(text);
  const ImVec2 at(static_cast<float>(win_w_) - size.x - 12.0f, 10.0f);
  dl->AddRectFilled(ImVec2(at.x - 4, at.y - 2), ImVec2(at.x + size.x + 4, at.y + size.y + 2), rgba(0, 0, 0, 0.45f), 3.0f);
  dl->AddText(at, rgba(0.75f, 0.85f, 0.95f), text);
}

// Labels in the 3D view: the clearance of the closest pair, handle names, contacts, hints.
void GuiApp::draw_overlay() {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImVec2 corner(static_cast<float>(viewport_.x) / scale_ + 10.0f, 10.0f);
  dl->AddText(corner, rgba(0.62f, 0.65f, 0.7f), "space: play/pause   r: reset   p: replan   h: all shortcuts");
  draw_rates();
  const Simulation* sim = session_.sim();
  if (!sim) return;
  auto label = [&](const Eigen::Vector3f& world, float dx, float dy, ImU32 colour, const char* text, bool box) {
    Eigen::Vector2f px;
    if (!renderer_.project(world, viewport_, fb_h_, px)) return;
    const ImVec2 p(px.x() / scale_ + dx, px.y() / scale_ + dy);
    const ImVec2 sz = ImGui::CalcTextSize(text);
    if (box) dl->AddRectFilled(ImVec2(p.x - 3, p.y - 1), ImVec2(p.x + sz.x + 3, p.y + sz.y + 1), rgba(0, 0, 0, 0.55f), 3.0f);
    dl->AddText(p, colour, text);
  };
  char text[160];
  const Clearance& cl = sim->clearance();
  if (view_.clearance && std::isfinite(cl.distance) && cl.link_index >= 0)
    label((0.5 * (cl.point_robot + cl.point_obstacle)).cast<float>(), 8.0f, -8.0f, rgba(0.95f, 0.95f, 0.95f),
          view_clearance_label(cl).c_str(), true);
  // each obstacle's name in its colour, on top of it where it is now
  if (view_.obstacles)
    for (const ObstacleMark& m : renderer_.marks(session_)) {
      if (m.box.isEmpty()) continue;
      const Eigen::Vector3f top(m.box.center().x(), m.box.center().y(), m.box.max().z());
      label(top, -4.0f, -18.0f, rgba(m.colour.x(), m.colour.y(), m.colour.z()), m.name.c_str(), false);
    }
  if (view_.heat_map && sim->field() && !sim->field()->empty()) draw_slice_scale();
  const bool ring = drag_ ? drag_->turning : hovered_.find("@ring") != std::string::npos;
  const std::string name = drag_ ? drag_->name : hovered_.substr(0, hovered_.find("@ring"));
  for (const Handle& h : Renderer::handles(session_)) {
    if (name.empty() || h.name != name) continue;
    const Handle& shown = drag_ ? *drag_ : h;
    const Eigen::Vector3f& p = shown.position;
    if (ring) std::snprintf(text, sizeof text, "%s  yaw %.1f deg", name.c_str(), shown.rpy.z() * 57.29578f);
    else std::snprintf(text, sizeof text, "%s  (%.3f, %.3f, %.3f)", name.c_str(), p.x(), p.y(), p.z());
    label(p, 12.0f, 4.0f, rgba(1.0f, 0.9f, 0.4f), text, false);
  }
  for (const Contact& c : sim->contacts()) {
    std::snprintf(text, sizeof text, "contact %s / %s", c.link.c_str(), c.obstacle.c_str());
    label(c.position.cast<float>(), 10.0f, 0.0f, rgba(1.0f, 0.35f, 0.3f), text, false);
  }
}

// The distance slice's colour scale: the heat colours from an obstacle (0)
// to view_.heat_max and beyond, in the view's bottom right corner.
void GuiApp::draw_slice_scale() {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const float right = static_cast<float>(win_w_) - 16.0f;
  const float bottom = static_cast<float>(win_h_) - kStatusHeight - kPlotsHeight - 14.0f;
  char text[96];
  std::snprintf(text, sizeof text, "distance to the nearest obstacle, z = %.2f m", double(view_.heat_z));
  const float w = std::max(220.0f, ImGui::CalcTextSize(text).x), h = 12.0f, x0 = right - w, y0 = bottom - h - 16.0f;
  dl->AddRectFilled(ImVec2(x0 - 8, y0 - 22), ImVec2(right + 8, bottom + 4), rgba(0, 0, 0, 0.55f), 3.0f);
  dl->AddText(ImVec2(x0, y0 - 19), rgba(0.85f, 0.87f, 0.9f), text);
  constexpr int kSteps = 44;
  for (int i = 0; i < kSteps; ++i) {
    const Eigen::Vector3f c = heat_colour(static_cast<float>(i) / (kSteps - 1));
    const float a = x0 + w * static_cast<float>(i) / kSteps, b = x0 + w * static_cast<float>(i + 1) / kSteps;
    dl->AddRectFilled(ImVec2(a, y0), ImVec2(b, y0 + h), rgba(c.x(), c.y(), c.z()));
  }
  for (int i = 0; i <= 2; ++i) {
    const float x = x0 + w * static_cast<float>(i) / 2.0f;
    std::snprintf(text, sizeof text, i == 2 ? ">= %.0f mm" : "%.0f mm", 1000.0 * view_.heat_max * i / 2.0);
    const float tw = ImGui::CalcTextSize(text).x;
    dl->AddLine(ImVec2(x, y0 + h), ImVec2(x, y0 + h + 3), rgba(0.85f, 0.87f, 0.9f));
    dl->AddText(ImVec2(std::clamp(x - 0.5f * tw, x0 - 6.0f, right + 6.0f - tw), y0 + h + 2), rgba(0.75f, 0.77f, 0.8f), text);
  }
  probe_.note_rect("view.slice_scale", ImVec2(x0, y0), ImVec2(right, y0 + h));
}

void GuiApp::draw_help() const {
  if (!help_) return;
  ImGui::SetNextWindowPos(ImVec2(kPanelWidth + 20.0f, 36.0f), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.92f);
  ImGui::Begin("Shortcuts (h to close)", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
  if (ImGui::BeginTable("keys", 4, ImGuiTableFlags_SizingFixedFit)) {
    for (const auto& [key, what] : kShortcuts) {
      ImGui::TableNextColumn();
      ImGui::TextColored(ImVec4(0.55f, 0.78f, 1.0f, 1.0f), "%s", key);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(what);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

// The camera, the robot's q, the widgets' and handles' window rectangles and
// the session's state, so tests find the robot in the image and the widgets
// on the screen from the GUI's own layout. Written whole, then renamed: a
// reader never sees half a file.
bool GuiApp::write_probe(std::string& error) const {
  std::ostringstream out;
  const Eigen::Matrix4f& m = renderer_.view_projection();
  int wx = 0, wy = 0;
  glfwGetWindowPos(window_, &wx, &wy);
  out << "{\"width\": " << fb_w_ << ", \"height\": " << fb_h_ << ", \"window\": {\"x\": " << wx << ", \"y\": " << wy
      << "}, \"viewport\": {\"x\": " << viewport_.x << ", \"y\": " << viewport_.y << ", \"width\": " << viewport_.width
      << ", \"height\": " << viewport_.height << "}, \"view_projection\": [";
  for (int i = 0; i < 16; ++i) out << (i ? ", " : "") << format_double(m.data()[i]);  // column-major
  out << "], \"q\": [";
  const Simulation* sim = session_.sim();
  if (sim)
    for (int i = 0; i < sim->state().q.size(); ++i) out << (i ? ", " : "") << format_double(sim->state().q[i]);
  out << "], \"t\": " << format_double(session_.time()) << ", \"frames\": " << frames_
      << ", \"playing\": " << (playing_ ? "true" : "false") << ", \"generation\": " << session_.generation()
      << ", \"unsaved\": " << (session_.unsaved() ? "true" : "false")
      << ", \"confirm_open\": " << (confirm_open_ ? "true" : "false") << ", \"log_size\": " << session_.log().size()
      << ", \"message\": " << json_string(session_.message()) << ", \"path\": " << json_string(session_.path())
      << ", \"open_path\": " << json_string(panel_.open_path) << ", \"save_path\": " << json_string(panel_.save_path)
      << ", \"shot_path\": " << json_string(panel_.shot_path);
  if (sim) {
    const auto& g = session_.edited().tasks[session_.current_task()].goal.xyz;
    const auto& r = session_.edited().tasks[session_.current_task()].goal.rpy;
    out << ", \"goal\": [" << format_double(g[0]) << ", " << format_double(g[1]) << ", " << format_double(g[2]) << "]";
    out << ", \"goal_rpy\": [" << format_double(r[0]) << ", " << format_double(r[1]) << ", " << format_double(r[2]) << "]";
    // what the panel, the status bar and the view say, as drawn
    out << ", \"task_label\": " << json_string(task_progress(session_))
        << ", \"status_clearance\": " << json_string(status_clearance_text(session_))
        << ", \"view_clearance\": " << json_string(view_clearance_label(sim->clearance()));
    // the default camera's scene and every obstacle where it is now, with its colour
    const Eigen::AlignedBox3f scene = Renderer::scene_box(session_);
    auto box_json = [&](const Eigen::AlignedBox3f& b) {
      std::ostringstream j;
      j << "{\"min\": [" << format_double(b.min().x()) << ", " << format_double(b.min().y()) << ", "
        << format_double(b.min().z()) << "], \"max\": [" << format_double(b.max().x()) << ", "
        << format_double(b.max().y()) << ", " << format_double(b.max().z()) << "]}";
      return j.str();
    };
    if (!scene.isEmpty()) out << ", \"scene\": " << box_json(scene);
    out << ", \"camera\": {\"yaw\": " << format_double(camera_.yaw) << ", \"pitch\": " << format_double(camera_.pitch)
        << ", \"distance\": " << format_double(camera_.distance) << ", \"eye\": [" << format_double(camera_.eye().x())
        << ", " << format_double(camera_.eye().y()) << ", " << format_double(camera_.eye().z()) << "]}";
    out << ", \"obstacles\": {";
    bool first_mark = true;
    for (const ObstacleMark& m : Renderer::obstacle_marks(session_)) {
      out << (first_mark ? "" : ", ") << json_string(m.name) << ": {\"colour\": [" << format_double(m.colour.x()) << ", "
          << format_double(m.colour.y()) << ", " << format_double(m.colour.z()) << "], \"box\": " << box_json(m.box)
          << ", \"moving\": " << (m.moving ? "true" : "false") << "}";
      first_mark = false;
    }
    out << "}";
  }
  out << ", \"widgets\": {";
  bool first = true;
  for (const auto& [name, r] : probe_.rects()) {
    out << (first ? "" : ", ") << json_string(name) << ": {\"x\": " << r.x << ", \"y\": " << r.y << ", \"w\": " << r.w
        << ", \"h\": " << r.h << "}";
    first = false;
  }
  // each handle's centre and its ring's points at 0 and 90 degrees about z
  out << "}, \"handles\": {";
  first = true;
  for (const Handle& h : Renderer::handles(session_)) {
    Eigen::Vector2f c, r0, r90;
    const Eigen::Vector3f x = h.position + kRingRadius * Eigen::Vector3f::UnitX();
    const Eigen::Vector3f y = h.position + kRingRadius * Eigen::Vector3f::UnitY();
    if (!renderer_.project(h.position, viewport_, fb_h_, c) || !renderer_.project(x, viewport_, fb_h_, r0) ||
        !renderer_.project(y, viewport_, fb_h_, r90))
      continue;
    c /= scale_, r0 /= scale_, r90 /= scale_;
    out << (first ? "" : ", ") << json_string(h.name) << ": {\"x\": " << c.x() << ", \"y\": " << c.y()
        << ", \"ring0\": [" << r0.x() << ", " << r0.y() << "], \"ring90\": [" << r90.x() << ", " << r90.y() << "]}";
    first = false;
  }
  out << "}}\n";
  const std::string tmp = options_.probe_path + ".tmp";
  {
    std::ofstream file(tmp);
    file << out.str();
    if (!file) return error = options_.probe_path + ": cannot write", false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, options_.probe_path, ec);
  if (ec) return error = options_.probe_path + ": " + ec.message(), false;
  return true;
}

}  // namespace vsnet
