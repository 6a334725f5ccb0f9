#pragma once
// Planner "edt_astar" (thesis 4.1, 4.1.1, 6.1): A* on the 26-connected voxel
// graph of the distance field with the time cost of eq. 4.1-4.2, leg by leg
// through the via points to the approach point A, then straight into the
// goal; staircase waypoints pulled straight by line-of-sight checks against
// the field (the flaw of the thesis's Figure 5.17).

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "search_nodes.h"
#include "vsnet/plugin/plugin_api.h"
#include "vsnet/world/distance_field.h"

namespace vsnet::plugins {

class EdtAstar : public Planner {
 public:
  explicit EdtAstar(const Params& params);
  PlanStatus plan(const PlannerInput& input, Path& out) override;

  /// Why the last plan() failed ("" after Ok): which point, and what.
  const std::string& reason() const { return reason_; }
  /// Nodes expanded by the last plan(), all legs (for benchmarks).
  std::int64_t expanded() const { return expanded_; }
  /// [s] the A* cost of the last plan's legs (eq. 4.1-4.2 without h).
  double cost() const { return cost_; }

 private:
  enum class Heuristic { Octile, Euclidean };
  struct OpenEntry {
    double f;
    std::int64_t node;
    bool operator<(const OpenEntry& o) const { return f > o.f; }  // min-heap
  };

  // One A* leg between two voxels; appends the voxel path (both ends
  // included) to `cells`. NoPath with reason_ when unreachable or late.
  PlanStatus search(const DistanceField& field, std::int64_t from, std::int64_t to,
                    std::vector<std::int64_t>& cells);
  // [voxel edges] the heuristic's grid distance from v to goal (octile or Euclidean)
  double grid_distance(const Eigen::Vector3i& v, const Eigen::Vector3i& goal) const;
  // Whether the straight segment a-b keeps min_clearance in the field.
  bool clear(const DistanceField& field, const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  // Checks a leg end point; InvalidInput with reason_ when it is unusable.
  PlanStatus check_point(const DistanceField& field, const Eigen::Vector3d& p, const char* what,
                         bool need_clearance);
  void prepare(const DistanceField& field);

  // parameters
  double K_;              // [1] weight of the traversal time, eq. 4.1
  double c_;              // [s/m] heuristic weight, eq. 4.2
  double v_max_, v_min_;  // [m/s]
  double min_clearance_;  // [m]
  Heuristic heuristic_;
  double spacing_;        // [m] waypoint spacing; 0 = corners only
  bool simplify_;
  double time_limit_;     // [s] wall time for the whole plan

  // per plan
  PlanStatus plan_impl(const PlannerInput& input, Path& out);
  std::string reason_;
  std::int64_t expanded_ = 0;
  double cost_ = 0.0;
  std::chrono::steady_clock::time_point deadline_;
  std::int32_t clear_sq_ = 0;             // [voxel^2] traversable when squared distance >= this
  std::vector<double> step_cost_;         // [s/voxel edge] K / min(v_max, v_min + d), by squared distance
  double free_cost_ = 0.0;                // [s/m] the cost per metre far from everything

  // A* scratch, reused across searches and plans, sized by the explored region
  SearchNodes nodes_;
  std::vector<OpenEntry> open_;           // the open list's storage (a binary heap)
};

}  // namespace vsnet::plugins
