// OctoMap .bt files: vsnet's structural check, and on what it accepts, OctoMap
// itself must read the same tree (node and occupied-voxel counts agree).
#include <sstream>

#include <octomap/OcTree.h>

#include "fuzz_input.h"
#include "vsnet/world/obstacle.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = fuzz::text(data, size);
  vsnet::OctomapSummary summary;
  try {
    summary = vsnet::check_octomap_bytes(bytes, "fuzz.bt");
  } catch (const std::runtime_error&) {
    return 0;
  }
  octomap::OcTree tree(summary.resolution);
  std::istringstream in(bytes);
  if (!tree.readBinary(in)) __builtin_trap();  // accepted by us, refused by OctoMap
  std::uint64_t occupied = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) occupied += tree.isNodeOccupied(*it);
  if (tree.size() != summary.nodes || occupied != summary.occupied_leaves) __builtin_trap();
  return 0;
}
