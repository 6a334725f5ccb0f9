#include "vsnet/world/obstacle.h"

#include <fstream>
#include <memory>
#include <stdexcept>

#include <octomap/OcTree.h>

namespace vsnet {

std::vector<Shape> load_octomap_boxes(const std::string& bt_path) {
  std::ifstream file(bt_path, std::ios::binary);
  if (!file) throw std::runtime_error(bt_path + ": cannot open the OctoMap file");
  // readBinary wants to know the resolution first; 0.1 is replaced by the
  // file's header, so any positive value will do
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  if (!tree->readBinary(file))
    throw std::runtime_error(bt_path + ": not a valid binary OctoMap (.bt) file");
  std::vector<Shape> boxes;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const double size = it.getSize();  // [m] leaf edge
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(it.getX(), it.getY(), it.getZ());
    boxes.push_back(Shape::box(Eigen::Vector3d::Constant(size), pose));
  }
  return boxes;
}

}  // namespace vsnet
