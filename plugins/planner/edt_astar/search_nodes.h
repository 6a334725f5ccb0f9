#pragma once
// A* node records (g, parent, closed) stored sparsely: the grid is cut into
// 8 x 8 x 8 voxel blocks and a block's records exist only once the search
// touches the block. Starting a search costs O(1) (a generation stamp), and
// the memory and initialisation a search pays grow with the region it
// explores, not with the map. Blocks are pooled and reused across searches
// and plans; a reused record is fresh unless its stamp is the current one.

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace vsnet::plugins {

class SearchNodes {
 public:
  struct Node {
    double g;              // [s] cost from the leg's start
    std::int32_t parent;   // linear voxel index of the predecessor, -1 at the start
    std::uint32_t tag;     // (stamp << 1) | closed; fresh unless tag >> 1 == the current stamp
  };

  /// Starts a search on a grid of `dims` voxels: every node is fresh.
  void begin(const Eigen::Vector3i& dims) {
    if (dims != dims_) {
      dims_ = dims;
      blocks_x_ = (dims.x() + kEdge - 1) / kEdge;
      blocks_xy_ = blocks_x_ * ((dims.y() + kEdge - 1) / kEdge);
      const auto blocks = static_cast<std::size_t>(blocks_xy_) * ((dims.z() + kEdge - 1) / kEdge);
      block_of_.assign(blocks, nullptr);
      block_stamp_.assign(blocks, 0);
    }
    used_ = 0;
    if (++stamp_ >= kStampWrap) {  // wrapped: forget every old stamp
      std::fill(block_stamp_.begin(), block_stamp_.end(), 0);
      for (auto& block : pool_)
        for (Node& n : *block) n.tag = 0;
      stamp_ = 1;
    }
  }

  /// The record of voxel v, inside the grid; stable until begin().
  Node& at(const Eigen::Vector3i& v) {
    const int x = v.x(), y = v.y(), z = v.z();
    const std::int64_t b = (x >> kShift) + std::int64_t(blocks_x_) * (y >> kShift) +
                           std::int64_t(blocks_xy_) * (z >> kShift);
    if (block_stamp_[b] != stamp_) {
      block_stamp_[b] = stamp_;
      if (used_ == pool_.size()) pool_.push_back(std::make_unique<Block>());  // zeroed: tag 0 is never current
      block_of_[b] = pool_[used_++].get();
    }
    return (*block_of_[b])[(x & kMask) | ((y & kMask) << kShift) | ((z & kMask) << (2 * kShift))];
  }

  bool fresh(const Node& n) const { return (n.tag >> 1) != stamp_; }
  static bool closed(const Node& n) { return (n.tag & 1u) != 0; }
  /// Opens n (fresh, or open with a worse g) with cost g from parent.
  void open(Node& n, double g, std::int32_t parent) const {
    n.g = g;
    n.parent = parent;
    n.tag = stamp_ << 1;
  }
  static void close(Node& n) { n.tag |= 1u; }

  /// Blocks touched by the current search (for tests and benchmarks).
  std::size_t blocks_used() const { return used_; }
  static constexpr int kEdge = 8;

 private:
  static constexpr int kShift = 3, kMask = kEdge - 1;
  static constexpr std::uint32_t kStampWrap = 1u << 31;  // the stamp has 31 bits in a tag
  using Block = std::array<Node, kEdge * kEdge * kEdge>;

  Eigen::Vector3i dims_{0, 0, 0};
  int blocks_x_ = 0, blocks_xy_ = 0;
  std::vector<Block*> block_of_;             // per block: its records, valid when its stamp is current
  std::vector<std::uint32_t> block_stamp_;   // per block
  std::vector<std::unique_ptr<Block>> pool_; // records of every block ever touched, reused
  std::size_t used_ = 0;                     // pool blocks handed out in this search
  std::uint32_t stamp_ = 0;
};

}  // namespace vsnet::plugins
