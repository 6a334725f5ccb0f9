// URDF loading: urdfdom and TinyXML behind vsnet's checks.
#include "fuzz_input.h"
#include "vsnet/model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const vsnet::RobotModel model = vsnet::RobotModel::parse_urdf(fuzz::text(data, size), "fuzz.urdf");
    // whatever loads must be usable: kinematics at zero
    model.forward_kinematics(Eigen::VectorXd::Zero(model.dof()));
  } catch (const vsnet::ModelError&) {
  }
  return 0;
}
