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

// The title, then the series' labels (and last values, for up to three
// series) flowing after it and onto the next rows, never past the plot's
// right edge. Returns the y below the last row.
float draw_legend(ImDrawList* dl, const ImVec2& p0, float right, const PlotFrame& f, const std::vector<Series>& series,
                  WidgetProbe& probe) {
  constexpr float kRow = 16.0f;
  char text[128];
  std::snprintf(text, sizeof text, f.unit[0] ? "%s [%s]" : "%s", f.title, f.unit);
  dl->AddText(ImVec2(p0.x + 6, p0.y + 4), rgba(0.85f, 0.87f, 0.9f), text);
  float x = p0.x + 12.0f + ImGui::CalcTextSize(text).x, y = p0.y + 4;
  for (const auto& s : series) {
    if (series.size() > 3) std::snprintf(text, sizeof text, "%s", s.label);
    else std::snprintf(text, sizeof text, "%s %.3g", s.label, s.values->empty() ? 0.0 : double(s.values->back()));
    const ImVec2 size = ImGui::CalcTextSize(text);
    if (x + size.x > right) x = p0.x + 6.0f, y += kRow;  // the next row
    dl->AddText(ImVec2(x, y), s.colour, text);
    probe.note_rect(std::string("plots.") + f.title + ".legend." + s.label, ImVec2(x, y), ImVec2(x + size.x, y + size.y));
    x += size.x + 8.0f;
  }
  return y + kRow;
}

// A step for about four time ticks over `span` [s]: 1, 2 or 5 times a power of 10.
float tick_step(float span) {
  float step = 0.01f;
  for (int i = 0; span / step > 5.0f && i < 30; ++i) step *= (i % 3 == 1) ? 2.5f : 2.0f;  // 0.01 0.02 0.05 0.1 ...
  return step;
}

// The time axis under the plot: ticks and labels in seconds at the samples' times.
void draw_time_axis(ImDrawList* dl, float left, float right, float bottom, float t0, float t1, const char* title,
                    WidgetProbe& probe) {
  const ImU32 colour = rgba(0.5f, 0.52f, 0.56f);
  const float span = std::max(1e-3f, t1 - t0), step = tick_step(span);
  char text[32];
  float last_right = left - 100.0f;
  for (float t = std::ceil(t0 / step) * step; t <= t1 + 1e-6f; t += step) {
    const float x = left + (right - left) * (t - t0) / span;
    dl->AddLine(ImVec2(x, bottom), ImVec2(x, bottom + 3), colour);
    std::snprintf(text, sizeof text, "%g", double(std::round(t / step) * step));
    const float w = ImGui::CalcTextSize(text).x;
    const float at = std::clamp(x - 0.5f * w, left, right - w);
    if (at < last_right + 6.0f) continue;  // no overlapping labels
    dl->AddText(ImVec2(at, bottom + 3), colour, text);
    last_right = at + w;
  }
  const float w = ImGui::CalcTextSize("t [s]").x;
  dl->AddText(ImVec2(right - w, bottom + 17), colour, "t [s]");
  probe.note_rect(std::string("plots.") + title + ".time_axis", ImVec2(left, bottom), ImVec2(right, bottom + 31));
}

// A compact multi-series line plot drawn with ImGui's draw list (PlotLines
// draws one series only): frame, grid, reference lines, replan markers,
// legend, last values, and the samples at their times on a time axis (the
// history's stride doubles on long runs: samples are not evenly spaced).
void plot(PlotFrame f, const std::vector<Series>& series, const ImVec2& size, WidgetProbe& probe) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton(f.title, size);
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  probe.note_rect(std::string("plots.") + f.title, p0, p1);
  dl->AddRectFilled(p0, p1, rgba(0.075f, 0.08f, 0.095f), 3.0f);
  dl->AddRect(p0, p1, rgba(0.25f, 0.27f, 0.31f), 3.0f);
  if (f.y_min >= f.y_max) autoscale(series, f.y_min, f.y_max);
  const float left = p0.x + 6.0f, right = p1.x - 6.0f;
  const float legend_bottom = draw_legend(dl, p0, right, f, series, probe);
  const float top = legend_bottom + 16.0f, bottom = p1.y - 34.0f;
  const std::vector<float>& t = *f.t;
  const float t0 = t.empty() ? 0.0f : t.front(), t1 = t.size() > 1 ? t.back() : t0 + 1.0f;
  auto to_x = [&](float when) { return left + (right - left) * (when - t0) / std::max(1e-6f, t1 - t0); };
  auto to_y = [&](float v) { return bottom - (std::clamp(v, f.y_min, f.y_max) - f.y_min) / (f.y_max - f.y_min) * (bottom - top); };
  for (int i = 0; i <= 4; ++i) {
    const float y = top + (bottom - top) * static_cast<float>(i) / 4.0f;
    dl->AddLine(ImVec2(left, y), ImVec2(right, y), rgba(0.18f, 0.19f, 0.22f));
  }
  for (const auto& [v, c] : f.reference_lines) dl->AddLine(ImVec2(left, to_y(v)), ImVec2(right, to_y(v)), c, 1.5f);
  if (f.markers && t.size() > 1) {
    for (float when : *f.markers) {
      const float x = to_x(when);
      for (float y = top; y < bottom; y += 8.0f)
        dl->AddLine(ImVec2(x, y), ImVec2(x, std::min(bottom, y + 4.0f)), rgba(0.95f, 0.75f, 0.3f, 0.8f));
    }
  }
  for (const auto& s : series) {
    const std::size_t n = std::min(s.values->size(), t.size());
    if (n < 2) continue;
    const int width = static_cast<int>(right - left);
    const std::size_t step = std::max<std::size_t>(1, n / static_cast<std::size_t>(std::max(1, width)));
    std::vector<ImVec2> pts;
    for (std::size_t i = 0; i < n; i += step) pts.emplace_back(to_x(t[i]), to_y((*s.values)[i]));
    pts.emplace_back(to_x(t[n - 1]), to_y((*s.values)[n - 1]));
    dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), s.colour, 0, 1.5f);
  }
  char text[64];
  std::snprintf(text, sizeof text, "%.3g", double(f.y_max));
  dl->AddText(ImVec2(left, top - 15), rgba(0.5f, 0.52f, 0.56f), text);
  std::snprintf(text, sizeof text, "%.3g", double(f.y_min));
  dl->AddText(ImVec2(left + 2, bottom - 15), rgba(0.5f, 0.52f, 0.56f), text);
  draw_time_axis(dl, left, right, bottom, t0, t1, f.title, probe);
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

void draw_plots(const GuiSession& session, WidgetProbe& probe, float x, float y, float w, float h) {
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
  plot(frame("cross-track", "m"), {{&hist.cross_track, rgba(0.35f, 0.85f, 0.95f), "now"}}, size, probe);
  ImGui::SameLine();
  const std::vector<std::vector<float>> normalised = normalised_joints(session);
  const ImU32 joint_colours[] = {rgba(0.95f, 0.35f, 0.3f), rgba(0.95f, 0.65f, 0.25f), rgba(0.9f, 0.9f, 0.3f),
                                 rgba(0.4f, 0.9f, 0.4f),   rgba(0.3f, 0.8f, 0.95f),  rgba(0.5f, 0.55f, 1.0f),
                                 rgba(0.85f, 0.5f, 0.95f)};
  const char* joint_labels[] = {"1", "2", "3", "4", "5", "6", "7", "8", "9"};
  std::vector<Series> joints;
  for (std::size_t j = 0; j < normalised.size() && j < 9; ++j)
    joints.push_back({&normalised[j], joint_colours[j % 7], joint_labels[j]});
  PlotFrame limits = frame("joints", "0 lower, 1 upper");
  limits.y_min = -0.05f, limits.y_max = 1.05f;
  limits.reference_lines = {{0.0f, rgba(0.9f, 0.25f, 0.2f, 0.8f)}, {1.0f, rgba(0.9f, 0.25f, 0.2f, 0.8f)}};
  plot(limits, joints, size, probe);
  ImGui::SameLine();
  plot(frame("tool speed", "m/s"),
       {{&hist.v_ref, rgba(0.6f, 0.6f, 0.65f), "v_ref"}, {&hist.speed, rgba(0.95f, 0.55f, 0.25f), "|v|"}}, size, probe);
  ImGui::SameLine();
  plot(frame("controller", "us"),
       {{&hist.controller_p50, rgba(0.4f, 0.9f, 0.5f), "p50"}, {&hist.controller_p99, rgba(0.95f, 0.8f, 0.3f), "p99"}},
       size, probe);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("the runner's controller timing so far (median, 99th percentile)\n"
                      "GUI-measured tick: %.1f us",
                      hist.tick_us.empty() ? 0.0 : double(hist.tick_us.back()));
  ImGui::End();
  ImGui::PopStyleVar();
}

}  // namespace vsnet
