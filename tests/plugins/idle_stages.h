#pragma once
// Stages that do nothing, for the test plugins whose point is their
// PluginInfo (a bad default, a duplicate name, a mismatched API version or
// info size): the registry refuses or shadows them before they would run.
#include "vsnet/plugin/plugin_api.h"

namespace idle_stages {

struct Planner : vsnet::Planner {
  explicit Planner(const vsnet::Params&) {}
  vsnet::PlanStatus plan(const vsnet::PlannerInput&, vsnet::Path&) override { return vsnet::PlanStatus::NoPath; }
};

struct Guidance : vsnet::Guidance {
  explicit Guidance(const vsnet::Params&) {}
  void reset() override {}
  vsnet::GuidanceStatus update(const vsnet::GuidanceInput&, vsnet::GuidanceOutput&) override {
    return vsnet::GuidanceStatus::Ok;
  }
};

struct Controller : vsnet::Controller {
  explicit Controller(const vsnet::Params&) {}
  void reset() override {}
  vsnet::ControlStatus update(const vsnet::ControllerInput&, vsnet::ControllerOutput&) override {
    return vsnet::ControlStatus::Failed;
  }
};

}  // namespace idle_stages
