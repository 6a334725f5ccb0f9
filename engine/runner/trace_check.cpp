#include "vsnet/runner/trace_check.h"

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
