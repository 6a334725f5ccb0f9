// The tick against a peer, in one process: a scenario runs through vsnet
// (its whole tick: Bullet step + monitors + guidance + controller + the trace
// row's copy, formatted on a writer thread), then the same Panda and the
// same obstacles are built in MuJoCo (Debian libmujoco-dev 2.2.2) from the
// same facts and stepped along the
// joint-velocity commands vsnet recorded, timing bare mj_step.
//
//   build/bench/peer_mujoco [SCENARIO.yaml] [--repeat N] [--plugin-path DIR] [--print-mjcf]
//
// N rounds (default 3) of: the vsnet run, then MuJoCo along its commands;
// the medians over rounds of each run's median.
//
// The MuJoCo model, written here from vsnet's own RobotModel and obstacles:
// - links: the URDF chain (joint origins, axes), Gaz et al.'s inertials
//   (mass, CoM, full inertia tensor about the CoM), fixed links as welded
//   bodies; joint damping 0 and armature 0 (vsnet's model has neither);
// - collision: each of Franka's capsules (a cylinder with a sphere of its
//   radius on each end in the URDF) as one MuJoCo capsule, any other shape
//   as itself; the robot collides with the obstacles and the ground only
//   (contype/conaffinity; vsnet's Bullet world also checks Franka's
//   self-collision pairs, so the peer does a little less);
//   the base and link1 never touch the ground (as in vsnet's sim);
// - obstacles: the scenario's boxes, cylinders, spheres, capsules and the
//   ground plane, as geoms;
// - actuation: one velocity actuator per joint (kv 1e4 N m s/rad, force
//   limited to the joint's effort limit), fed vsnet's commanded dq each step
//   (vsnet: Bullet velocity motors with the same effort limits);
// - stepping: the scenario's dt (1 ms), the implicit integrator (the stiff
//   velocity servo), the Newton solver, up to 100 iterations, tolerance 1e-8,
//   pyramidal friction cones (MuJoCo's defaults but the integrator).
// Prints both medians, the ratio, and how closely MuJoCo followed vsnet's q.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/runner.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/scenario/scenario.h"

namespace {

using namespace vsnet;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

std::string pose_attrs(const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.linear());
  return "pos=\"" + vec(p.translation()) + "\" quat=\"" + num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " +
         num(q.z()) + "\"";
}

// one shape as a geom; contact bits given by the caller
std::string geom(const Shape& s, const std::string& bits) {
  switch (s.type) {
    case Shape::Type::Sphere:
      return "<geom type=\"sphere\" size=\"" + num(s.radius) + "\" " + pose_attrs(s.pose) + bits + "/>";
    case Shape::Type::Capsule:
      return "<geom type=\"capsule\" size=\"" + num(s.radius) + " " + num(0.5 * s.length) + "\" " +
             pose_attrs(s.pose) + bits + "/>";
    case Shape::Type::Cylinder:
      return "<geom type=\"cylinder\" size=\"" + num(s.radius) + " " + num(0.5 * s.length) + "\" " +
             pose_attrs(s.pose) + bits + "/>";
    case Shape::Type::Box:
      return "<geom type=\"box\" size=\"" + vec(0.5 * s.size) + "\" " + pose_attrs(s.pose) + bits + "/>";
  }
  return "";
}

// Franka's capsules: a cylinder and a sphere of its radius at each end -> one capsule
std::vector<Shape> merge_capsules(const std::vector<Shape>& shapes) {
  std::vector<bool> used(shapes.size(), false);
  std::vector<Shape> out;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const Shape& c = shapes[i];
    if (c.type != Shape::Type::Cylinder) continue;
    const Eigen::Vector3d axis = c.pose.linear().col(2), mid = c.pose.translation();
    std::vector<std::size_t> ends;
    for (std::size_t j = 0; j < shapes.size(); ++j) {
      const Shape& s = shapes[j];
      if (used[j] || s.type != Shape::Type::Sphere || std::abs(s.radius - c.radius) > 1e-9) continue;
      const Eigen::Vector3d d = s.pose.translation() - mid;
      if ((d.cross(axis)).norm() < 1e-6 && std::abs(std::abs(d.dot(axis)) - 0.5 * c.length) < 1e-6) ends.push_back(j);
    }
    if (ends.size() != 2) continue;
    used[i] = used[ends[0]] = used[ends[1]] = true;
    out.push_back(Shape::capsule(c.radius, c.length, c.pose));
  }
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (!used[i]) out.push_back(shapes[i]);
  return out;
}

struct Counts {
  int capsules = 0, robot_geoms = 0, obstacle_geoms = 0;
};

std::string link_body(const RobotModel& model, int link, Counts& counts) {
  const Link& l = model.links()[link];
  std::string x = "<body name=\"" + l.name + "\" " + pose_attrs(l.origin) + ">";
  if (l.joint >= 0) {
    const JointLimits& lim = model.limits()[l.joint];
    x += std::string("<joint name=\"") + l.joint_name + "\" type=\"" + (l.prismatic ? "slide" : "hinge") +
         "\" axis=\"" + vec(l.axis) + "\" limited=\"true\" range=\"" + num(lim.lower) + " " + num(lim.upper) +
         "\" damping=\"0\" armature=\"0\"/>";
  }
  if (l.has_inertial) {
    const Eigen::Matrix3d& I = l.inertial.inertia;
    x += "<inertial pos=\"" + vec(l.inertial.com) + "\" mass=\"" + num(l.inertial.mass) + "\" fullinertia=\"" +
         num(I(0, 0)) + " " + num(I(1, 1)) + " " + num(I(2, 2)) + " " + num(I(0, 1)) + " " + num(I(0, 2)) + " " +
         num(I(1, 2)) + "\"/>";
  }
  for (const Shape& s : merge_capsules(l.collision)) {
    x += geom(s, " contype=\"1\" conaffinity=\"0\"");
    ++counts.robot_geoms;
    counts.capsules += s.type == Shape::Type::Capsule;
  }
  for (std::size_t c = 0; c < model.links().size(); ++c)
    if (model.links()[c].parent == link) x += link_body(model, static_cast<int>(c), counts);
  return x + "</body>";
}

std::string mjcf(const Scenario& s, const RobotModel& model, const std::vector<Obstacle>& obstacles,
                 Counts& counts) {
  std::string x = "<mujoco model=\"vsnet_panda_peer\"><compiler angle=\"radian\" inertiafromgeom=\"false\"/>";
  x += "<option timestep=\"" + num(s.sim.dt) + "\" gravity=\"" + num(s.sim.gravity[0]) + " " + num(s.sim.gravity[1]) +
       " " + num(s.sim.gravity[2]) +
       "\" integrator=\"implicit\" solver=\"Newton\" iterations=\"100\" tolerance=\"1e-8\" cone=\"pyramidal\"/>";
  x += "<worldbody>";
  if (s.world.ground) {
    x += "<geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"0\" conaffinity=\"1\"/>";
    ++counts.obstacle_geoms;
  }
  for (const Obstacle& o : obstacles)
    for (const Shape& sh : o.shapes) {
      x += geom(sh, " contype=\"0\" conaffinity=\"1\"");
      ++counts.obstacle_geoms;
    }
  const Eigen::Isometry3d base = make_pose(Eigen::Vector3d(s.robot.base.xyz[0], s.robot.base.xyz[1], s.robot.base.xyz[2]),
                                           Eigen::Vector3d(s.robot.base.rpy[0], s.robot.base.rpy[1], s.robot.base.rpy[2]));
  x += "<body name=\"base\" " + pose_attrs(base) + ">";
  for (std::size_t l = 0; l < model.links().size(); ++l)
    if (model.links()[l].parent < 0) x += link_body(model, static_cast<int>(l), counts);
  x += "</body></worldbody><contact>";
  // as vsnet's sim: the base and the links above it turning about the world
  // vertical only (link1) never touch the ground (link1's lower sphere reaches below it)
  Poses poses;
  model.forward_kinematics(Eigen::VectorXd::Zero(model.dof()), poses);
  std::vector<bool> exempt(model.links().size(), false);
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const Link& link = model.links()[l];
    const bool vertical = std::abs((base.linear() * poses[l].linear() * link.axis).normalized().z()) > 1.0 - 1e-9;
    exempt[l] = link.parent < 0 || (exempt[link.parent] && link.joint >= 0 && !link.prismatic && vertical);
    if (exempt[l] && s.world.ground) x += "<exclude body1=\"world\" body2=\"" + link.name + "\"/>";
  }
  x += "</contact><actuator>";
  for (int j = 0; j < model.dof(); ++j) {
    const double effort = model.limits()[j].effort;
    x += "<velocity joint=\"" + model.joint_names()[j] + "\" kv=\"10000\" forcelimited=\"true\" forcerange=\"" +
         num(-effort) + " " + num(effort) + "\"/>";
  }
  return x + "</actuator></mujoco>";
}

struct TraceRows {
  std::vector<std::vector<double>> q, cmd;
};

TraceRows read_trace(const std::string& path, int dof) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) head.push_back(line);
  auto column = [&](const std::string& name) {
    return static_cast<int>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  const int q0 = column("q1"), c0 = column("cmd_dq1");
  TraceRows rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) v.push_back(std::atof(line.c_str()));
    rows.q.emplace_back(v.begin() + q0, v.begin() + q0 + dof);
    rows.cmd.emplace_back(v.begin() + c0, v.begin() + c0 + dof);
  }
  return rows;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path = VSNET_SOURCE_DIR "/assets/scenarios/default.yaml";
  std::vector<std::string> plugin_dirs;
  bool print_mjcf = false;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--plugin-path" && i + 1 < argc) plugin_dirs.push_back(argv[++i]);
    else if (a == "--print-mjcf") print_mjcf = true;
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else scenario_path = a;
  }
  plugin_dirs.push_back(VSNET_BINARY_DIR "/plugins");
  try {
    const Scenario s = load_scenario(scenario_path);
    const PluginRegistry registry(plugin_dirs);
    const std::string out = (std::filesystem::temp_directory_path() / "vsnet_peer_mujoco").string();
    RunOptions options;
    options.out_dir = out;
    const RobotModel model = load_robot(s);
    const std::vector<Obstacle> obstacles = build_obstacles(s);
    Counts counts;
    const std::string xml = mjcf(s, model, obstacles, counts);
    if (print_mjcf) std::printf("%s\n", xml.c_str());
    std::filesystem::create_directories(out);
    const std::string xml_path = out + "/peer.xml";
    std::ofstream(xml_path) << xml;
    char error[1000] = "";
    mjModel* m = mj_loadXML(xml_path.c_str(), nullptr, error, sizeof error);
    if (m == nullptr) {
      std::fprintf(stderr, "error: MuJoCo: %s\n", error);
      return 3;
    }
    // vsnet run, then MuJoCo along its commands, `repeat` times alternating
    // (the machine's load drifts); the medians of the per-round medians
    std::vector<double> ours_rounds, mj_rounds, controller_rounds;
    std::vector<double> step_us;
    double worst_q = 0.0, contacts = 0.0;
    for (int round = 0; round < repeat; ++round) {
      const RunResult r = run_scenario(s, registry, options);
      ours_rounds.push_back(r.timing.step_us.median);
      controller_rounds.push_back(r.timing.controller_us.median);
      const TraceRows trace = read_trace(out + "/trace.csv", model.dof());
      mjData* d = mj_makeData(m);
      for (int j = 0; j < model.dof(); ++j) d->qpos[j] = s.robot.initial_q[j];
      mj_forward(m, d);
      step_us.clear();
      worst_q = contacts = 0.0;
      for (std::size_t row = 0; row < trace.cmd.size(); ++row) {
        for (int j = 0; j < model.dof(); ++j) d->ctrl[j] = trace.cmd[row][j];
        const auto t0 = std::chrono::steady_clock::now();
        mj_step(m, d);
        step_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
        contacts += d->ncon;
        if (row + 1 < trace.q.size())
          for (int j = 0; j < model.dof(); ++j) worst_q = std::max(worst_q, std::abs(d->qpos[j] - trace.q[row + 1][j]));
      }
      mj_rounds.push_back(median(step_us));
      mj_deleteData(d);
      std::printf("round %d: vsnet tick %.2f us, mj_step %.2f us, ratio %.2f\n", round + 1, ours_rounds.back(),
                  mj_rounds.back(), ours_rounds.back() / mj_rounds.back());
    }
    const double mj = median(mj_rounds), ours = median(ours_rounds);
    std::printf("scenario %s: %zu ticks, dt %g s, %d obstacle geoms (ground included), robot %d geoms (%d capsules)\n",
                s.name.c_str(), step_us.size(), s.sim.dt, counts.obstacle_geoms, counts.robot_geoms,
                counts.capsules);
    std::printf("MuJoCo %s bare mj_step: median %.2f us (implicit, Newton <= 100 iterations, tol 1e-8; "
                "mean %.2f contacts/step; max |q_mujoco - q_vsnet| %.4f rad)\n",
                mj_versionString(), mj, contacts / std::max<std::size_t>(1, step_us.size()), worst_q);
    std::printf("vsnet tick (timing.step_us): median %.2f us (Bullet MLCP step + monitors + guidance + "
                "controller + the trace row's copy (formatted on a writer thread); controller %.2f us)\n",
                ours, median(controller_rounds));
    std::printf("ratio vsnet tick / mj_step: %.2f\n", ours / mj);
    mj_deleteModel(m);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
