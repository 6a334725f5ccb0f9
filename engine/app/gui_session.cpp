#include "vsnet/app/gui_session.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>

#include "vsnet/runner/replan.h"
#include "vsnet/runner/runner.h"

namespace vsnet {
namespace {

using Clock = std::chrono::steady_clock;

// Keeps every other sample: the plots cover the whole run at half the density.
template <class T>
void halve(std::vector<T>& v) {
  std::size_t j = 0;
  for (std::size_t i = 0; i < v.size(); i += 2) v[j++] = v[i];
  v.resize(j);
}

// The runner's controller percentiles sort every sample so far: refreshing
// them this rarely keeps the plot cheap on long runs.
constexpr long long kControllerRefreshTicks = 250;
constexpr std::size_t kUndoDepth = 100;
constexpr std::size_t kLogCapacity = 2000;

}  // namespace

void PlotHistory::clear(int dof) {
  *this = PlotHistory();
  q.assign(static_cast<std::size_t>(dof), {});
}

void PlotHistory::record(const Simulation& sim, double time_offset, double us) {
  const bool refresh = ticks_seen % kControllerRefreshTicks == 0;
  ++ticks_seen;
  const Clearance& cl = sim.clearance();
  if (cl.distance < min_clearance_m) {
    min_clearance_m = cl.distance;
    min_clearance_link = cl.link;
    min_clearance_obstacle = cl.obstacle;
  }
  cross_track_max_m = std::max(cross_track_max_m, sim.reference().cross_track.norm());
  if (refresh || controller_p50.empty()) {
    const RunResult& r = sim.result();
    last_p50_ = static_cast<float>(r.timing.controller_us.median);
    last_p99_ = static_cast<float>(r.timing.controller_us.p99);
  }
  if ((ticks_seen - 1) % stride != 0) return;
  const RobotState& s = sim.state();
  t.push_back(static_cast<float>(time_offset + sim.time()));
  cross_track.push_back(static_cast<float>(sim.reference().cross_track.norm()));
  speed.push_back(static_cast<float>(s.tool_linear_velocity.norm()));
  v_ref.push_back(static_cast<float>(sim.reference().v_ref.norm()));
  tick_us.push_back(static_cast<float>(us));
  controller_p50.push_back(last_p50_);
  controller_p99.push_back(last_p99_);
  if (q.size() != static_cast<std::size_t>(s.q.size())) q.assign(static_cast<std::size_t>(s.q.size()), {});
  for (std::size_t j = 0; j < q.size(); ++j) q[j].push_back(static_cast<float>(s.q[static_cast<int>(j)]));
  tool.push_back(s.tool.translation().cast<float>());
  if (t.size() >= capacity) {
    halve(t), halve(cross_track), halve(speed), halve(v_ref), halve(tick_us);
    halve(controller_p50), halve(controller_p99), halve(tool);
    for (auto& series : q) halve(series);
    stride *= 2;
  }
}

GuiSession::GuiSession(std::vector<std::string> plugin_search_path)
    : registry_(std::move(plugin_search_path)) {}

void GuiSession::note(const std::string& text, bool error) {
  message_ = error ? "error: " + text : text;
  log_.push_back({time(), message_, error});
  if (log_.size() > kLogCapacity) log_.erase(log_.begin(), log_.begin() + static_cast<std::ptrdiff_t>(log_.size() / 2));
  ++revision_;
}

bool GuiSession::fail(const std::string& what) {
  error_ = what;
  note(what, true);
  return false;
}

bool GuiSession::say(const std::string& what) {
  error_.clear();
  note(what);
  return true;
}

void GuiSession::remember(const std::string& path) {
  // absolute, so that the list works from any folder
  std::error_code ec;
  const std::string absolute = std::filesystem::absolute(path, ec).lexically_normal().string();
  const std::string& key = ec ? path : absolute;
  recent_.erase(std::remove(recent_.begin(), recent_.end(), key), recent_.end());
  recent_.insert(recent_.begin(), key);
  if (recent_.size() > 10) recent_.resize(10);
}

void GuiSession::set_recent(std::vector<std::string> recent) { recent_ = std::move(recent); }

std::size_t GuiSession::current_task() const {
  if (edited_.tasks.empty()) return 0;
  const std::size_t index = first_task_ + (sim_ ? sim_->task_index() : 0);
  return std::min(index, edited_.tasks.size() - 1);
}

double GuiSession::time() const { return time_offset_ + (sim_ ? sim_->time() : 0.0); }

// Builds and plans `scenario`; only then replaces the current run (a failed
// set-up keeps the old one).
bool GuiSession::start(const Scenario& scenario, bool keep_history) {
  std::unique_ptr<Simulation> next;
  try {
    next = std::make_unique<Simulation>(scenario, registry_);
    if (keep_history) check_replan_start(*next);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  // planning at once shows the new path before the first tick
  next->plan();
  if (keep_history && sim_) {
    time_offset_ += sim_->time();
    history_.replans.push_back(static_cast<float>(time_offset_));
  } else {
    time_offset_ = 0.0;
    first_task_ = 0;
    history_.clear(next->model().dof());
  }
  sim_ = std::move(next);
  running_ = scenario;
  ++generation_;
  const RunResult& r = sim_->result();
  const std::string what = sim_->done() ? "planning failed: " + r.message
                                        : "planned " + std::to_string(sim_->path().waypoints.size()) + " waypoints";
  error_.clear();
  note(what, sim_->done());  // a failed plan is a result to show, not a refused call
  return true;
}

bool GuiSession::open(const std::string& path, const std::string& variant) {
  Scenario loaded;
  try {
    loaded = load_scenario(path, variant);
    validate_setup(loaded, registry_);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  note("opened " + path + (loaded.variant == "base" ? "" : " (variant " + loaded.variant + ")"));
  if (!start(loaded, false)) return false;
  path_ = path;
  variant_names_ = loaded.variant_names;
  edited_ = loaded;
  undo_.clear(), redo_.clear();
  unsaved_ = false;
  remember(path);
  return true;
}

bool GuiSession::select_variant(const std::string& variant) {
  if (path_.empty()) return fail("no scenario is open");
  return open(path_, variant);
}

bool GuiSession::save(const std::string& path) {
  if (!sim_) return fail("nothing to save: no scenario is open");
  if (path.empty()) return fail("save: no file name given");
  std::ofstream out(path);
  out << to_yaml(running_);
  out.close();
  if (!out) return fail("save " + path + ": cannot write (" + std::strerror(errno) + ")");
  unsaved_ = false;
  return say("saved " + path + " (the scenario of the current run)");
}

bool GuiSession::set(const std::string& key_in, const std::string& yaml_value) {
  if (!sim_) return fail("no scenario is open");
  // the edited scenario is written with `tasks:`; accept the file form too
  std::string key = key_in;
  if (key.rfind("task.", 0) == 0) key = "tasks.0." + key.substr(5);
  if (!commit(edited_, {key + "=" + yaml_value})) return false;
  return say("set " + key_in + " = " + yaml_value);
}

bool GuiSession::set_plugin(Stage stage, const std::string& plugin) {
  // replacing the whole stage drops the parameters of the previous plugin
  return set(std::string("pipeline.") + to_string(stage), "{plugin: " + plugin + ", params: {}}");
}

bool GuiSession::commit(const Scenario& edited, const std::vector<std::string>& sets) {
  Scenario next;
  try {
    next = parse_scenario(to_yaml(edited), path_, "", sets);
    validate_setup(next, registry_);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  next.variant = edited_.variant;
  next.variant_names = edited_.variant_names;
  undo_.push_back(std::move(edited_));
  if (undo_.size() > kUndoDepth) undo_.erase(undo_.begin());
  redo_.clear();
  edited_ = std::move(next);
  unsaved_ = true;
  error_.clear();
  ++revision_;
  return true;
}

// Undo and redo are one step between two stacks: the edited scenario goes
// onto `onto`, the top of `from` becomes the edited scenario.
bool GuiSession::step_history(std::vector<Scenario>& from, std::vector<Scenario>& onto, const char* verb,
                              const char* done) {
  if (from.empty()) return fail(std::string("nothing to ") + verb);
  onto.push_back(std::move(edited_));
  edited_ = std::move(from.back());
  from.pop_back();
  unsaved_ = true;
  return say(std::string(done) + " (" + std::to_string(from.size()) + " more)");
}

bool GuiSession::undo() { return step_history(undo_, redo_, "undo", "undone"); }

bool GuiSession::redo() { return step_history(redo_, undo_, "redo", "redone"); }

bool GuiSession::move(const std::string& what, const Eigen::Vector3d& xyz) {
  if (!sim_) return fail("no scenario is open");
  Scenario next = edited_;
  if (what == "goal") {
    next.tasks[current_task()].goal.xyz = {xyz.x(), xyz.y(), xyz.z()};
  } else {
    auto it = std::find_if(next.world.obstacles.begin(), next.world.obstacles.end(),
                           [&](const ObstacleConfig& o) { return o.name == what; });
    if (it == next.world.obstacles.end()) return fail("no obstacle named \"" + what + "\" (and not \"goal\")");
    it->pose.xyz = {xyz.x(), xyz.y(), xyz.z()};
  }
  if (!commit(next, {})) return false;
  char text[128];
  std::snprintf(text, sizeof text, " to (%.3f, %.3f, %.3f) m", xyz.x(), xyz.y(), xyz.z());
  return say("moved " + what + text);
}

bool GuiSession::replan() {
  if (!sim_) return fail("no scenario is open");
  std::optional<ReplanStart> next;
  try {
    next = replan_start(*sim_, first_task_, edited_, AfterLastTask::RepeatLast);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  char text[96];
  std::snprintf(text, sizeof text, "replan at t = %.3f s, from task %zu", time(), next->first_task + 1);
  note(text);
  if (!start(next->scenario, true)) return false;
  first_task_ = next->first_task;
  return true;
}

bool GuiSession::reset() {
  if (!sim_) return fail("no scenario is open");
  note("reset");
  return start(edited_, false);
}

long long GuiSession::step(long long n) {
  if (!sim_) return 0;
  long long done = 0;
  for (; done < n && !sim_->done(); ++done) {
    const auto start_time = Clock::now();
    sim_->step(1);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - start_time).count();
    history_.record(*sim_, time_offset_, us);
  }
  if (done > 0) ++revision_;
  if (done > 0 && sim_->done()) {
    const RunResult& r = sim_->result();
    note(std::string(to_string(r.status)) + (r.message.empty() ? "" : ": " + r.message), !r.success());
  }
  return done;
}

void GuiSession::run_to_end() {
  while (sim_ && !sim_->done()) step(1000);
}

}  // namespace vsnet
