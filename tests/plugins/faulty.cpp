// Plugins that load fine but misbehave at run time, for the runner's fault
// handling: a controller that returns NaN after a while, a planner that throws.
#include <csignal>
#include <limits>
#include <stdexcept>
#include <thread>

#include "vsnet/plugin/plugin_api.h"

namespace {

#if defined(FAULTY_NAN_CONTROLLER)
struct NanController : vsnet::Controller {
  explicit NanController(const vsnet::Params& params) : after_(params.integer("after_ticks")) {}
  void reset() override { ticks_ = 0; }
  vsnet::ControlStatus update(const vsnet::ControllerInput&, vsnet::ControllerOutput& out) override {
    Eigen::VectorXd& dq_cmd = out.dq_cmd;
    dq_cmd.setZero();
    if (++ticks_ > after_) dq_cmd[0] = std::numeric_limits<double>::quiet_NaN();
    return vsnet::ControlStatus::Ok;
  }
  int after_ = 0, ticks_ = 0;
};
constexpr vsnet::ParamSpec kParams[] = {
    {.name = "after_ticks", .type = vsnet::ParamType::Integer, .default_value = "50", .min = 0,
     .doc = "ticks of zero command before the NaN"},
};
constexpr vsnet::PluginInfo kInfo = vsnet::make_plugin_info<NanController>(
    "nan_controller", "0.0.1", "test: returns NaN after a few ticks", kParams);
#elif defined(FAULTY_CRASHING_CONTROLLER) || defined(FAULTY_HANGING_CONTROLLER)
// A crash or a hang must lose only its own case in `vsnet compare`.
struct Misbehaving : vsnet::Controller {
  explicit Misbehaving(const vsnet::Params&) {}
  void reset() override {}
  vsnet::ControlStatus update(const vsnet::ControllerInput&, vsnet::ControllerOutput&) override {
#if defined(FAULTY_CRASHING_CONTROLLER)
    std::raise(SIGSEGV);
#else
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
#endif
    return vsnet::ControlStatus::Failed;
  }
};
#if defined(FAULTY_CRASHING_CONTROLLER)
constexpr vsnet::PluginInfo kInfo = vsnet::make_plugin_info<Misbehaving>(
    "crashing_controller", "0.0.1", "test: segfaults on its first update");
#else
constexpr vsnet::PluginInfo kInfo = vsnet::make_plugin_info<Misbehaving>(
    "hanging_controller", "0.0.1", "test: never returns from update");
#endif
#else
struct ThrowingPlanner : vsnet::Planner {
  explicit ThrowingPlanner(const vsnet::Params&) {}
  vsnet::PlanStatus plan(const vsnet::PlannerInput&, vsnet::Path&) override {
    throw std::runtime_error("out of cheese");
  }
};
constexpr vsnet::PluginInfo kInfo = vsnet::make_plugin_info<ThrowingPlanner>(
    "throwing_planner", "0.0.1", "test: plan() throws");
#endif

}  // namespace

VSNET_PLUGIN(kInfo)
