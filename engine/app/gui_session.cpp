#include "vsnet/app/gui_session.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <sstream>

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

std::string join(const std::vector<std::string>& words, std::size_t from) {
  std::string s;
  for (std::size_t i = from; i < words.size(); ++i) s += (i > from ? " " : "") + words[i];
  return s;
}

bool parse_number(const std::string& text, double& out) {
  try {
    std::size_t used = 0;
    out = std::stod(text, &used);
    return used == text.size() && std::isfinite(out);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

void PlotHistory::clear(int dof) {
  *this = PlotHistory();
  q.assign(static_cast<std::size_t>(dof), {});
}

void PlotHistory::record(const Simulation& sim, double us) {
  const bool refresh = ticks_seen % kControllerRefreshTicks == 0;
  ++ticks_seen;
  if (refresh || controller_p50.empty()) {
    const RunResult& r = sim.result();
    last_p50_ = static_cast<float>(r.timing.controller_us.median);
    last_p99_ = static_cast<float>(r.timing.controller_us.p99);
  }
  if ((ticks_seen - 1) % stride != 0) return;
  const RobotState& s = sim.state();
  t.push_back(static_cast<float>(sim.time()));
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

bool GuiSession::fail(const std::string& what) {
  error_ = what;
  message_ = "error: " + what;
  return false;
}

void GuiSession::remember(const std::string& path) {
  recent_.erase(std::remove(recent_.begin(), recent_.end(), path), recent_.end());
  recent_.insert(recent_.begin(), path);
  if (recent_.size() > 10) recent_.resize(10);
}

void GuiSession::set_recent(std::vector<std::string> recent) { recent_ = std::move(recent); }

bool GuiSession::start(const Scenario& scenario) {
  std::unique_ptr<Simulation> next;
  try {
    next = std::make_unique<Simulation>(scenario, registry_);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  // planning at once shows the new path before the first tick
  next->plan();
  sim_ = std::move(next);
  running_ = scenario;
  history_.clear(sim_->model().dof());
  ++generation_;
  error_.clear();
  const RunResult& r = sim_->result();
  message_ = sim_->done() ? std::string("planning failed: ") + r.message
                          : "planned " + std::to_string(sim_->path().waypoints.size()) + " waypoints";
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
  if (!start(loaded)) return false;
  path_ = path;
  variant_names_ = loaded.variant_names;
  edited_ = loaded;
  remember(path);
  message_ = "opened " + path + (loaded.variant == "base" ? "" : " (variant " + loaded.variant + ")") +
             "; " + message_;
  return true;
}

bool GuiSession::select_variant(const std::string& variant) {
  if (path_.empty()) return fail("no scenario is open");
  return open(path_, variant);
}

bool GuiSession::save(const std::string& path) {
  if (!sim_) return fail("nothing to save: no scenario is open");
  std::ofstream out(path);
  out << to_yaml(running_);
  if (!out) return fail(path + ": cannot write");
  error_.clear();
  message_ = "saved " + path;
  return true;
}

bool GuiSession::set(const std::string& key_in, const std::string& yaml_value) {
  if (!sim_) return fail("no scenario is open");
  // the edited scenario is written with `tasks:`; accept the file form too
  std::string key = key_in;
  if (key.rfind("task.", 0) == 0) key = "tasks.0." + key.substr(5);
  if (!commit(edited_, {key + "=" + yaml_value})) return false;
  message_ = "set " + key_in + " = " + yaml_value;
  return true;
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
  edited_ = std::move(next);
  error_.clear();
  return true;
}

bool GuiSession::move(const std::string& what, const Eigen::Vector3d& xyz) {
  if (!sim_) return fail("no scenario is open");
  Scenario next = edited_;
  if (what == "goal") {
    next.tasks[0].goal.xyz = {xyz.x(), xyz.y(), xyz.z()};
  } else {
    auto it = std::find_if(next.world.obstacles.begin(), next.world.obstacles.end(),
                           [&](const ObstacleConfig& o) { return o.name == what; });
    if (it == next.world.obstacles.end()) return fail("no obstacle named \"" + what + "\" (and not \"goal\")");
    it->pose.xyz = {xyz.x(), xyz.y(), xyz.z()};
  }
  if (!commit(next)) return false;
  message_ = "moved " + what;
  return true;
}

bool GuiSession::replan() {
  if (!sim_) return fail("no scenario is open");
  Scenario next = edited_;
  const Eigen::VectorXd& q = sim_->state().q;
  next.robot.initial_q.assign(q.data(), q.data() + q.size());
  return start(next);
}

bool GuiSession::reset() {
  if (!sim_) return fail("no scenario is open");
  return start(edited_);
}

long long GuiSession::step(long long n) {
  if (!sim_) return 0;
  long long done = 0;
  for (; done < n && !sim_->done(); ++done) {
    const auto start_time = Clock::now();
    sim_->step(1);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - start_time).count();
    history_.record(*sim_, us);
  }
  return done;
}

void GuiSession::run_to_end() {
  while (sim_ && !sim_->done()) step(1000);
}

std::vector<std::string> split_command(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line.substr(0, line.find('#')));
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

bool run_session_command(GuiSession& session, const std::vector<std::string>& words, std::string& error) {
  const std::string& verb = words.at(0);
  const std::size_t n = words.size();
  auto usage = [&](const char* text) {
    error = std::string("expected ") + text;
    return false;
  };
  auto result_of = [&](bool ok) {
    if (!ok) error = session.error();
    return ok;
  };
  if (verb == "open") {
    if (n < 2 || n > 3) return usage("open PATH [VARIANT]");
    return result_of(session.open(words[1], n == 3 ? words[2] : ""));
  }
  if (verb == "variant") {
    if (n != 2) return usage("variant NAME");
    return result_of(session.select_variant(words[1]));
  }
  if (verb == "set") {
    if (n < 3) return usage("set KEY VALUE");
    return result_of(session.set(words[1], join(words, 2)));
  }
  if (verb == "plugin") {
    if (n != 3) return usage("plugin STAGE NAME");
    for (Stage stage : kStages)
      if (words[1] == to_string(stage)) return result_of(session.set_plugin(stage, words[2]));
    return usage("a stage: planner, trajectory, guidance or controller");
  }
  if (verb == "move") {
    Eigen::Vector3d p;
    if (n != 5 || !parse_number(words[2], p.x()) || !parse_number(words[3], p.y()) ||
        !parse_number(words[4], p.z()))
      return usage("move goal|OBSTACLE X Y Z");
    return result_of(session.move(words[1], p));
  }
  if (verb == "replan") {
    if (n != 1) return usage("replan");
    return result_of(session.replan());
  }
  if (verb == "reset") {
    if (n != 1) return usage("reset");
    return result_of(session.reset());
  }
  if (verb == "step") {
    double ticks = 0;
    if (n != 2 || !parse_number(words[1], ticks) || ticks < 0) return usage("step N (ticks)");
    if (!session.sim()) return usage("an open scenario before step");
    session.step(static_cast<long long>(ticks));
    return true;
  }
  if (verb == "run") {
    if (n != 1) return usage("run");
    session.run_to_end();
    return true;
  }
  if (verb == "save") {
    if (n != 2) return usage("save FILE.yaml");
    return result_of(session.save(words[1]));
  }
  if (verb == "result") {
    if (n != 2 || !session.sim()) return usage("result FILE.json, with a scenario open");
    std::ofstream out(words[1]);
    out << to_json(session.sim()->result());
    if (!out) {
      error = words[1] + ": cannot write";
      return false;
    }
    return true;
  }
  error = "unknown command \"" + verb +
          "\" (open, variant, set, plugin, move, replan, reset, step, run, save, result, "
          "screenshot, frames, speed, play, pause, show, slice, camera)";
  return false;
}

}  // namespace vsnet
