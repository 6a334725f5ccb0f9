#include "relaxed_bspline.h"

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamSpec kParams[] = {
    {.name = "window", .type = ParamType::Number, .default_value = "0.1", .unit = "m",
     .min = 0.0, .max = kInf,
     .doc = "the warm-started closest-point search stays this far either side of the hint"},
    {.name = "relock_distance", .type = ParamType::Number, .default_value = "0.05", .unit = "m",
     .min = 0.0, .max = kInf,
     .doc = "jump to a point outside the window only when it is closer by this much"},
    {.name = "subdivisions", .type = ParamType::Integer, .default_value = "4", .unit = "",
     .min = 1, .max = 64, .doc = "arc-length table knots per segment"},
};

RelaxedBSplineCurve::Options options_from(const Params& params) {
  RelaxedBSplineCurve::Options o;
  o.window = params.number("window");
  o.relock_distance = params.number("relock_distance");
  o.subdivisions = params.integer("subdivisions");
  return o;
}

}  // namespace

RelaxedBSpline::RelaxedBSpline(const Params& params) : curve_(options_from(params)) {}

PlanStatus RelaxedBSpline::build(const Path& path) {
  return curve_.assign(path.waypoints) ? PlanStatus::Ok : PlanStatus::InvalidInput;
}

static constexpr PluginInfo kInfo = make_plugin_info<RelaxedBSpline>(
    "relaxed_bspline", "1.0.0",
    "relaxed cubic B-spline over the waypoints (C2, arc length); warm-started closest point",
    kParams);

}  // namespace vsnet::plugins

VSNET_PLUGIN(vsnet::plugins::kInfo)
