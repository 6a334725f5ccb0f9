#include "vsnet/app/gui_plots.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "vsnet/app/gui_panel.h"
#include "vsnet/app/gui_session.h"
#include "vsnet/model/robot_model.h"

namespace vsnet {
namespace {

struct Series {
  const std::vector<float>* values;
  ImU32 colour;
  const char* label;
};

// What one plot shows besides its series.
struct PlotFrame {
  const char* title = "";
  const char* unit = "";
  float y_min = 0.0f, y_max = 0.0f;  // y_min >= y_max: autoscale
  std::vector<std::pair<float, ImU32>> reference_lines;
  const std::vector<float>* t = nullptr;        // [s] of each sample
  const std::vector<float>* markers = nullptr;  // [s] replans, drawn as dashed verticals
};

void autoscale(const std::vector<Series>& series, float& y_min, float& y_max) {
  y_min = 0.0f, y_max = 0.0f;
  for (const auto& s : series)
    for (float v : *s.values) y_max = std::max(y_max, v), y_min = std::min(y_min, v);
  if (y_max <= y_min) y_max = y_min + 1e-6f;
  y_max += 0.08f * (y_max - y_min);
}

void draw_legend(ImDrawList* dl, const ImVec2& p0, const PlotFrame& f, const std::vector<Series>& series) {
  char text[128];
  dl->AddText(ImVec2(p0.x + 6, p0.y + 4), rgba(0.85f, 0.87f, 0.9f), f.title);
  // the series' labels and last values, on the title row after the title
  float x = p0.x + 12.0f + ImGui::CalcTextSize(f.title).x;
  for (const auto& s : series) {
    if (series.size() > 3) std::snprintf(text, sizeof text, "%s", s.label);
    else std::snprintf(text, sizeof text, "%s %.3g", s.label, s.values->empty() ? 0.0 : double(s.values->back()));
    dl->AddText(ImVec2(x, p0.y + 4), s.colour, text);
    x += ImGui::CalcTextSize(text).x + 8.0f;
  }
}

// A compact multi-series line plot drawn with ImGui's draw list (PlotLines
// draws one series only): frame, grid, reference lines, replan markers,
// legend, last values.
void plot(PlotFrame f, const std::vector<Series>& series, const ImVec2& size) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton(f.title, size);
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  dl->AddRectFilled(p0, p1, rgba(0.075f, 0.08f, 0.095f), 3.0f);
  dl->AddRect(p0, p1, rgba(0.25f, 0.27f, 0.31f), 3.0f);
  if (f.y_min >= f.y_max) autoscale(series, f.y_min, f.y_max);
  const float left = p0.x + 6.0f, right = p1.x - 6.0f, top = p0.y + 40.0f, bottom = p1.y - 16.0f;
  auto to_y = [&](float v) { return bottom - (std::clamp(v, f.y_min, f.y_max) - f.y_min) / (f.y_max - f.y_min) * (bottom - top); };
  for (int i = 0; i <= 4; ++i) {
    const float y = top + (bottom - top) * static_cast<float>(i) / 4.0f;
    dl->AddLine(ImVec2(left, y), ImVec2(right, y), rgba(0.18f, 0.19f, 0.22f));
  }
  for (const auto& [v, c] : f.reference_lines) dl->AddLine(ImVec2(left, to_y(v)), ImVec2(right, to_y(v)), c, 1.5f);
  if (f.t && f.markers && f.t->size() > 1) {
    for (float when : *f.markers) {
      const auto at = std::lower_bound(f.t->begin(), f.t->end(), when) - f.t->begin();
      const float x = left + (right - left) * static_cast<float>(at) / static_cast<float>(f.t->size() - 1);
      for (float y = top; y < bottom; y += 8.0f)
        dl->AddLine(ImVec2(x, y), ImVec2(x, std::min(bottom, y + 4.0f)), rgba(0.95f, 0.75f, 0.3f, 0.8f));
    }
  }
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
  draw_legend(dl, p0, f, series);
  char text[64];
  std::snprintf(text, sizeof text, "%.3g %s", double(f.y_max), f.unit);
  dl->AddText(ImVec2(left, top - 17), rgba(0.5f, 0.52f, 0.56f), text);
  std::snprintf(text, sizeof text, "%.3g", double(f.y_min));
  dl->AddText(ImVec2(left, bottom + 1), rgba(0.5f, 0.52f, 0.56f), text);
}

// Joints normalised to their limits: 0 = lower, 1 = upper.
std::vector<std::vector<float>> normalised_joints(const GuiSession& session) {
  const PlotHistory& h = session.history();
  std::vector<std::vector<float>> out(h.q.size());
  const Simulation* sim = session.sim();
  if (!sim) return out;
  const auto& limits = sim->model().limits();
  for (std::size_t j = 0; j < h.q.size() && j < limits.size(); ++j) {
    out[j].resize(h.q[j].size());
    const float lo = static_cast<float>(limits[j].lower), span = static_cast<float>(limits[j].upper - limits[j].lower);
    for (std::size_t i = 0; i < h.q[j].size(); ++i) out[j][i] = (h.q[j][i] - lo) / span;
  }
  return out;
}

}  // namespace

void draw_plots(const GuiSession& session, float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(6, 6));
  ImGui::Begin("plots", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoBringToFrontOnFocus);
  const PlotHistory& hist = session.history();
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const ImVec2 size((ImGui::GetContentRegionAvail().x - 3 * gap) / 4.0f, ImGui::GetContentRegionAvail().y);
  auto frame = [&](const char* title, const char* unit) {
    PlotFrame f;
    f.title = title, f.unit = unit, f.t = &hist.t, f.markers = &hist.replans;
    return f;
  };
  plot(frame("cross-track", "m"), {{&hist.cross_track, rgba(0.35f, 0.85f, 0.95f), "m"}}, size);
  ImGui::SameLine();
  const std::vector<std::vector<float>> normalised = normalised_joints(session);
  const ImU32 joint_colours[] = {rgba(0.95f, 0.35f, 0.3f), rgba(0.95f, 0.65f, 0.25f), rgba(0.9f, 0.9f, 0.3f),
                                 rgba(0.4f, 0.9f, 0.4f),   rgba(0.3f, 0.8f, 0.95f),  rgba(0.5f, 0.55f, 1.0f),
                                 rgba(0.85f, 0.5f, 0.95f)};
  const char* joint_labels[] = {"1", "2", "3", "4", "5", "6", "7", "8", "9"};
  std::vector<Series> joints;
  for (std::size_t j = 0; j < normalised.size() && j < 9; ++j)
    joints.push_back({&normalised[j], joint_colours[j % 7], joint_labels[j]});
  PlotFrame limits = frame("joints / limits", "");
  limits.y_min = -0.05f, limits.y_max = 1.05f;
  limits.reference_lines = {{0.0f, rgba(0.9f, 0.25f, 0.2f, 0.8f)}, {1.0f, rgba(0.9f, 0.25f, 0.2f, 0.8f)}};
  plot(limits, joints, size);
  ImGui::SameLine();
  plot(frame("speed vs v_ref", "m/s"),
       {{&hist.v_ref, rgba(0.6f, 0.6f, 0.65f), "v_ref"}, {&hist.speed, rgba(0.95f, 0.55f, 0.25f), "|v|"}}, size);
  ImGui::SameLine();
  plot(frame("controller us", "us"),
       {{&hist.controller_p50, rgba(0.4f, 0.9f, 0.5f), "p50"}, {&hist.controller_p99, rgba(0.95f, 0.8f, 0.3f), "p99"}},
       size);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("the runner's controller timing so far (median, 99th percentile)\n"
                      "GUI-measured tick: %.1f us",
                      hist.tick_us.empty() ? 0.0 : double(hist.tick_us.back()));
  ImGui::End();
  ImGui::PopStyleVar();
}

}  // namespace vsnet
