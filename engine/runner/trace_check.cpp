#include "vsnet/runner/trace_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "vsnet/model/robot_model.h"
#include "vsnet/runner/configuration_check.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/trace_writer.h"
#include "vsnet/runner/world_setup.h"

namespace vsnet {

std::string CheckReport::text() const {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "checked %s: %lld rows, %lld configurations\n", trace_path.c_str(),
                rows, configurations);
  out += buf;
  out += note;
  for (const auto& c : contacts) {
    std::snprintf(buf, sizeof buf, "contact t=%.4f s %s / %s depth %.4f m\n", c.t, c.link.c_str(),
                  c.obstacle.c_str(), c.depth_m);
    out += buf;
  }
  if (std::isinf(min_clearance_m))  // a scene without obstacles
    std::snprintf(buf, sizeof buf, "%s; no obstacles\n", contacts.empty() ? "collision-free" : "CONTACT");
  else
    std::snprintf(buf, sizeof buf, "%s; min clearance %.4f m (%s / %s)\n",
                  contacts.empty() ? "collision-free" : "CONTACT", min_clearance_m,
                  min_clearance_link.c_str(), min_clearance_obstacle.c_str());
  out += buf;
  return out;
}

namespace {

// A trace written with moving obstacles carries their poses (TraceWriter::
// obstacle_columns). The check places the obstacles from the scenario's
// keyframes; where the columns say otherwise (the trace was recorded with
// another motion, or the scenario was edited to ask "what if") the report
// says by how much, so a verdict is never read as about the recorded world
// when it is about another. "" when they agree (or are absent).
std::string obstacle_columns_note(const TraceTable& table, const Scenario& scenario, const MovingWorld& moving) {
  std::vector<std::string> names;
  for (int index : moving.moving()) names.push_back(scenario.world.obstacles[static_cast<std::size_t>(index)].name);
  const std::vector<std::string> columns = TraceWriter::obstacle_columns(names);
  const int t_col = table.column("t");
  std::string note;
  for (std::size_t m = 0; m < names.size(); ++m) {
    int col[7];
    bool present = true;
    for (int c = 0; c < 7; ++c) present = (col[c] = table.column(columns[7 * m + c])) >= 0 && present;
    if (!present) continue;  // a trace without them (Python's, an older one): the keyframes alone
    const int index = moving.moving()[m];
    double worst_m = 0.0, worst_rad = 0.0, at_t = 0.0;
    for (const auto& row : table.rows) {
      const Eigen::Isometry3d expected = moving.motion(index).pose_at(row[t_col]);
      const Eigen::Vector3d at(row[col[0]], row[col[1]], row[col[2]]);
      const Eigen::Quaterniond turn(row[col[3]], row[col[4]], row[col[5]], row[col[6]]);
      const double moved = (at - expected.translation()).norm();
      const double turned = turn.norm() > 0.5 ? turn.angularDistance(Eigen::Quaterniond(expected.linear())) : M_PI;
      if (moved > worst_m || turned > worst_rad) at_t = row[t_col];
      worst_m = std::max(worst_m, moved);
      worst_rad = std::max(worst_rad, turned);
    }
    if (worst_m <= 1e-6 && worst_rad <= 1e-6) continue;  // [m], [rad]: the columns are round-trip text
    char text[256];
    std::snprintf(text, sizeof text,
                  "note: obstacle %s in the trace is up to %.1f mm / %.3f rad from the scenario's motion "
                  "(at t = %.3f s): checked against the scenario's motion\n",
                  names[m].c_str(), 1000.0 * worst_m, worst_rad, at_t);
    note += text;
  }
  return note;
}

}  // namespace

CheckReport check_trace(const Scenario& scenario, const std::string& trace_path, int substeps) {
  // the robot as a run loads it (URDF, limits file, checks against the scenario)
  const RobotModel model = load_robot(scenario);
  const TraceTable table = read_trace(trace_path);
  // a header alone checks nothing: it must not read as "collision-free"
  if (table.rows.empty()) throw TraceError(trace_path + ": expected at least one row of joint positions, got none");
  const int n = model.dof();
  const int t_col = table.column("t");
  std::vector<int> q_cols;
  for (int i = 1; i <= n; ++i) q_cols.push_back(table.column("q" + std::to_string(i)));
  if (t_col < 0) throw TraceError(trace_path + ":1: no column 't'");
  for (int i = 0; i < n; ++i)
    if (q_cols[i] < 0)
      throw TraceError(trace_path + ":1: no column 'q" + std::to_string(i + 1) +
                               "' (the robot has " + std::to_string(n) + " joints)");

  const std::vector<Obstacle> obstacles = build_obstacles(scenario);
  // the run's verdict per configuration; moving obstacles at their true
  // pose at every row and sub-step time (the trace's t column says when)
  ConfigurationCheck verdict(scenario, model, obstacles);

  CheckReport report;
  report.trace_path = trace_path;
  report.note = obstacle_columns_note(table, scenario, verdict.moving());
  report.rows = static_cast<long long>(table.rows.size());
  report.min_clearance_m = std::numeric_limits<double>::infinity();
  Eigen::VectorXd q_prev(n), q(n), qi(n);
  auto check = [&](const Eigen::VectorXd& config, double t) {
    ++report.configurations;
    for (const auto& c : verdict.contacts(config, t)) {
      bool known = false;
      for (auto& rec : report.contacts) {
        if (rec.link == c.link && rec.obstacle == c.obstacle) {
          rec.depth_m = std::max(rec.depth_m, c.depth);
          known = true;
        }
      }
      if (!known) report.contacts.push_back({t, c.link, c.obstacle, c.depth});
    }
    const Clearance& cl = verdict.clearance();
    if (cl.distance < report.min_clearance_m) {
      report.min_clearance_m = cl.distance;
      report.min_clearance_link = cl.link;
      report.min_clearance_obstacle = cl.obstacle;
    }
  };
  double t_prev = 0.0;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    for (int i = 0; i < n; ++i) q[i] = row[q_cols[i]];
    const double t = row[t_col];
    if (r > 0) {
      // the sub-steps strictly between the previous row and this one
      for (int k = 1; k < substeps; ++k) {
        const double a = static_cast<double>(k) / substeps;
        qi = (1 - a) * q_prev + a * q;
        check(qi, (1 - a) * t_prev + a * t);
      }
    }
    check(q, t);
    q_prev = q;
    t_prev = t;
  }
  return report;
}

}  // namespace vsnet
