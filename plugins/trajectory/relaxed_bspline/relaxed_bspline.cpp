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
  return build_from_tool_waypoints(curve_, input, out);
}

VSNET_DEFINE_PLUGIN(RelaxedBSpline, "relaxed_bspline", "1.0.0",
    "relaxed cubic B-spline over the waypoints (C2, arc length); warm-started closest point", kParams)

}  // namespace vsnet::plugins
