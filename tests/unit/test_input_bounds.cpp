// The readers of user files that vsnet hands to libraries (URDF to urdfdom /
// TinyXML, .bt to OctoMap, the limits YAML to yaml-cpp) on inputs those
// libraries crash on, hang on or silently misread (issue 17). The OctoMap
// check is verified against OctoMap itself on random valid trees.

#include <gtest/gtest.h>

#include <console_bridge/console.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "error_text.h"

#include "vsnet/model/robot_model.h"
#include "vsnet/runner/json_reader.h"
#include "vsnet/sim/sim_world.h"
#include "vsnet/world/distance_field.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {
namespace {

namespace fs = std::filesystem;

std::string model_error(const std::string& xml) {
  return test::error_text<ModelError>([&] { RobotModel::parse_urdf(xml, "r.urdf"); });
}

std::string tiny_urdf(const std::string& limit, const std::string& mass = "1") {
  return "<robot name='r'><link name='a'/><link name='b'><inertial><mass value='" + mass +
         "'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial>"
         "<collision><geometry><sphere radius='0.1'/></geometry></collision></link>"
         "<joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/>" +
         limit + "</joint></robot>";
}

TEST(UrdfBounds, DeepNestingIsAnErrorNotAStackOverflow) {
  std::string xml = "<robot name='r'><link name='a'/>";
  for (int i = 0; i < 100000; ++i) xml += "<x>";
  for (int i = 0; i < 100000; ++i) xml += "</x>";
  xml += "</robot>";
  EXPECT_EQ(model_error(xml), "r.urdf: expected XML nested at most 64 elements deep, got deeper (a URDF needs 5)");
  // comments, declarations and '>' inside attribute values do not count as nesting
  EXPECT_EQ(model_error("<?xml version='1.0'?><!-- <a><b> --><robot name='r'><link name='a x>'/></robot>"),
            "(no error)");
}

TEST(UrdfBounds, UrdfdomErrorsAreErrorsWhateverTheLogLevel) {
  // urdfdom logs the unreadable mass and returns a model whose link lost its shapes
  const console_bridge::LogLevel level = console_bridge::getLogLevel();
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  const std::string error = model_error(tiny_urdf("<limit lower='-1' upper='1' effort='1' velocity='1'/>", "3kg"));
  EXPECT_EQ(console_bridge::getLogLevel(), console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // restored
  console_bridge::setLogLevel(level);
  EXPECT_EQ(error, "r.urdf: not a valid URDF: Inertial: mass [3kg] is not a float; "
                   "Could not parse inertial element for Link [b]");
  EXPECT_EQ(model_error(tiny_urdf("<limit lower='-1' upper='1' effort='1' velocity='1'/>")), "(no error)");
}

TEST(UrdfBounds, ZeroVelocityOrEffortIsNotUnlimited) {
  EXPECT_EQ(model_error(tiny_urdf("<limit lower='-1' upper='1' effort='1' velocity='0'/>")),
            "r.urdf: joint 'j' <limit>: velocity must be a positive finite number [rad/s or m/s], got 0");
  EXPECT_EQ(model_error(tiny_urdf("<limit lower='-1' upper='1' effort='0' velocity='1'/>")),
            "r.urdf: joint 'j' <limit>: effort must be a positive finite number [Nm or N], got 0");
  // a missing one is urdfdom's error (and so ours)
  EXPECT_EQ(model_error(tiny_urdf("<limit lower='-1' upper='1' velocity='1'/>")),
            "r.urdf: not a valid URDF: joint limit: no effort; Could not parse limit element for joint [j]; "
            "joint xml is not initialized correctly");
  const RobotModel m = RobotModel::parse_urdf(tiny_urdf("<limit lower='-1' upper='1' effort='3' velocity='2'/>"), "r.urdf");
  EXPECT_EQ(m.limits()[0].velocity, 2.0);
  EXPECT_EQ(m.limits()[0].effort, 3.0);
}

TEST(UrdfBounds, LimitsFileOfTheWrongShapeNamesFileAndLine) {
  const fs::path dir = fs::temp_directory_path() / ("vsnet_limits_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  RobotModel m = RobotModel::parse_urdf(tiny_urdf("<limit lower='-1' upper='1' effort='1' velocity='1'/>"), "r.urdf");
  auto error_of = [&](const std::string& text) {
    const std::string path = (dir / "l.yaml").string();
    std::ofstream(path) << text;
    return test::after_prefix(test::error_text<ModelError>([&] { m.load_limits_yaml(path); }), path);
  };
  EXPECT_EQ(error_of("just a scalar\n"), ":1: expected a mapping with key 'joints'");
  EXPECT_EQ(error_of("joints: 5\n"), ":1: joints: expected a mapping of joint name -> limits");
  EXPECT_EQ(error_of("joints:\n  j: 7\n"), ":2: joints.j: expected a mapping {acceleration, jerk, velocity, lower, upper}");
  EXPECT_EQ(error_of("joints:\n  j: {jerk: [1]}\n"), ":2: joints.j.jerk: expected a number");
  EXPECT_EQ(error_of("joints:\n  j: {jerk: 100}\n"), "(no error)");
  // the optional position rows [rad]: any finite numbers, lower < upper (a lone row
  // against the URDF's other bound, here [-1, 1])
  EXPECT_EQ(error_of("joints:\n  j: {lower: 0.5, upper: 0.25}\n"),
            ":2: joints.j: expected lower < upper, got lower 0.5 and upper 0.25 rad");
  EXPECT_EQ(error_of("joints:\n  j:\n    lower: 2\n"),
            ":3: joints.j: expected lower < upper, got lower 2 and upper 1 rad (the other bound is the URDF's)");
  EXPECT_EQ(error_of("joints:\n  j: {upper: .nan}\n"), ":2: joints.j.upper: expected a finite number");
  EXPECT_EQ(error_of("joints:\n  j: {lower: [0]}\n"), ":2: joints.j.lower: expected a number");
  EXPECT_EQ(error_of("joints:\n  j: {velocity: -1}\n"), ":2: joints.j.velocity: expected a positive number");
  EXPECT_EQ(error_of("joints:\n  j: {position: 1}\n"),
            ":2: joints.j.position: unknown key (expected acceleration, jerk, lower, upper or velocity)");
  fs::remove_all(dir);
}

TEST(UrdfBounds, LimitsFilePositionRowsReplaceTheUrdfsAndKeepTheOtherRows) {
  const fs::path dir = fs::temp_directory_path() / ("vsnet_limits_pos_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  RobotModel m = RobotModel::parse_urdf(tiny_urdf("<limit lower='-1' upper='1' effort='1' velocity='1'/>"), "r.urdf");
  const std::string path = (dir / "l.yaml").string();
  // a negative upper bound and a lower bound below the URDF's: both are rows of their own
  std::ofstream(path) << "joints:\n  j: {upper: -0.0698, jerk: 50000}\n";
  m.load_limits_yaml(path);
  EXPECT_EQ(m.limits()[0].lower, -1.0) << "no lower row: the URDF's";
  EXPECT_EQ(m.limits()[0].upper, -0.0698);
  EXPECT_EQ(m.limits()[0].velocity, 1.0);
  EXPECT_EQ(m.limits()[0].jerk, 50000.0);
  std::ofstream(path) << "joints:\n  j: {lower: -3.0718, upper: 0.0175}\n";
  m.load_limits_yaml(path);
  EXPECT_EQ(m.limits()[0].lower, -3.0718);
  EXPECT_EQ(m.limits()[0].upper, 0.0175) << "wider than the URDF's: the file is the model's truth";
  // all or nothing: a file refused at its last row changes none of the rows before it
  std::ofstream(path) << "joints:\n  j: {upper: 0.5, velocity: 3}\n  k: {jerk: 1}\n";
  EXPECT_THROW(m.load_limits_yaml(path), ModelError);
  EXPECT_EQ(m.limits()[0].upper, 0.0175);
  EXPECT_EQ(m.limits()[0].velocity, 1.0);
  fs::remove_all(dir);
}

TEST(SimBounds, ALinkWithoutInertialOrCollisionStepsWithoutCrashing) {
  // what a URDF whose <inertial> urdfdom could not read used to become: a
  // moving link with no mass and no shape; step() reads every motor's impulse
  const RobotModel model = RobotModel::parse_urdf(
      "<robot name='r'><link name='a'/><link name='b'/><link name='c'>"
      "<inertial><mass value='1'/><inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial>"
      "<collision><geometry><sphere radius='0.05'/></geometry></collision></link>"
      "<joint name='j1' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/>"
      "<limit lower='-1' upper='1' effort='10' velocity='1'/></joint>"
      "<joint name='j2' type='revolute'><parent link='b'/><child link='c'/><origin xyz='0.3 0 0.5'/><axis xyz='0 1 0'/>"
      "<limit lower='-1' upper='1' effort='10' velocity='1'/></joint></robot>",
      "r.urdf");
  SimWorld sim(model, Eigen::Isometry3d::Identity(), {});
  sim.reset(Eigen::VectorXd::Zero(2));
  for (int k = 0; k < 10; ++k) sim.step(Eigen::VectorXd::Constant(2, 0.1));
  EXPECT_TRUE(sim.q().allFinite());
}

// --- OctoMap files ----------------------------------------------------------

std::string bytes_of(octomap::OcTree& tree) {  // writeBinary prunes: not const
  std::ostringstream out;
  tree.writeBinary(out);
  return out.str();
}

std::size_t occupied_leaves(const octomap::OcTree& tree) {
  std::size_t n = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) n += tree.isNodeOccupied(*it);
  return n;
}

TEST(OctomapBounds, CheckAgreesWithOctomapOnRandomTrees) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> coord(-1.0f, 1.0f);
  for (int trial = 0; trial < 30; ++trial) {
    octomap::OcTree tree(0.05);
    const int points = 1 + trial * 20;
    for (int i = 0; i < points; ++i)
      tree.updateNode(octomap::point3d(coord(rng), coord(rng), coord(rng)), i % 3 != 0);
    tree.updateNode(octomap::point3d(0.0f, 0.0f, 0.0f), true);  // at least one occupied
    if (trial % 2) tree.prune();
    const std::string bytes = bytes_of(tree);
    const OctomapSummary s = check_octomap_bytes(bytes, "t.bt");
    EXPECT_EQ(s.nodes, tree.size()) << trial;
    EXPECT_EQ(s.occupied_leaves, occupied_leaves(tree)) << trial;
    EXPECT_DOUBLE_EQ(s.resolution, 0.05);
  }
}

TEST(OctomapBounds, EveryTruncationIsRefused) {
  octomap::OcTree tree(0.02);
  for (int i = 0; i < 40; ++i) tree.updateNode(octomap::point3d(0.01f * i, 0.3f, 0.02f * (i % 7)), true);
  const std::string bytes = bytes_of(tree);
  ASSERT_NO_THROW(check_octomap_bytes(bytes, "t.bt"));
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_THROW(check_octomap_bytes(bytes.substr(0, n), "t.bt"), std::runtime_error) << n;
}

TEST(OctomapBounds, DeepChainIsRefusedWithoutRecursion) {
  // 150 000 levels of one inner child each: OctoMap's reader recurses per level
  const int depth = 150000;
  std::string bytes = "# Octomap OcTree binary file\nid OcTree\nsize " + std::to_string(depth + 1) +
                      "\nres 0.1\ndata\n";
  for (int i = 0; i < depth - 1; ++i) bytes += std::string("\x03\x00", 2);
  bytes += std::string("\x02\x00", 2);
  try {
    check_octomap_bytes(bytes, "deep.bt");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "deep.bt: not a valid binary OctoMap (.bt) file: the tree is deeper than 16 levels");
  }
  // the same chain 16 levels deep is a valid tree with one voxel
  std::string ok = "# Octomap OcTree binary file\nid OcTree\nsize 17\nres 0.1\ndata\n";
  for (int i = 0; i < 15; ++i) ok += std::string("\x03\x00", 2);
  ok += std::string("\x02\x00", 2);
  EXPECT_EQ(check_octomap_bytes(ok, "ok.bt").occupied_leaves, 1u);
}

TEST(OctomapBounds, HeaderFieldsAreChecked) {
  auto error_of = [](const std::string& header) {
    return test::after_prefix(test::error_text<std::runtime_error>([&] {
                                check_octomap_bytes("# Octomap OcTree binary file\n" + header + "data\n" +
                                                        std::string("\x02\x00", 2),
                                                    "h.bt");
                              }),
                              "h.bt: not a valid binary OctoMap (.bt) file: ");
  };
  EXPECT_EQ(error_of("id OcTree\nsize 2\nres 0.1\n"), "(no error)");
  EXPECT_EQ(error_of("id ColorOcTree\nsize 2\nres 0.1\n"), "id 'ColorOcTree' is not OcTree (the only tree vsnet reads)");
  EXPECT_EQ(error_of("id OcTree\nsize 2\nres 1e-300\n"), "res 1e-300 m is outside [0.0001, 10] m");
  EXPECT_EQ(error_of("id OcTree\nsize 2\nres nan\n"), "header line 4: res 'nan' is not a number");
  EXPECT_EQ(error_of("id OcTree\nsize -2\nres 0.1\n"), "header line 3: size '-2' is not a count");
  EXPECT_EQ(error_of("id OcTree\nsize 3\nres 0.1\n"), "the tree has 2 nodes, its header says size 3");
  EXPECT_EQ(error_of("id OcTree\nres 0.1\n"), "the header lacks id, size or res");
  EXPECT_EQ(error_of("id OcTree\nsize 2\nres 0.1\nsize 2 2\n"), "header line 5: expected 'size VALUE'");
  // found by fuzz_octomap: strtod read "res \0\0\0T" as res 0 and accepted it,
  // OctoMap's operator>> stops at the NUL and refuses the header
  EXPECT_EQ(error_of("id OcTree\nsize 2\nres " + std::string(3, '\0') + "T\nres 0.1\n"),
            "header line 4 has a control character");
  EXPECT_EQ(error_of("id OcTree\nsize 2\nres 0x1p-3\n"), "header line 4: res '0x1p-3' is not a number");
}

// --- result.json, the voxel grid ----------------------------------------------

TEST(JsonBounds, DeepNestingIsAnErrorNotAStackOverflow) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_THROW(parse_flat_json(deep), std::runtime_error);
  const std::string ok = std::string(64, '[') + "1" + std::string(64, ']');
  EXPECT_EQ(parse_flat_json(ok).size(), 1u);
  // a bad \u escape is a parse error too (it was std::invalid_argument from stoul)
  EXPECT_THROW(parse_flat_json("{\"a\": \"\\uZZZZ\"}"), std::runtime_error);
}

TEST(GridBounds, SupportsMatchesWhatTheTransformAccepts) {
  // along z with the floor layer: squared distances up to nz^2 must stay below 2^30
  for (const int nz : {32767, 32768}) {
    VoxelGrid grid(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, nz), 1.0);
    grid.set_floor_occupied(true);
    const bool supported = DistanceField::supports(grid.dims());
    bool built = true;
    try {
      DistanceField field(std::move(grid));
    } catch (const std::invalid_argument&) {
      built = false;
    }
    EXPECT_EQ(supported, built) << nz;
    EXPECT_EQ(supported, nz == 32767);
  }
  EXPECT_FALSE(DistanceField::supports(Eigen::Vector3i(65536, 65537, 1)));
  EXPECT_TRUE(DistanceField::supports(Eigen::Vector3i(100, 100, 65)));
}

}  // namespace
}  // namespace vsnet
