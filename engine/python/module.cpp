// The `vsnet._vsnet` extension: the engine's scenario loader, plugin
// registry, Simulation and views, with NumPy arrays in and out. The friendly
// layer (vsnet.run, vsnet.Simulation, results as dicts) is vsnet/__init__.py.

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "py_limit_shaping.h"
#include "py_simulation.h"
#include "py_stages.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/planning/reach.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/trace_writer.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/world/distance_field.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace vsnet::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shape_text(const Array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string fspath(const py::object& path) { return py::str(py::module_::import("os").attr("fspath")(path)); }

// A --set value as YAML text: strings as written (like the CLI), everything
// else through JSON, which is YAML flow syntax.
std::string set_value_text(py::object value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::hasattr(value, "tolist")) value = value.attr("tolist")();  // NumPy scalars and arrays
  return py::str(py::module_::import("json").attr("dumps")(value));
}

std::vector<std::string> set_args(const py::object& set) {
  std::vector<std::string> out;
  if (set.is_none()) return out;
  if (py::isinstance<py::str>(set)) return {set.cast<std::string>()};
  if (py::isinstance<py::dict>(set)) {
    for (auto [key, value] : set.cast<py::dict>())
      out.push_back(std::string(py::str(key)) + "=" + set_value_text(py::reinterpret_borrow<py::object>(value)));
    return out;
  }
  for (const py::handle item : set) {
    if (!py::isinstance<py::str>(item))
      throw py::type_error("set: expected a dict {key.path: value} or \"key.path=value\" strings");
    out.push_back(item.cast<std::string>());
  }
  return out;
}

std::string variant_arg(const py::object& variant) { return variant.is_none() ? "" : variant.cast<std::string>(); }

// ------------------------------------------------------------- obstacles

py::dict to_dict(const Pose& pose) { return py::dict("xyz"_a = pose.xyz, "rpy"_a = pose.rpy); }

py::dict to_dict(const ObstacleConfig& o) {
  py::dict d("name"_a = o.name);
  switch (o.kind) {
    case ObstacleConfig::Kind::Box: d["box"] = o.size; break;
    case ObstacleConfig::Kind::Sphere: d["sphere"] = o.radius; break;
    case ObstacleConfig::Kind::Cylinder: d["cylinder"] = py::dict("radius"_a = o.radius, "length"_a = o.length); break;
    case ObstacleConfig::Kind::Capsule: d["capsule"] = py::dict("radius"_a = o.radius, "length"_a = o.length); break;
    case ObstacleConfig::Kind::Octomap: d["octomap"] = o.octomap; break;
  }
  d["pose"] = to_dict(o.pose);
  if (o.moves()) {
    py::list keys;
    for (const Keyframe& k : o.motion.keyframes) keys.append(py::dict("t"_a = k.t, "xyz"_a = k.xyz, "rpy"_a = k.rpy));
    d["motion"] = py::dict("keyframes"_a = keys);
  }
  return d;
}

Vec3 to_vec3(const py::handle& v, const std::string& key) {
  try {
    const auto values = v.cast<std::vector<double>>();
    if (values.size() == 3) return {values[0], values[1], values[2]};
  } catch (const py::cast_error&) {
  }
  throw py::value_error(key + ": expected 3 numbers, got " + std::string(py::str(py::repr(v))));
}

double to_number(const py::handle& v, const std::string& key) {
  try {
    return v.cast<double>();
  } catch (const py::cast_error&) {
    throw py::value_error(key + ": expected a number, got " + std::string(py::str(py::repr(v))));
  }
}

// The inverse of to_dict(ObstacleConfig): the scenario file's obstacle syntax.
ObstacleConfig obstacle_from_dict(const py::handle& item, const std::string& key) {
  if (!py::isinstance<py::dict>(item)) throw py::value_error(key + ": expected a dict");
  const auto d = py::reinterpret_borrow<py::dict>(item);
  for (auto [k, v] : d) {
    const std::string name = py::str(k);
    if (name != "name" && name != "box" && name != "sphere" && name != "cylinder" && name != "capsule" &&
        name != "octomap" && name != "pose" && name != "motion")
      throw py::value_error(key + ": unknown key \"" + name +
                            "\" (expected name, box, sphere, cylinder, capsule, octomap, pose, motion)");
  }
  ObstacleConfig o;
  if (!d.contains("name")) throw py::value_error(key + ".name: required");
  o.name = py::str(d["name"]);
  int shapes = 0;
  if (d.contains("box")) {
    o.kind = ObstacleConfig::Kind::Box;
    o.size = to_vec3(d["box"], key + ".box");
    ++shapes;
  }
  if (d.contains("sphere")) {
    o.kind = ObstacleConfig::Kind::Sphere;
    o.radius = to_number(d["sphere"], key + ".sphere");
    ++shapes;
  }
  if (d.contains("cylinder")) {
    o.kind = ObstacleConfig::Kind::Cylinder;
    const py::object c = d["cylinder"];
    if (!py::isinstance<py::dict>(c) || !c.contains("radius") || !c.contains("length"))
      throw py::value_error(key + ".cylinder: expected {radius, length}");
    o.radius = to_number(c["radius"], key + ".cylinder.radius");
    o.length = to_number(c["length"], key + ".cylinder.length");
    ++shapes;
  }
  if (d.contains("capsule")) {
    o.kind = ObstacleConfig::Kind::Capsule;
    const py::object c = d["capsule"];
    if (!py::isinstance<py::dict>(c) || !c.contains("radius") || !c.contains("length"))
      throw py::value_error(key + ".capsule: expected {radius, length}");
    o.radius = to_number(c["radius"], key + ".capsule.radius");
    o.length = to_number(c["length"], key + ".capsule.length");
    ++shapes;
  }
  if (d.contains("octomap")) {
    o.kind = ObstacleConfig::Kind::Octomap;
    o.octomap = fspath(d["octomap"]);
    ++shapes;
  }
  if (shapes != 1) throw py::value_error(key + ": expected exactly one of box, cylinder, sphere, capsule, octomap");
  if (d.contains("pose")) {
    const py::object p = d["pose"];
    if (!py::isinstance<py::dict>(p)) throw py::value_error(key + ".pose: expected {xyz, rpy}");
    if (p.contains("xyz")) o.pose.xyz = to_vec3(p["xyz"], key + ".pose.xyz");
    if (p.contains("rpy")) o.pose.rpy = to_vec3(p["rpy"], key + ".pose.rpy");
  }
  if (d.contains("motion")) {
    // {keyframes: [{t, xyz, rpy}]}; a keyframe without rpy keeps the previous orientation
    const py::object m = d["motion"];
    if (!py::isinstance<py::dict>(m) || !m.contains("keyframes") || !py::isinstance<py::list>(m["keyframes"]))
      throw py::value_error(key + ".motion: expected {keyframes: [{t, xyz, rpy}, ...]}");
    Vec3 orientation = o.pose.rpy;
    const py::list keys = m["keyframes"];
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::string at = key + ".motion.keyframes[" + std::to_string(i) + "]";
      if (!py::isinstance<py::dict>(keys[i]) || !keys[i].contains("t") || !keys[i].contains("xyz"))
        throw py::value_error(at + ": expected {t, xyz, rpy}");
      Keyframe& k = o.motion.keyframes.emplace_back();
      k.t = to_number(keys[i]["t"], at + ".t");
      k.xyz = to_vec3(keys[i]["xyz"], at + ".xyz");
      k.rpy = keys[i].contains("rpy") ? to_vec3(keys[i]["rpy"], at + ".rpy") : orientation;
      orientation = k.rpy;
    }
  }
  return o;
}

// ------------------------------------------------------------------ views

// The robot model of a simulation: kinematics in the world frame, of the
// scenario's tool, as the controller sees them.
struct ModelView {
  std::shared_ptr<const Simulation> sim;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  Frame tool;

  explicit ModelView(std::shared_ptr<const Simulation> s) : sim(std::move(s)) {
    const Scenario& scenario = sim->scenario();
    base = to_isometry(scenario.robot.base);
    tool = Frame{model().link_index(scenario.robot.tool.parent),
                 to_isometry({scenario.robot.tool.xyz, scenario.robot.tool.rpy})};
  }
  const RobotModel& model() const { return sim->model(); }

  // q as rows of dof() angles: (n,) -> 1 row, (N, n) -> N rows
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> rows(const Array& q) const {
    const int n = model().dof();
    const bool ok = (q.ndim() == 1 && q.shape(0) == n) || (q.ndim() == 2 && q.shape(1) == n);
    if (!ok)
      throw py::value_error("q: expected " + std::to_string(n) + " joint angles [rad] (shape (" + std::to_string(n) +
                            ",) or (N, " + std::to_string(n) + ")), got shape " +
                            shape_text(q));
    const Eigen::Index count = q.ndim() == 1 ? 1 : q.shape(0);
    return {q.data(), count, n};
  }

  py::object fk(const Array& q) const {
    const auto Q = rows(q);
    py::array_t<double> out({static_cast<py::ssize_t>(Q.rows()), py::ssize_t{4}, py::ssize_t{4}});
    double* o = out.mutable_data();
    Poses poses;
    for (Eigen::Index r = 0; r < Q.rows(); ++r, o += 16) {
      model().forward_kinematics(Q.row(r).transpose(), poses);
      Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>{o} = (base * model().frame_pose(poses, tool)).matrix();
    }
    if (q.ndim() == 1) return out[py::int_(0)];
    return out;
  }

  py::object link_poses(const Array& q) const {
    if (q.ndim() != 1) throw py::value_error("link_poses(q): expected one configuration, shape (n,)");
    const auto Q = rows(q);
    Poses poses;
    model().forward_kinematics(Q.row(0).transpose(), poses);
    py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{4}, py::ssize_t{4}});
    double* o = out.mutable_data();
    for (const auto& p : poses) {
      Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>{o} = (base * p).matrix();
      o += 16;
    }
    return out;
  }

  py::object jacobian(const Array& q) const {
    const auto Q = rows(q);
    const int n = model().dof();
    py::array_t<double> out({static_cast<py::ssize_t>(Q.rows()), py::ssize_t{6}, static_cast<py::ssize_t>(n)});
    double* o = out.mutable_data();
    Poses poses;
    Jacobian J;
    for (Eigen::Index r = 0; r < Q.rows(); ++r, o += 6 * n) {
      model().forward_kinematics(Q.row(r).transpose(), poses);
      model().jacobian(poses, tool.link, tool.offset.translation(), J);
      // root frame -> world, as the engine gives it to controllers
      J.topRows<3>() = base.linear() * J.topRows<3>();
      J.bottomRows<3>() = base.linear() * J.bottomRows<3>();
      Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(o, 6, n) = J;
    }
    if (q.ndim() == 1) return out[py::int_(0)];
    return out;
  }

  std::vector<std::string> link_names() const {
    std::vector<std::string> names;
    for (const Link& l : model().links()) names.push_back(l.name);
    return names;
  }
};

// ---------------------------------------------------------- model.ik (issue 15)
// The Panda's analytic IK (engine/planning/panda_ik.h) and the reachability
// report (engine/planning/reach.h) of a world-frame tool pose, for the
// simulation's robot, tool and obstacles (at their t = 0 poses).

// A pose as a 4x4 homogeneous matrix or as [x, y, z, roll, pitch, yaw] ([m], [rad]).
Eigen::Isometry3d pose_argument(const Array& pose) {
  if (pose.ndim() == 2 && pose.shape(0) == 4 && pose.shape(1) == 4) {
    const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> m(pose.data());
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = m.topLeftCorner<3, 3>();
    out.translation() = m.topRightCorner<3, 1>();
    const double orthogonality = (out.linear().transpose() * out.linear() - Eigen::Matrix3d::Identity()).norm();
    if (!m.allFinite() || !(orthogonality < 1e-6) || out.linear().determinant() < 0.0)
      throw py::value_error("pose: the 4x4 matrix's rotation is not a rotation (or a value is not finite)");
    return out;
  }
  if (pose.ndim() == 1 && pose.shape(0) == 6) {
    const double* v = pose.data();
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(v[i])) throw py::value_error("pose: not finite");
    return make_pose(Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5]));
  }
  throw py::value_error("pose: expected a 4x4 matrix or [x, y, z, roll, pitch, yaw], got shape " + shape_text(pose));
}

planning::IkOptions ik_options(int q7_samples, double limit_margin) {
  if (q7_samples < 1) throw py::value_error("q7_samples: expected at least 1");
  if (!(limit_margin >= 0.0) || !std::isfinite(limit_margin)) throw py::value_error("limit_margin: expected >= 0 [rad]");
  planning::IkOptions options;
  options.q7_samples = q7_samples;
  options.limit_margin = limit_margin;
  return options;
}

planning::CheckerOptions checker_options(const ModelView& v) {
  planning::CheckerOptions options;
  options.ground = v.sim->scenario().world.ground;
  return options;
}

// model.ik(pose, q7_samples, limit_margin, margin): (N, 7) solutions; with a
// margin, only those collision-free at it.
py::array_t<double> model_ik(const ModelView& v, const Array& pose, int q7_samples, double limit_margin,
                             const py::object& margin) {
  const Eigen::Isometry3d goal = pose_argument(pose);
  const planning::IkOptions options = ik_options(q7_samples, limit_margin);
  std::vector<planning::JointVector7> solutions;
  try {
    solutions = planning::PandaIk(v.model(), v.base, v.tool).solve(goal, options);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("ik: ") + e.what());
  }
  if (!margin.is_none()) {
    const double m = margin.cast<double>();
    if (!(m >= 0.0) || !std::isfinite(m)) throw py::value_error("margin: expected a clearance >= 0 [m]");
    planning::ArmChecker checker(v.model(), v.base, v.sim->obstacles(), checker_options(v));
    std::vector<planning::JointVector7> free;
    for (const planning::JointVector7& q : solutions)
      if (checker.config_free(Eigen::VectorXd(q), m)) free.push_back(q);
    solutions = std::move(free);
  }
  py::array_t<double> out({static_cast<py::ssize_t>(solutions.size()), py::ssize_t{7}});
  double* o = out.mutable_data();
  for (const planning::JointVector7& q : solutions) o = std::copy(q.data(), q.data() + 7, o);
  return out;
}

// model.reach(pose, margin, q7_samples, limit_margin): what `vsnet reach` prints, as a dict.
py::dict model_reach(const ModelView& v, const Array& pose, double margin, int q7_samples, double limit_margin) {
  if (!(margin >= 0.0) || !std::isfinite(margin)) throw py::value_error("margin: expected a clearance >= 0 [m]");
  planning::ReachOptions options;
  options.ik = ik_options(q7_samples, limit_margin);
  options.margin = margin;
  options.checker = checker_options(v);
  planning::ReachReport report;
  try {
    report = planning::reach(v.model(), v.base, v.tool, v.sim->obstacles(), pose_argument(pose), options);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("reach: ") + e.what());
  }
  py::list solutions;
  for (const planning::ReachSolution& s : report.solutions)
    solutions.append(py::dict("q"_a = Eigen::VectorXd(s.q), "free"_a = s.free, "clearance_m"_a = s.clearance_m,
                              "nearest"_a = s.nearest));
  return py::dict("reachable"_a = report.reachable(), "collision_free"_a = report.collision_free(),
                  "free_count"_a = report.free_count, "margin_m"_a = report.margin,
                  "verdict"_a = report.verdict(options.ik), "solutions"_a = solutions);
}

// points as rows of 3: (3,) -> 1 row, (N, 3) -> N rows
Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> points(const Array& p, const char* what) {
  const bool ok = (p.ndim() == 1 && p.shape(0) == 3) || (p.ndim() == 2 && p.shape(1) == 3);
  if (!ok)
    throw py::value_error(std::string(what) + ": expected points [m] of shape (3,) or (N, 3), got shape " +
                          shape_text(p));
  return {p.data(), p.ndim() == 1 ? 1 : p.shape(0), 3};
}

template <class F>
py::object per_point_scalar(const Array& p, const char* what, F f) {
  const auto P = points(p, what);
  if (p.ndim() == 1) return py::float_(f(Eigen::Vector3d(P.row(0).transpose())));
  py::array_t<double> out(P.rows());
  double* o = out.mutable_data();
  for (Eigen::Index i = 0; i < P.rows(); ++i) o[i] = f(Eigen::Vector3d(P.row(i).transpose()));
  return out;
}

template <class F>
py::object per_point_vector(const Array& p, const char* what, F f) {
  const auto P = points(p, what);
  py::array_t<double> out({static_cast<py::ssize_t>(P.rows()), py::ssize_t{3}});
  double* o = out.mutable_data();
  for (Eigen::Index i = 0; i < P.rows(); ++i, o += 3)
    Eigen::Map<Eigen::Vector3d>{o} = f(Eigen::Vector3d(P.row(i).transpose()));
  if (p.ndim() == 1) return out[py::int_(0)];
  return out;
}

// arc lengths: a scalar -> (3,), an array (N,) -> (N, 3)
template <class F>
py::object per_arc(const Array& s, F f) {
  if (s.ndim() > 1) throw py::value_error("s: expected an arc length [m] or a 1-D array of them");
  const py::ssize_t n = s.ndim() == 0 ? 1 : s.shape(0);
  py::array_t<double> out({n, py::ssize_t{3}});
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i, o += 3) Eigen::Map<Eigen::Vector3d>{o} = f(s.data()[i]);
  if (s.ndim() == 0) return out[py::int_(0)];
  return out;
}

Eigen::Vector3d translation(const Eigen::Isometry3d& pose) { return pose.translation(); }
Eigen::Vector4d quaternion(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  return {q.w(), q.x(), q.y(), q.z()};
}

std::string vec_text(const Eigen::VectorXd& v) {
  std::string s = "[";
  char buf[32];
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.4g", i ? ", " : "", v[i]);
    s += buf;
  }
  return s + "]";
}

// The module's attributes and its exceptions.
void bind_errors(py::module_& m) {
  m.attr("__version__") = VSNET_VERSION;
  m.attr("PLUGIN_API_VERSION") = kPluginApiVersion;

  // errors carry the CLI's messages ("FILE:LINE:COL: key.path: expected ..., got ...")
  // (module-local translators: other extensions in the process keep theirs)
  py::register_local_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  py::register_local_exception<PluginError>(m, "PluginError", PyExc_ValueError);
  py::register_local_exception<ParamError>(m, "ParamError", PyExc_ValueError);
  py::register_local_exception<ModelError>(m, "ModelError", PyExc_ValueError);
  py::register_local_exception<TraceError>(m, "TraceError", PyExc_ValueError);

}

// The scenario: load, parse, variants, the effective YAML.
void bind_scenario(py::module_& m) {
  py::class_<Scenario>(m, "Scenario", "A scenario file as loaded and validated by `vsnet run`.")
      .def_static(
          "load",
          [](const py::object& path, const py::object& variant, const py::object& set) {
            return load_scenario(fspath(path), variant_arg(variant), set_args(set));
          },
          "path"_a, "variant"_a = py::none(), "set"_a = py::none(),
          "Loads a scenario file; `variant` names one of its variants, `set` is a dict\n"
          "{\"pipeline.controller.params.mu\": 0.01} or a list of \"key.path=value\" (like --set).\n"
          "Raises ScenarioError with the CLI's message.")
      .def_static(
          "parse",
          [](const std::string& text, const py::object& source_path, const py::object& variant,
             const py::object& set) {
            return parse_scenario(text, fspath(source_path), variant_arg(variant), set_args(set));
          },
          "text"_a, "source_path"_a = "<string>.yaml", "variant"_a = py::none(), "set"_a = py::none(),
          "As load(), from YAML text; relative paths resolve against source_path's folder.")
      .def("to_yaml", [](const Scenario& s) { return to_yaml(s); },
           "The effective scenario (defaults filled in), as `vsnet run` writes it.")
      .def("copy", [](const Scenario& s) { return Scenario(s); })
      .def("__copy__", [](const Scenario& s) { return Scenario(s); })
      .def("__deepcopy__", [](const Scenario& s, py::dict) { return Scenario(s); })
      .def_readonly("name", &Scenario::name)
      .def_readonly("description", &Scenario::description)
      .def_readonly("variant", &Scenario::variant)
      .def_readonly("variants", &Scenario::variant_names, "the file's variants (\"base\" not listed)")
      .def_readonly("source_path", &Scenario::source_path)
      .def_property_readonly("initial_q", [](const Scenario& s) { return s.robot.initial_q; })
      .def_property_readonly("dt", [](const Scenario& s) { return s.sim.dt; })
      .def_property_readonly("obstacles",
                             [](const Scenario& s) {
                               py::list l;
                               for (const auto& o : s.world.obstacles) l.append(to_dict(o));
                               return l;
                             })
      .def_property_readonly("plugins",
                             [](const Scenario& s) {
                               py::dict d;
                               for (Stage stage : kStages) d[to_string(stage)] = s.pipeline[stage].plugin;
                               return d;
                             })
      .def("__repr__", [](const Scenario& s) {
        return "<vsnet.Scenario " + s.name + " [" + s.variant + "] from " + s.source_path + ">";
      });

}

// The plugin registry.
void bind_plugins(py::module_& m) {
  py::class_<PluginRegistry, std::shared_ptr<PluginRegistry>>(m, "Registry",
                                                              "The plugins found on the search path.")
      .def(py::init([](const std::vector<std::string>& plugin_path) {
             return std::make_shared<PluginRegistry>(PluginRegistry::default_search_path(plugin_path));
           }),
           "plugin_path"_a = std::vector<std::string>{},
           "Searches plugin_path (like --plugin-path), then $VSNET_PLUGIN_PATH, then the built-in folder.")
      .def("json", [](const PluginRegistry& r) { return to_json(r); }, "`vsnet plugins --json`")
      .def("text", [](const PluginRegistry& r) { return to_text(r); }, "`vsnet plugins`")
      .def_property_readonly("search_dirs", &PluginRegistry::search_dirs)
      .def_property_readonly("diagnostics", &PluginRegistry::diagnostics);

}

// What the stages exchange, as a Python stage sees it.
void bind_stage_data(py::module_& m) {
  py::class_<Limits, std::shared_ptr<Limits>>(m, "Limits", "Joint limits, one entry per joint.")
      .def_readonly("lower", &Limits::lower, "[rad]")
      .def_readonly("upper", &Limits::upper, "[rad]")
      .def_readonly("velocity", &Limits::velocity, "[rad/s]")
      .def_readonly("acceleration", &Limits::acceleration, "[rad/s^2]")
      .def_readonly("jerk", &Limits::jerk, "[rad/s^3]")
      .def_readonly("effort", &Limits::effort, "[Nm]");

  py::class_<Reference>(m, "Reference", "What guidance gives the controller: the tool's reference twist.")
      .def(py::init([](const Eigen::Vector3d& v_ref, const Eigen::Vector3d& w_ref, double s_star, double progress,
                       const Eigen::Vector3d& cross_track) {
             return Reference{v_ref, w_ref, s_star, progress, cross_track, {}, {}};
           }),
           "v_ref"_a = Eigen::Vector3d::Zero(), "w_ref"_a = Eigen::Vector3d::Zero(), "s_star"_a = 0.0,
           "progress"_a = 0.0, "cross_track"_a = Eigen::Vector3d::Zero())
      .def_readwrite("v_ref", &Reference::v_ref, "[m/s] world")
      .def_readwrite("w_ref", &Reference::w_ref, "[rad/s] world")
      .def_readwrite("s_star", &Reference::s_star, "[m] arc length of the closest curve point")
      .def_readwrite("progress", &Reference::progress, "s_star / length")
      .def_readwrite("cross_track", &Reference::cross_track, "[m] from the tool to C(s_star)")
      .def_readwrite("q_ref", &Reference::q_ref, "[rad] optional joint reference, n entries or empty")
      .def_readwrite("dq_ref", &Reference::dq_ref, "[rad/s] optional joint velocity reference, n entries or empty")
      .def("__repr__", [](const Reference& r) {
        return "<vsnet.Reference v_ref=" + vec_text(r.v_ref) + " w_ref=" + vec_text(r.w_ref) +
               " s_star=" + std::to_string(r.s_star) + ">";
      });

  py::class_<StageState>(m, "RobotState", "The robot as a Python controller or guidance sees it in one tick.")
      .def_property_readonly("t", [](const StageState& s) { return s.robot.t; }, "[s]")
      .def_property_readonly("q", [](const StageState& s) { return s.robot.q; }, "[rad] measured")
      .def_property_readonly("dq", [](const StageState& s) { return s.robot.dq; }, "[rad/s] measured")
      .def_property_readonly("dq_cmd_prev", [](const StageState& s) { return s.robot.dq_cmd_prev; }, "[rad/s]")
      .def_property_readonly("dq_cmd_prevprev", [](const StageState& s) { return s.robot.dq_cmd_prevprev; })
      .def_property_readonly("tool", [](const StageState& s) { return Eigen::Matrix4d(s.robot.tool.matrix()); },
                             "4x4 tool pose, world")
      .def_property_readonly("tool_position", [](const StageState& s) { return translation(s.robot.tool); })
      .def_property_readonly("tool_quaternion", [](const StageState& s) { return quaternion(s.robot.tool); },
                             "(w, x, y, z)")
      .def_property_readonly("tool_linear_velocity", [](const StageState& s) { return s.robot.tool_linear_velocity; })
      .def_property_readonly("tool_angular_velocity", [](const StageState& s) { return s.robot.tool_angular_velocity; })
      .def_property_readonly("J", [](const StageState& s) { return s.J; },
                             "6 x n tool Jacobian, world, rows linear then angular (controllers only)")
      .def_property_readonly("dt", [](const StageState& s) { return s.dt; }, "[s] control period")
      .def_property_readonly("limits", [](const StageState& s) { return s.limits; });

}

// The monitors' findings and the state snapshot.
void bind_monitors(py::module_& m) {
  py::class_<Contact>(m, "Contact")
      .def_readonly("t", &Contact::t)
      .def_readonly("link", &Contact::link)
      .def_readonly("obstacle", &Contact::obstacle)
      .def_readonly("depth", &Contact::depth, "[m] > 0")
      .def_readonly("self", &Contact::self)
      .def_readonly("position", &Contact::position, "[m] world")
      .def("__repr__", [](const Contact& c) {
        return "<vsnet.Contact " + c.link + " / " + c.obstacle + " depth " + std::to_string(c.depth) + " m>";
      });

  py::class_<Clearance>(m, "Clearance")
      .def_readonly("distance", &Clearance::distance, "[m] signed")
      .def_readonly("link", &Clearance::link)
      .def_readonly("obstacle", &Clearance::obstacle)
      .def_readonly("point_robot", &Clearance::point_robot)
      .def_readonly("point_obstacle", &Clearance::point_obstacle)
      .def("__repr__", [](const Clearance& c) {
        return "<vsnet.Clearance " + std::to_string(c.distance) + " m " + c.link + " / " + c.obstacle + ">";
      });

  py::class_<SimState>(m, "State", "A snapshot of a simulation after its last tick.")
      .def_readonly("t", &SimState::t, "[s]")
      .def_readonly("task_index", &SimState::task_index)
      .def_readonly("q", &SimState::q, "[rad]")
      .def_readonly("dq", &SimState::dq, "[rad/s]")
      .def_readonly("command", &SimState::command, "[rad/s] the last joint velocity command")
      .def_readonly("tool", &SimState::tool, "4x4 tool pose, world")
      .def_property_readonly("tool_position", [](const SimState& s) { return Eigen::Vector3d(s.tool.block<3, 1>(0, 3)); })
      .def_property_readonly("tool_quaternion",
                             [](const SimState& s) {
                               const Eigen::Quaterniond q(Eigen::Matrix3d(s.tool.block<3, 3>(0, 0)));
                               return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
                             },
                             "(w, x, y, z)")
      .def_readonly("tool_linear_velocity", &SimState::tool_linear_velocity)
      .def_readonly("tool_angular_velocity", &SimState::tool_angular_velocity)
      .def_readonly("reference", &SimState::reference)
      .def_property_readonly("s_star", [](const SimState& s) { return s.reference.s_star; }, "[m]")
      .def_property_readonly("progress", [](const SimState& s) { return s.reference.progress; })
      .def_property_readonly("cross_track", [](const SimState& s) { return s.reference.cross_track; }, "[m] vector")
      .def_property_readonly("cross_track_m", [](const SimState& s) { return s.reference.cross_track.norm(); })
      .def_readonly("clearance", &SimState::clearance)
      .def_readonly("contacts", &SimState::contacts)
      .def("__repr__", [](const SimState& s) {
        return "<vsnet.State t=" + std::to_string(s.t) + " q=" + vec_text(s.q) + " clearance " +
               std::to_string(s.clearance.distance) + " m, " + std::to_string(s.contacts.size()) + " contacts>";
      });

}

// Live views of a simulation: curve, field, model.
void bind_views(py::module_& m) {
  py::class_<CurveView>(m, "Curve", "The current trajectory curve, by arc length s [m].")
      .def_property_readonly("length", [](const CurveView& c) { return c.get().length(); }, "[m]")
      .def("position", [](const CurveView& c, const Array& s) {
             const Curve& curve = c.get();
             return per_arc(s, [&](double a) { return curve.position(a); });
           }, "s"_a, "C(s) [m]: s scalar -> (3,), s (N,) -> (N, 3)")
      .def("tangent", [](const CurveView& c, const Array& s) {
             const Curve& curve = c.get();
             return per_arc(s, [&](double a) { return curve.tangent(a); });
           }, "s"_a)
      .def("second_derivative", [](const CurveView& c, const Array& s) {
             const Curve& curve = c.get();
             return per_arc(s, [&](double a) { return curve.second_derivative(a); });
           }, "s"_a)
      .def("closest", [](const CurveView& c, const Array& p, double hint) {
             const Curve& curve = c.get();
             return per_point_scalar(p, "closest(p)", [&](const Eigen::Vector3d& x) { return curve.closest(x, hint); });
           }, "p"_a, "hint"_a = std::numeric_limits<double>::quiet_NaN(),
           "arc length of the closest curve point; hint = the previous answer (NaN: global)")
      .def("sample", [](const CurveView& c, int n) {
             const Curve& curve = c.get();
             if (n < 2) throw py::value_error("sample(n): n must be >= 2");
             Eigen::MatrixXd out(n, 3);
             for (int i = 0; i < n; ++i) out.row(i) = curve.position(curve.length() * i / (n - 1)).transpose();
             return out;
           }, "n"_a = 200, "n points evenly spaced in arc length, (n, 3) [m]");

  py::class_<FieldView>(m, "DistanceField", "The planner's distance field (squared EDT of the voxel grid).")
      .def("distance", [](const FieldView& f, const Array& p) {
             const DistanceField& field = f.get();
             return per_point_scalar(p, "distance(points)", [&](const Eigen::Vector3d& x) { return field.distance(x); });
           }, "points"_a, "[m] to the nearest occupied voxel: (3,) -> float, (N, 3) -> (N,)")
      .def("gradient", [](const FieldView& f, const Array& p) {
             const DistanceField& field = f.get();
             return per_point_vector(p, "gradient(points)", [&](const Eigen::Vector3d& x) { return field.gradient(x); });
           }, "points"_a, "(3,) -> (3,), (N, 3) -> (N, 3)")
      .def_property_readonly("voxel_size", [](const FieldView& f) { return f.get().grid().voxel_size(); })
      .def_property_readonly("origin", [](const FieldView& f) { return f.get().grid().origin(); })
      .def_property_readonly("dims", [](const FieldView& f) { return Eigen::Vector3i(f.get().grid().dims()); });

  py::class_<ModelView>(m, "RobotModel", "The robot's kinematics, world frame, for the scenario's tool.")
      .def_property_readonly("name", [](const ModelView& v) { return v.model().name(); })
      .def_property_readonly("dof", [](const ModelView& v) { return v.model().dof(); })
      .def_property_readonly("joint_names", [](const ModelView& v) { return v.model().joint_names(); })
      .def_property_readonly("link_names", &ModelView::link_names)
      .def_property_readonly("limits", [](const ModelView& v) { return make_limits(v.model().limits()); })
      .def("fk", &ModelView::fk, "q"_a, "tool pose 4x4 [m]: q (n,) -> (4, 4), (N, n) -> (N, 4, 4)")
      .def("jacobian", &ModelView::jacobian, "q"_a, "tool Jacobian: q (n,) -> (6, n), (N, n) -> (N, 6, n)")
      .def("link_poses", &ModelView::link_poses, "q"_a, "every link's pose, (L, 4, 4), order of link_names")
      // model.ik / model.reach (issue 15)
      .def("ik", &model_ik, "pose"_a, "q7_samples"_a = 32, "limit_margin"_a = 0.02, "margin"_a = py::none(),
           "the Panda's IK of a world tool pose (4x4, or [x, y, z, roll, pitch, yaw]): every solution, q7 swept "
           "over q7_samples values, within the joint limits less limit_margin [rad], as (N, 7); with margin [m], "
           "only those collision-free at it (obstacles at t = 0, ground, self pairs)")
      .def("reach", &model_reach, "pose"_a, "margin"_a = 0.002, "q7_samples"_a = 32, "limit_margin"_a = 0.02,
           "`vsnet reach` for one pose: {reachable, collision_free, free_count, margin_m, verdict, solutions: "
           "[{q, free, clearance_m, nearest}]}, free solutions first, then by clearance");

}

// The steppable simulation.
void bind_simulation(py::module_& m) {
  py::class_<ScriptSimulation>(m, "_Simulation")
      .def(py::init([](const Scenario& scenario, std::shared_ptr<PluginRegistry> registry, py::object controller,
                       py::object guidance, const std::string& out_dir, bool write_trace, bool record) {
             SimOptions options{out_dir, write_trace, record};
             return std::make_unique<ScriptSimulation>(scenario, std::move(registry), std::move(controller),
                                                       std::move(guidance), options);
           }),
           "scenario"_a, "registry"_a, "controller"_a = py::none(), "guidance"_a = py::none(), "out_dir"_a = "",
           "write_trace"_a = true, "record"_a = true)
      .def("plan", &ScriptSimulation::plan)
      .def("step", &ScriptSimulation::step, "n"_a = 1)
      .def("run_to_end", &ScriptSimulation::run_to_end)
      .def("replan", &ScriptSimulation::replan)
      .def_property_readonly("done", &ScriptSimulation::done)
      .def_property_readonly("status", &ScriptSimulation::status)
      .def_property_readonly("time", &ScriptSimulation::time)
      .def_property_readonly("state", &ScriptSimulation::state)
      .def_property_readonly("reference", &ScriptSimulation::reference)
      .def_property_readonly("waypoints", &ScriptSimulation::waypoints)
      .def_property_readonly("curve", [](const ScriptSimulation& s) -> py::object {
        if (s.engine()->curve() == nullptr) return py::none();
        return py::cast(s.curve());
      })
      .def_property_readonly("field", [](const ScriptSimulation& s) -> py::object {
        if (!s.has_field()) return py::none();
        return py::cast(s.field());
      })
      .def_property_readonly("model", [](const ScriptSimulation& s) { return ModelView(s.engine()); })
      .def_property_readonly("scenario", &ScriptSimulation::scenario, py::return_value_policy::copy)
      .def("result_json", &ScriptSimulation::result_json)
      .def("segments", [](const ScriptSimulation& s) {
        py::list l;
        for (const auto& seg : s.segments())
          l.append(py::make_tuple(seg.result_json, seg.done, seg.replanned_at));
        return l;
      })
      .def("trace", &ScriptSimulation::trace)
      .def_property_readonly("trace_columns", &ScriptSimulation::trace_columns)
      .def("obstacles", [](const ScriptSimulation& s) {
        py::list l;
        for (const auto& o : s.obstacles()) l.append(to_dict(o));
        return l;
      })
      .def("set_obstacles", [](ScriptSimulation& s, const py::list& items) {
        std::vector<ObstacleConfig> obstacles;
        for (std::size_t i = 0; i < items.size(); ++i)
          obstacles.push_back(obstacle_from_dict(items[i], "world.obstacles[" + std::to_string(i) + "]"));
        s.set_obstacles(std::move(obstacles));
      })
      .def_property_readonly("world_changed", &ScriptSimulation::world_changed);
}

}  // namespace

void bind(py::module_& m) {
  bind_errors(m);
  bind_scenario(m);
  bind_plugins(m);
  bind_stage_data(m);
  bind_limit_shaping(m);
  bind_monitors(m);
  bind_views(m);
  bind_simulation(m);
}

}  // namespace vsnet::python

PYBIND11_MODULE(_vsnet, m) {
  m.doc() = "vsnet engine bindings; use the `vsnet` package, not this module";
  vsnet::python::bind(m);
}
