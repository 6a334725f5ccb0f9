#include "vsnet/app/gui_panel.h"

#include <imgui_stdlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "vsnet/app/gui_session.h"
#include "vsnet/runner/json_writer.h"
#include "vsnet/runner/setup.h"

namespace vsnet {

std::string task_progress(const GuiSession& session) {
  const Simulation* sim = session.sim();
  if (!sim) return "";
  // the run's own tasks: a replan after a reached task runs the rest (or the
  // last one again), counted from first_task() of the edited scenario's list
  const std::size_t tasks = session.edited().tasks.size();
  const std::size_t run_tasks = sim->scenario().tasks.size();
  // task_index() is past the last task once every one is reached
  const std::size_t in_run = std::min(sim->task_index(), run_tasks == 0 ? 0 : run_tasks - 1);
  const std::size_t task = std::min(session.first_task() + in_run + 1, tasks);
  std::string text = "task " + std::to_string(task) + "/" + std::to_string(tasks);
  if (sim->done()) text += std::string(" ") + to_string(sim->result().status);
  return text;
}

void WidgetProbe::note(const std::string& name) { note_rect(name, ImGui::GetItemRectMin(), ImGui::GetItemRectMax()); }

void WidgetProbe::note_rect(const std::string& name, const ImVec2& a, const ImVec2& b) {
  rects_[name] = {a.x, a.y, b.x - a.x, b.y - a.y};
}

namespace {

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

std::string list_text(const std::vector<double>& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + format_double(values[i]);
  return s + "]";
}

std::vector<std::string> split_choices(const char* choices) {
  std::vector<std::string> out;
  std::stringstream ss(choices ? choices : "");
  for (std::string c; std::getline(ss, c, '|');) out.push_back(c);
  return out;
}

// Everything a section needs.
struct Ctx {
  const GuiSession& session;
  const PanelStatus& status;
  PanelState& state;
  ViewOptions& view;
  CommandQueue& commands;
  WidgetProbe& probe;
};

// Number fields typed after one click. While a field is being typed its value
// lives in the panel's buffer (the session's copy is redrawn every frame);
// it is committed as `set KEY VALUE` when the field is left or Enter pressed.
void number_fields(Ctx& c, const char* label, const std::string& key, std::vector<double> shown,
                   const char* format, bool integer = false) {
  auto& buffers = c.state.text_buffers;
  const std::string buffer_key = "#num " + key;
  if (auto it = buffers.find(buffer_key); it != buffers.end()) {
    std::istringstream in(it->second);
    for (double& v : shown) in >> v;
  }
  ImGui::InputScalarN(label, ImGuiDataType_Double, shown.data(), static_cast<int>(shown.size()), nullptr, nullptr,
                      format);
  c.probe.note("field." + key);
  if (integer)
    for (double& v : shown) v = std::round(v);
  std::ostringstream text;
  text.precision(17);
  for (double v : shown) text << v << ' ';
  if (ImGui::IsItemActive()) buffers[buffer_key] = text.str();
  if (ImGui::IsItemDeactivatedAfterEdit()) {
    buffers.erase(buffer_key);
    c.commands.push({"set", key, shown.size() == 1 ? format_double(shown[0]) : list_text(shown)});
  } else if (!ImGui::IsItemActive()) {
    buffers.erase(buffer_key);
  }
}

void draw_header(Ctx& c) {
  ImGui::TextColored(ImVec4(0.55f, 0.78f, 1.0f, 1.0f), "vsnet");
  ImGui::SameLine();
  ImGui::TextDisabled("virtual security net simulator %s", VSNET_VERSION);
  if (const Simulation* sim = c.session.sim()) {
    ImGui::Text("%s%s", sim->scenario().name.c_str(), c.session.unsaved() ? " *" : "");
    if (ImGui::IsItemHovered() && c.session.unsaved()) ImGui::SetTooltip("edited since it was opened or saved");
    ImGui::SameLine();
    ImGui::TextDisabled("variant %s", c.session.edited().variant.c_str());
  }
  ImGui::Separator();
}

// A path field ("##<name>", probed as file.<name>_path) and a button after it
// (probed as file.<button lower-cased>) that queues {command, path}. The
// button is the last item, for a tooltip on it.
void path_and_button(Ctx& c, const std::string& name, std::string& path, const char* button,
                     const char* command) {
  ImGui::SetNextItemWidth(-70);
  ImGui::InputText(("##" + name).c_str(), &path);
  c.probe.note("file." + name + "_path");
  ImGui::SameLine();
  if (ImGui::Button(button, ImVec2(-1, 0))) c.commands.push({command, path});
  std::string probe_name = button;
  for (char& ch : probe_name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  c.probe.note("file." + probe_name);
}

void draw_file_section(Ctx& c) {
  if (!ImGui::CollapsingHeader("Scenario", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::SetNextItemWidth(-70);
  const bool enter = ImGui::InputText("##open", &c.state.open_path, ImGuiInputTextFlags_EnterReturnsTrue);
  c.probe.note("file.open_path");
  ImGui::SameLine();
  if (ImGui::Button("Open", ImVec2(-1, 0)) || enter) c.commands.push({"open", c.state.open_path});
  c.probe.note("file.open");
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##recent", "recent files")) {
    for (const auto& r : c.session.recent())
      if (ImGui::Selectable(r.c_str())) c.commands.push({"open", r});
    ImGui::EndCombo();
  }
  c.probe.note("file.recent");
  const std::string current = c.session.edited().variant;
  ImGui::SetNextItemWidth(-70);
  if (ImGui::BeginCombo("variant", current.c_str())) {
    std::vector<std::string> names{"base"};
    names.insert(names.end(), c.session.variant_names().begin(), c.session.variant_names().end());
    for (const auto& v : names)
      if (ImGui::Selectable(v.c_str(), v == current) && v != current) c.commands.push({"variant", v});
    ImGui::EndCombo();
  }
  c.probe.note("file.variant");
  path_and_button(c, "save", c.state.save_path, "Save", "save");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("writes the scenario of the current run (with its start pose):\n"
                      "vsnet run on it reproduces this run   (ctrl+s)");
  path_and_button(c, "shot", c.state.shot_path, "PNG", "screenshot");
}

void draw_speed(Ctx& c) {
  // a log slider 0.1x .. 100x; the checkbox: as fast as possible
  const double speed = c.status.speed;
  float log_speed = static_cast<float>(std::log10(std::min(speed, 100.0)));
  const bool max = speed >= kMaxSpeed;
  char label[32];
  std::snprintf(label, sizeof label, max ? "max" : "%.2gx", speed);
  ImGui::SetNextItemWidth(-70);
  if (ImGui::SliderFloat("##speed", &log_speed, -1.0f, 2.0f, label))
    c.commands.push({"speed", format_double(std::pow(10.0, double(log_speed)))});
  c.probe.note("run.speed");
  ImGui::SameLine();
  bool max_box = max;
  if (ImGui::Checkbox("max", &max_box)) c.commands.push({"speed", max_box ? format_double(kMaxSpeed) : "1"});
  c.probe.note("run.max");
}

void draw_run_section(Ctx& c) {
  if (!ImGui::CollapsingHeader("Run", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const float w = (ImGui::GetContentRegionAvail().x - 4 * ImGui::GetStyle().ItemSpacing.x) / 5.0f;
  if (ImGui::Button(c.status.playing ? "Pause" : "Play", ImVec2(w, 0))) c.commands.push({"toggle"});
  c.probe.note("run.play");
  ImGui::SameLine();
  if (ImGui::Button("Step", ImVec2(w, 0))) c.commands.push({"step", "1"});
  c.probe.note("run.step");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("one control tick   (.)");
  ImGui::SameLine();
  if (ImGui::Button("+100", ImVec2(w, 0))) c.commands.push({"step", "100"});
  c.probe.note("run.step100");
  ImGui::SameLine();
  if (ImGui::Button("Reset", ImVec2(w, 0))) c.commands.push({"reset"});
  c.probe.note("run.reset");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("restart the edited scenario from its initial_q   (r)");
  ImGui::SameLine();
  if (c.status.edits_pending) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.62f, 0.42f, 0.12f, 1.0f));
  if (ImGui::Button("Replan", ImVec2(w, 0))) c.commands.push({"replan"});
  c.probe.note("run.replan");
  if (c.status.edits_pending) ImGui::PopStyleColor();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("rebuild map, distance field and path with the edited scenario and run on\n"
                      "from the current pose (refused when that pose is in collision)   (p)");
  draw_speed(c);
  ImGui::Checkbox("live replan on edits", &c.state.live_replan);
  c.probe.note("run.live_replan");
  if (const Simulation* sim = c.session.sim()) {
    ImGui::TextDisabled("t = %.3f s   %s   path %zu waypoints", c.session.time(), task_progress(c.session).c_str(),
                        sim->path().waypoints.size());
    c.probe.note("run.task");
  }
}

std::optional<std::string> string_param(Ctx& c, const ParamSpec& p, const std::string& key, const std::string& text) {
  const auto choices = split_choices(p.choices);
  if (!choices.empty()) {
    std::optional<std::string> changed;
    if (ImGui::BeginCombo("##v", text.c_str())) {
      for (const auto& choice : choices)
        if (ImGui::Selectable(choice.c_str(), choice == text) && choice != text) changed = choice;
      ImGui::EndCombo();
    }
    c.probe.note("field." + key);
    return changed;
  }
  std::string& buffer = c.state.text_buffers[key];
  if (buffer.empty()) buffer = text;
  ImGui::InputText("##v", &buffer);
  c.probe.note("field." + key);
  if (ImGui::IsItemDeactivatedAfterEdit()) {
    const std::string value = buffer;
    buffer.clear();
    return value;
  }
  if (!ImGui::IsItemActive()) buffer.clear();
  return std::nullopt;
}

// The value column of one parameter; queues `set` when it is changed.
void draw_param_value(Ctx& c, const ParamSpec& p, const std::string& key, const std::string& text) {
  switch (p.type) {
    case ParamType::Number:
    case ParamType::Integer: {
      double v = 0.0;
      std::istringstream(text) >> v;
      number_fields(c, "##v", key, {v}, p.type == ParamType::Integer ? "%.0f" : "%.6g", p.type == ParamType::Integer);
      return;
    }
    case ParamType::Bool: {
      bool v = text == "true";
      if (ImGui::Checkbox("##v", &v)) c.commands.push({"set", key, v ? "true" : "false"});
      c.probe.note("field." + key);
      return;
    }
    case ParamType::String:
    case ParamType::Vector:
      if (auto changed = string_param(c, p, key, text)) c.commands.push({"set", key, *changed});
      return;
  }
}

void draw_params(Ctx& c, Stage stage, const PluginInfo& info) {
  const PluginConfig& config = c.session.edited().pipeline[stage];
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
    draw_param_value(c, p, key, text);
    ImGui::PopID();
    ImGui::TableSetColumnIndex(2);
    ImGui::TextDisabled("%s", p.unit);
  }
  ImGui::EndTable();
}

void draw_pipeline_section(Ctx& c) {
  if (!ImGui::CollapsingHeader("Pipeline", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const PluginRegistry& registry = c.session.registry();
  for (Stage stage : kStages) {
    ImGui::PushID(static_cast<int>(stage));
    const std::string current = c.session.edited().pipeline[stage].plugin;
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(to_string(stage));
    ImGui::SameLine(95);
    ImGui::SetNextItemWidth(-1);
    if (ImGui::BeginCombo("##plugin", current.c_str())) {
      for (const LoadedPlugin* p : registry.of_kind(to_kind(stage))) {
        if (ImGui::Selectable(p->info->name, current == p->info->name) && current != p->info->name)
          c.commands.push({"plugin", to_string(stage), p->info->name});
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s %s\n%s", p->info->name, p->info->version, p->info->description);
      }
      ImGui::EndCombo();
    }
    c.probe.note(std::string("plugin.") + to_string(stage));
    if (const LoadedPlugin* p = registry.lookup(to_kind(stage), current)) {
      if (ImGui::TreeNode("parameters")) {
        draw_params(c, stage, *p->info);
        ImGui::TreePop();
      }
    }
    ImGui::PopID();
  }
}

void vec3_field(Ctx& c, const char* label, const std::string& key, const Vec3& v) {
  ImGui::SetNextItemWidth(-60);
  number_fields(c, label, key, {v[0], v[1], v[2]}, "%.3f");
}

void draw_obstacle(Ctx& c, std::size_t i, const ObstacleConfig& o) {
  const std::string key = "world.obstacles." + std::to_string(i);
  if (o.kind != ObstacleConfig::Kind::Octomap) {
    vec3_field(c, "xyz m", key + ".pose.xyz", o.pose.xyz);
    vec3_field(c, "rpy rad", key + ".pose.rpy", o.pose.rpy);
  }
  ImGui::SetNextItemWidth(-60);
  switch (o.kind) {
    case ObstacleConfig::Kind::Box: vec3_field(c, "size m", key + ".box", o.size); break;
    case ObstacleConfig::Kind::Sphere: number_fields(c, "radius m", key + ".sphere", {o.radius}, "%.3f"); break;
    case ObstacleConfig::Kind::Cylinder:
      number_fields(c, "radius m", key + ".cylinder.radius", {o.radius}, "%.3f");
      ImGui::SetNextItemWidth(-60);
      number_fields(c, "length m", key + ".cylinder.length", {o.length}, "%.3f");
      break;
    case ObstacleConfig::Kind::Capsule:
      number_fields(c, "radius m", key + ".capsule.radius", {o.radius}, "%.3f");
      ImGui::SetNextItemWidth(-60);
      number_fields(c, "length m", key + ".capsule.length", {o.length}, "%.3f");
      break;
    case ObstacleConfig::Kind::Octomap: ImGui::TextDisabled("octomap %s", o.octomap.c_str()); break;
  }
  if (o.moves())
    ImGui::TextDisabled("moves: %zu keyframes to t = %.2f s (the pose above is at t = 0)",
                        o.motion.keyframes.size(), o.motion.keyframes.back().t);
}

void draw_world_section(Ctx& c) {
  if (!ImGui::CollapsingHeader("Goal and obstacles", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const Scenario& s = c.session.edited();
  for (std::size_t t = 0; t < s.tasks.size(); ++t) {
    ImGui::PushID(static_cast<int>(t));
    const TaskConfig& task = s.tasks[t];
    const std::string key = "tasks." + std::to_string(t);
    ImGui::TextDisabled(s.tasks.size() > 1 ? "task %zu goal (tool pose)" : "goal (tool pose)", t + 1);
    vec3_field(c, "xyz m", key + ".goal.xyz", task.goal.xyz);
    vec3_field(c, "rpy rad", key + ".goal.rpy", task.goal.rpy);
    ImGui::SetNextItemWidth(-60);
    number_fields(c, "approach m", key + ".approach.distance", {task.approach.distance}, "%.3f");
    ImGui::PopID();
  }
  for (std::size_t i = 0; i < s.world.obstacles.size(); ++i) {
    ImGui::PushID(static_cast<int>(100 + i));
    // its colour in the view, so a name finds its obstacle
    const Eigen::Vector3f colour = obstacle_colour(i);
    ImGui::ColorButton("##colour", ImVec4(colour.x(), colour.y(), colour.z(), 1.0f),
                       ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoDragDrop, ImVec2(12, 12));
    c.probe.note("colour." + s.world.obstacles[i].name);
    ImGui::SameLine();
    if (ImGui::TreeNode(s.world.obstacles[i].name.c_str())) {
      draw_obstacle(c, i, s.world.obstacles[i]);
      ImGui::TreePop();
    }
    c.probe.note("tree." + s.world.obstacles[i].name);
    ImGui::PopID();
  }
  ImGui::TextDisabled("click a field to type, or drag a handle (shift: height)");
}

void draw_view_section(Ctx& c) {
  if (!ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ViewOptions& v = c.view;
  if (ImGui::BeginTable("toggles", 3)) {
    auto toggle = [&](const char* label, bool* value) {
      ImGui::TableNextColumn();
      ImGui::Checkbox(label, value);
      c.probe.note(std::string("view.") + label);
    };
    toggle("grid", &v.grid), toggle("obstacles", &v.obstacles), toggle("voxels", &v.voxels);
    toggle("waypoints", &v.waypoints), toggle("spline", &v.curve), toggle("trace", &v.trace);
    toggle("frames", &v.frames), toggle("clearance", &v.clearance), toggle("handles", &v.handles);
    ImGui::EndTable();
  }
  ImGui::Checkbox("distance slice", &v.heat_map);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  float lo = 0.0f, hi = 1.3f;
  if (const Simulation* sim = c.session.sim()) {
    lo = static_cast<float>(sim->scenario().map.bounds.min[2]);
    hi = static_cast<float>(sim->scenario().map.bounds.max[2]);
  }
  ImGui::SliderFloat("##heat", &v.heat_z, lo, hi, "z = %.2f m");
  ImGui::SetNextItemWidth(-1);
  ImGui::SliderFloat("##heatmax", &v.heat_max, 0.05f, 1.0f, "colour scale %.2f m");
  if (ImGui::Button("Reset camera")) c.commands.push({"camera", "reset"});
  c.probe.note("view.reset_camera");
}

void draw_confirm(Ctx& c) {
  if (c.status.confirm_open && !ImGui::IsPopupOpen("Unsaved changes")) ImGui::OpenPopup("Unsaved changes");
  if (!ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::Text("The scenario has edits that are not saved.\nSave them to %s before %s?",
              c.state.save_path.c_str(), c.status.confirm_what.c_str());
  auto choice = [&](const char* label, const char* name, PanelState::Confirm value) {
    if (ImGui::Button(label, ImVec2(120, 0))) {
      c.state.confirm = value;
      ImGui::CloseCurrentPopup();
    }
    c.probe.note(name);
  };
  choice("Save", "confirm.save", PanelState::Confirm::Save);
  ImGui::SameLine();
  choice("Discard", "confirm.discard", PanelState::Confirm::Discard);
  ImGui::SameLine();
  choice("Cancel", "confirm.cancel", PanelState::Confirm::Cancel);
  if (!c.status.confirm_open) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

}  // namespace

void draw_panel(const GuiSession& session, const PanelStatus& status, PanelState& state, ViewOptions& view,
                CommandQueue& commands, WidgetProbe& probe, float window_height, float bottom) {
  Ctx c{session, status, state, view, commands, probe};
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth, window_height - bottom));
  ImGui::Begin("vsnet", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoBringToFrontOnFocus);
  draw_header(c);
  draw_file_section(c);
  draw_run_section(c);
  draw_pipeline_section(c);
  draw_world_section(c);
  draw_view_section(c);
  draw_confirm(c);
  ImGui::End();
}

void draw_log(const GuiSession& session, PanelState& state, WidgetProbe& probe, float x, float y, float w, float h) {
  if (!state.show_log) return;
  const auto& log = session.log();
  ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.92f);
  char title[64];
  std::snprintf(title, sizeof title, "Messages (%zu)###messages", log.size());
  ImGui::Begin(title, &state.show_log, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  for (const LogEntry& e : log) {
    ImGui::TextDisabled("%8.3f s", e.t);
    ImGui::SameLine();
    ImGui::PushStyleColor(ImGuiCol_Text, e.error ? ImVec4(1.0f, 0.5f, 0.45f, 1.0f) : ImVec4(0.8f, 0.82f, 0.86f, 1.0f));
    ImGui::TextWrapped("%s", e.text.c_str());
    ImGui::PopStyleColor();
  }
  // follow new messages
  if (log.size() != state.log_seen) ImGui::SetScrollHereY(1.0f);
  state.log_seen = log.size();
  const ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  probe.note_rect("log.window", at, ImVec2(at.x + size.x, at.y + size.y));
  ImGui::End();
}

}  // namespace vsnet
