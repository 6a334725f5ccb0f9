// `vsnet map` and OctoMap I/O: the map written for a scenario loads back as
// an `octomap:` obstacle without colliding with the robot, the planner of the
// loading scenario sees the same grid, no obstacle voxel is dropped, and the
// commands print only vsnet's own lines (OctoMap's chatter silenced).
#include <gtest/gtest.h>

#include "cli_harness.h"
#include "vsnet/runner/map_setup.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/world/obstacle.h"

using namespace cli_harness;

namespace {

const std::string kDefault = kSource + "/assets/scenarios/default.yaml";

// default.yaml's task and pipeline, among `obstacles` (YAML flow list items)
std::string scenario_text(const std::string& name, const std::string& obstacles) {
  return "name: " + name + "\n"
         "robot:\n"
         "  initial_q: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]\n"
         "world:\n"
         "  ground: true\n"
         "  obstacles:\n" + obstacles +
         "task:\n"
         "  goal: {xyz: [0.5, -0.3, 0.3], rpy: [3.14159265, 0, 0]}\n"
         "  approach: {direction: [0, 0, -1], distance: 0.10}\n"
         "  tolerance: {position: 0.001, orientation: 0.02}\n"
         "  timeout: 20\n"
         "pipeline:\n"
         "  planner: {plugin: edt_astar}\n"
         "  trajectory: {plugin: relaxed_bspline}\n"
         "  guidance: {plugin: los}\n"
         "  controller: {plugin: qp_soft}\n";
}

fs::path write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

std::vector<Eigen::Vector3i> occupied_voxels(const vsnet::VoxelGrid& g) {
  std::vector<Eigen::Vector3i> out;
  for (int k = 0; k < g.dims().z(); ++k)
    for (int j = 0; j < g.dims().y(); ++j)
      for (int i = 0; i < g.dims().x(); ++i)
        if (g.occupied(i, j, k)) out.emplace_back(i, j, k);
  return out;
}

TEST(MapRoundTrip, AMapLoadedAsAnObstacleDoesNotCollideWithTheRobotAndPlansTheSamePath) {
  const fs::path dir = temp_dir("map_round_trip");
  const Outcome map = run_vsnet("map " + kDefault + " --out " + (dir / "default.bt").string());
  ASSERT_EQ(map.code, 0) << map.err;
  const fs::path scan = write_file(dir / "scan.yaml", scenario_text("scan", "    - {name: scan, octomap: default.bt}\n"));

  const Outcome direct = run_vsnet("run " + kDefault + " --out " + (dir / "direct").string());
  ASSERT_EQ(direct.code, 0) << direct.out << direct.err;
  const Outcome loaded = run_vsnet("run " + scan.string() + " --out " + (dir / "loaded").string());
  EXPECT_EQ(loaded.code, 0) << loaded.out << loaded.err;
  const vsnet::FlatJson result = vsnet::read_flat_json((dir / "loaded" / "result.json").string());
  EXPECT_EQ(text(result, "status"), "reached");
  EXPECT_EQ(loaded.out.find("contacts 0"), loaded.out.find("contacts ")) << loaded.out;
  // no contact at t = 0 or later, and clearance to the scan stays positive
  EXPECT_GT(number(result, "min_clearance_m"), 0.0);
  // the planner of the loading scenario sees the grid of the original: same waypoints
  EXPECT_EQ(slurp(dir / "loaded" / "path.csv"), slurp(dir / "direct" / "path.csv"));
}

TEST(MapRoundTrip, ThePlannerGridOfTheLoadedMapIsTheOriginalsVoxelForVoxel) {
  const fs::path dir = temp_dir("map_round_trip_grid");
  const vsnet::Scenario original = vsnet::load_scenario(kDefault);
  vsnet::write_octomap(original, vsnet::build_obstacles(original), (dir / "default.bt").string());
  const vsnet::Scenario loaded = vsnet::parse_scenario(
      scenario_text("scan", "    - {name: scan, octomap: default.bt}\n"), (dir / "scan.yaml").string());
  const auto a = occupied_voxels(vsnet::build_occupancy_grid(original, vsnet::build_obstacles(original)));
  const auto b = occupied_voxels(vsnet::build_occupancy_grid(loaded, vsnet::build_obstacles(loaded)));
  ASSERT_GT(a.size(), 100u);
  EXPECT_EQ(a, b);
}

TEST(MapRoundTrip, AnObstacleInsideTheBaseColumnIsStillWritten) {
  // the column is left out, never a real obstacle: a block standing where the
  // column is (beside panda_link0) must be in the map
  const fs::path dir = temp_dir("map_base_obstacle");
  const vsnet::Scenario with_block = vsnet::parse_scenario(
      scenario_text("block", "    - {name: block, box: [0.04, 0.04, 0.1], pose: {xyz: [0.06, 0.06, 0.05]}}\n"),
      (dir / "block.yaml").string());
  vsnet::write_octomap(with_block, vsnet::build_obstacles(with_block), (dir / "block.bt").string());
  const std::vector<vsnet::Shape> leaves = vsnet::load_octomap_boxes((dir / "block.bt").string());
  // every voxel the block occupies (ground aside) is a leaf of the map
  vsnet::Scenario block_only = with_block;
  block_only.map.robot_base_as_obstacle = false;
  block_only.world.ground = false;
  const auto block_voxels = occupied_voxels(vsnet::build_occupancy_grid(block_only, vsnet::build_obstacles(block_only)));
  ASSERT_FALSE(block_voxels.empty());
  const vsnet::VoxelGrid grid = vsnet::build_occupancy_grid(block_only, {});
  for (const Eigen::Vector3i& v : block_voxels) {
    const Eigen::Vector3d c = grid.centre(v);
    bool covered = false;
    for (const vsnet::Shape& leaf : leaves)
      covered = covered || ((c - leaf.pose.translation()).cwiseAbs().array() <= 0.5 * leaf.size.array() + 1e-9).all();
    EXPECT_TRUE(covered) << "block voxel " << v.transpose() << " missing from the map";
  }
  // and the column itself is not written: the map's volume is the grid's
  // without the column, which has fewer voxels than with it
  vsnet::Scenario no_column = with_block;
  no_column.map.robot_base_as_obstacle = false;
  const auto without = occupied_voxels(vsnet::build_occupancy_grid(no_column, vsnet::build_obstacles(no_column)));
  const auto with = occupied_voxels(vsnet::build_occupancy_grid(with_block, vsnet::build_obstacles(with_block)));
  EXPECT_GT(with.size(), without.size());
  double volume = 0.0;  // [m^3] of the map's leaves (pruned leaves are larger cubes)
  for (const vsnet::Shape& leaf : leaves) volume += leaf.size.prod();
  const double voxel = std::pow(with_block.map.voxel_size, 3);
  EXPECT_NEAR(volume / voxel, double(without.size()), 1e-6);
}

TEST(MapQuiet, MapHelpPrintsExactlyItsHelp) {
  const Outcome h = run_vsnet("map --help");
  EXPECT_EQ(h.code, 0);
  EXPECT_EQ(h.out,
            "usage: vsnet map SCENARIO.yaml --out map.bt [--variant V] [--set KEY=VALUE]...\n"
            "Writes the occupancy map the planner sees (obstacles rasterised conservatively at\n"
            "map.voxel_size over map.bounds, the ground) as a binary OctoMap, for octovis and other\n"
            "OctoMap tools and for a scenario's `octomap:` obstacle. The robot's base column is left\n"
            "out (it is the robot, not an obstacle): the scenario that loads the map adds it again\n"
            "(map.robot_base_as_obstacle), so its planner sees the same grid.\n");
  EXPECT_EQ(h.err, "");
}

TEST(MapQuiet, MapPrintsOnlyWhatItWrote) {
  const fs::path dir = temp_dir("map_quiet");
  const std::string bt = (dir / "m.bt").string();
  const Outcome o = run_vsnet("map " + kDefault + " --out " + bt);
  EXPECT_EQ(o.code, 0);
  EXPECT_EQ(o.out, "");
  EXPECT_EQ(o.err, "wrote " + bt + "\n");  // not OctoMap's "Writing N nodes ... done."
}

TEST(MapQuiet, RunAndValidateOfAnOctomapScenarioPrintOnlyVsnetsLines) {
  const fs::path dir = temp_dir("map_quiet_run");
  ASSERT_EQ(run_vsnet("map " + kDefault + " --out " + (dir / "default.bt").string()).code, 0);
  const fs::path scan = write_file(dir / "scan.yaml", scenario_text("scan", "    - {name: scan, octomap: default.bt}\n"));
  const std::string out = (dir / "out").string();
  const Outcome run = run_vsnet("run " + scan.string() + " --no-trace --out " + out);
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(run.err, "wrote " + out + "/result.json\n");  // not "Reading binary octree type OcTree"
  EXPECT_EQ(run.out.find("scan [base]: reached"), 0u) << run.out;
  EXPECT_EQ(run.out.find('\n'), run.out.size() - 1) << "one summary line: " << run.out;
  const Outcome validate = run_vsnet("validate " + scan.string());
  EXPECT_EQ(validate.code, 0);
  EXPECT_EQ(validate.out, "ok " + scan.string() + "\n");
  EXPECT_EQ(validate.err, "");
}

}  // namespace
