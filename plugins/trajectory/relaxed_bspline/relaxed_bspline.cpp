#include "relaxed_bspline.h"

namespace vsnet::plugins {

namespace {

constexpr ParamSpec kParams[] = {
    params::kWindow,
    params::kRelockDistance,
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

PlanStatus RelaxedBSpline::build(const TrajectoryInput& input, TrajectoryOutput& out) {
  if (!curve_.assign(input.path.waypoints)) {
    out.reason = "the tool waypoints define no curve (this trajectory reads no joint waypoints)";
    return PlanStatus::InvalidInput;
  }
  out.curve = &curve_;
  return PlanStatus::Ok;
}

static constexpr PluginInfo kInfo = make_plugin_info<RelaxedBSpline>(
    "relaxed_bspline", "1.0.0",
    "relaxed cubic B-spline over the waypoints (C2, arc length); warm-started closest point",
    kParams);

}  // namespace vsnet::plugins

VSNET_PLUGIN(vsnet::plugins::kInfo)
