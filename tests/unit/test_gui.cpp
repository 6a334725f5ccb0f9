// `vsnet gui` end to end, the way CI runs it: under xvfb-run (Mesa's software
// OpenGL). Skips when there is neither xvfb-run nor a display.
//
// 1. --frames 120 --screenshot: the image is not blank and the robot is in
//    it where the GUI's camera (written by --probe) puts the robot's shapes,
//    projected here from our own forward kinematics of the probed q.
// 2. --commands: a parameter, a plugin and an obstacle edited, a replan from
//    mid-run, run to the end, save; `vsnet run` of the saved file gives the
//    same result.json as the GUI run (timing excluded).
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <fstream>
#include <string>

#include "cli_harness.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/runner/json_reader.h"
#include "vsnet/scenario/scenario.h"

namespace {

using namespace cli_harness;

const std::string kDefault = kSource + "/assets/scenarios/default.yaml";

// How to reach a display: xvfb-run when installed (CI), else $DISPLAY; ""
// with `skip` set when neither exists.
std::string display_prefix(bool& skip) {
  skip = false;
  // -a searches for a free server from -n: start each test process elsewhere
  // so that tests run in parallel by ctest do not race for the same one
  if (std::system("command -v xvfb-run >/dev/null 2>&1") == 0)
    return "xvfb-run -a -n " + std::to_string(100 + ::getpid() % 800) + " -s \"-screen 0 1280x800x24\" ";
  if (const char* d = std::getenv("DISPLAY"); d && *d) return "";
  skip = true;
  return "";
}

// The GUI tests need a display: each is skipped when there is none, and
// runs its commands behind `prefix_` otherwise.
class Gui : public ::testing::Test {
 protected:
  void SetUp() override {
    bool skip = false;
    prefix_ = display_prefix(skip);
    if (skip) GTEST_SKIP() << "no xvfb-run and no DISPLAY";
  }
  std::string prefix_;
};

// Runs `vsnet ARGS` behind `prefix`. The exit code is vsnet's own, written by
// a shell inside the display wrapper: xvfb-run can replace it with its own
// (exit 5 when its clean-up races a command that ends within milliseconds).
Outcome run_gui(const std::string& prefix, const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt", code = dir / "exit_code.txt";
  fs::remove(code);
  const std::string inner = kVsnet + " " + args + " 2>" + err.string() + "; echo $? >" + code.string();
  const std::string cmd = prefix + "sh -c '" + inner + "'";
  Outcome o;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) o.out.append(buf, n);
  ::pclose(pipe);
  const std::string text = slurp(code);
  o.code = text.empty() ? -1 : std::stoi(text);
  o.err = slurp(err);
  return o;
}

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

Image load_png(const fs::path& path) {
  Image img;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &img.width, &img.height, &channels, 3);
  if (!data) return img;
  img.rgb.assign(data, data + static_cast<std::size_t>(img.width) * img.height * 3);
  stbi_image_free(data);
  return img;
}

// The Panda's links are drawn off-white and shaded: light and unsaturated.
// Nothing else in the 3D view is (dark background and ground, coloured obstacles).
bool robot_white(const unsigned char* p) {
  const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
  return lo >= 110 && hi - lo <= 30;
}

double number(const vsnet::FlatJson& json, const std::string& key) {
  auto it = json.find(key);
  if (it == json.end()) throw std::runtime_error("probe has no " + key);
  return std::stod(it->second.text);
}

TEST_F(Gui, FramesScreenshotShowsTheRobot) {
  const fs::path dir = temp_dir("gui_frames");
  const Outcome o = run_gui(prefix_, "gui " + kDefault + " --frames 120 --screenshot " + (dir / "out.png").string() +
                                        " --probe " + (dir / "probe.json").string(),
                            dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const Image img = load_png(dir / "out.png");
  ASSERT_EQ(img.width, 1280);
  ASSERT_EQ(img.height, 800);

  // not blank: many distinct colours
  std::set<int> colours;
  for (int y = 0; y < img.height; y += 3)
    for (int x = 0; x < img.width; x += 3) {
      const unsigned char* p = img.at(x, y);
      colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
    }
  EXPECT_GT(colours.size(), 500u);

  // the simulation stepped: 120 frames of 1/60 s at speed 1
  const vsnet::FlatJson probe = vsnet::read_flat_json((dir / "probe.json").string());
  EXPECT_NEAR(number(probe, "t"), 2.0, 1e-9);
  const vsnet::RobotModel model = vsnet::RobotModel::load_urdf(vsnet::bundled_urdf_path());
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) q[i] = number(probe, "q[" + std::to_string(i) + "]");
  const Eigen::VectorXd q0 = (Eigen::VectorXd(7) << 0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398).finished();
  EXPECT_GT((q - q0).norm(), 0.05) << "the robot did not move";

  // the robot is where the camera puts it: each white link shape's centre,
  // projected with the probed camera, lands on robot-white pixels
  Eigen::Matrix4f vp;
  for (int i = 0; i < 16; ++i) vp.data()[i] = static_cast<float>(number(probe, "view_projection[" + std::to_string(i) + "]"));
  const int vx = static_cast<int>(number(probe, "viewport.x")), vy = static_cast<int>(number(probe, "viewport.y"));
  const int vw = static_cast<int>(number(probe, "viewport.width")), vh = static_cast<int>(number(probe, "viewport.height"));
  const vsnet::Poses poses = model.forward_kinematics(q);  // base at the origin in default.yaml
  int centres = 0, hits = 0;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const vsnet::Link& link = model.links()[l];
    if (link.name.find("hand") != std::string::npos || link.name.find("finger") != std::string::npos) continue;
    for (const vsnet::Shape& s : link.visual.empty() ? link.collision : link.visual) {
      const Eigen::Vector3d c = (poses[l] * s.pose).translation();
      const Eigen::Vector4f clip = vp * Eigen::Vector4f(float(c.x()), float(c.y()), float(c.z()), 1.0f);
      ASSERT_GT(clip.w(), 0.0f);
      const int px = vx + static_cast<int>((clip.x() / clip.w() * 0.5f + 0.5f) * static_cast<float>(vw));
      const int py = img.height - 1 - (vy + static_cast<int>((clip.y() / clip.w() * 0.5f + 0.5f) * static_cast<float>(vh)));
      ASSERT_TRUE(px >= vx && px < vx + vw && py >= 0 && py < img.height) << link.name << " off screen";
      ++centres;
      int white = 0;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) white += robot_white(img.at(px + dx, py + dy));
      hits += white >= 5;
    }
  }
  ASSERT_GE(centres, 8);  // one capsule per link (link0 has two shapes)
  // a shape's centre can hide behind another link or the clearance label
  EXPECT_GE(hits, centres * 3 / 4) << hits << " of " << centres << " link shapes found";

  // and robot-white is rare away from the robot: the far corner of the view is sky
  int stray = 0;
  for (int y = 40; y < 140; ++y)
    for (int x = img.width - 160; x < img.width - 10; ++x) stray += robot_white(img.at(x, y));
  EXPECT_LT(stray, 20);
}

TEST_F(Gui, CommandsEditReplanSaveReproduceHeadless) {
  const fs::path dir = temp_dir("gui_commands");
  {
    std::ofstream cmd(dir / "commands.txt");
    cmd << "# edit the default scenario from the panel's code paths\n"
        << "set pipeline.guidance.params.v_max 0.25\n"
        << "plugin trajectory relaxed_bspline\n"
        << "set pipeline.trajectory.params.subdivisions 8\n"
        << "move side_box 0.45 0.40 0.15\n"
        << "step 300\n"
        << "replan            # from the current pose, with the edits\n"
        << "step 200\n"
        << "screenshot " << (dir / "mid.png").string() << "\n"
        << "run\n"
        << "result " << (dir / "gui_result.json").string() << "\n"
        << "save " << (dir / "saved.yaml").string() << "\n";
  }
  const Outcome o = run_gui(prefix_, "gui " + kDefault + " --commands " + (dir / "commands.txt").string(), dir);
  ASSERT_EQ(o.code, 0) << o.err;
  ASSERT_TRUE(fs::exists(dir / "mid.png"));
  EXPECT_GT(load_png(dir / "mid.png").width, 0);

  // the edits took: the new plugin, its parameter, the moved box, the new start
  const vsnet::Scenario saved = vsnet::load_scenario((dir / "saved.yaml").string());
  EXPECT_EQ(saved.pipeline.trajectory.plugin, "relaxed_bspline");
  ASSERT_NE(saved.pipeline.guidance.find("v_max"), nullptr);
  EXPECT_DOUBLE_EQ(saved.pipeline.guidance.find("v_max")->value.number, 0.25);
  ASSERT_NE(saved.pipeline.trajectory.find("subdivisions"), nullptr);
  EXPECT_DOUBLE_EQ(saved.world.obstacles.at(0).pose.xyz[1], 0.40);
  EXPECT_NE(saved.robot.initial_q[0], 0.0) << "the replan starts from the pose after 300 ticks";

  const vsnet::FlatJson gui = vsnet::read_flat_json((dir / "gui_result.json").string());
  EXPECT_EQ(gui.at("status").text, "reached");
  EXPECT_EQ(gui.at("plugins.trajectory.name").text, "relaxed_bspline");
  // the new path: from where the robot was at the replan, so shorter than the
  // whole default path (0.467 m), and the run is faster than at 0.15 m/s
  const vsnet::FlatJson def = [&] {
    const Outcome d = run_vsnet("run " + kDefault + " --out " + (dir / "default").string() + " --no-trace");
    (void)d;
    return vsnet::read_flat_json((dir / "default" / "result.json").string());
  }();
  EXPECT_LT(std::stod(gui.at("path.length_m").text), std::stod(def.at("path.length_m").text));
  EXPECT_LT(std::stod(gui.at("time_to_goal_s").text), std::stod(def.at("time_to_goal_s").text));

  // one runner: the saved file, run headless, gives the GUI's result
  const Outcome run = run_vsnet("run " + (dir / "saved.yaml").string() + " --out " + (dir / "headless").string() +
                                " --no-trace");
  ASSERT_EQ(run.code, 0) << run.err;
  const vsnet::FlatJson headless = vsnet::read_flat_json((dir / "headless" / "result.json").string());
  std::size_t compared = 0;
  for (const auto& [key, value] : gui) {
    if (key.rfind("timing.", 0) == 0) continue;
    ASSERT_TRUE(headless.count(key)) << key;
    EXPECT_EQ(headless.at(key).text, value.text) << key;
    ++compared;
  }
  EXPECT_EQ(compared + std::count_if(gui.begin(), gui.end(), [](const auto& kv) { return kv.first.rfind("timing.", 0) == 0; }),
            headless.size());
  EXPECT_GT(compared, 20u);
}

TEST_F(Gui, BadCommandNamesFileAndLine) {
  const fs::path dir = temp_dir("gui_bad");
  {
    std::ofstream cmd(dir / "bad.txt");
    cmd << "step 10\nset pipeline.controller.params.lambda fast\n";
  }
  const Outcome o = run_gui(prefix_, "gui " + kDefault + " --commands " + (dir / "bad.txt").string(), dir);
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("bad.txt:2: "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("lambda"), std::string::npos) << o.err;
}

}  // namespace

namespace {

// A command file run under the display wrapper; its probe (written with each screenshot).
struct CommandRun {
  Outcome outcome;
  vsnet::FlatJson probe;
};

CommandRun run_commands(const std::string& name, const std::string& lines) {
  bool skip = false;
  const std::string prefix = display_prefix(skip);
  const fs::path dir = temp_dir(name);
  {
    std::ofstream cmd(dir / "commands.txt");
    cmd << lines;
  }
  CommandRun r;
  r.outcome = run_gui(prefix,
                      "gui " + kDefault + " --commands " + (dir / "commands.txt").string() + " --probe " +
                          (dir / "probe.json").string(),
                      dir);
  if (fs::exists(dir / "probe.json")) r.probe = vsnet::read_flat_json((dir / "probe.json").string());
  return r;
}

TEST_F(Gui, GarbageNumbersInACommandFileExitTwoWithFileAndLine) {
  // each was accepted by atof/atoll before (as 1, 0.5 0 0.3, 0, ...)
  for (const std::string bad : {"step 1x", "move goal 0.5 abc 0.3", "camera 1 2 x", "frames 3.5", "slice nan",
                                "speed 1e", "move goal 0.5 0 0.3 4", "step -5"}) {
    const CommandRun r = run_commands("gui_garbage", "step 2\n\n" + bad + "\n");
    EXPECT_EQ(r.outcome.code, 2) << bad << "\n" << r.outcome.err;
    EXPECT_NE(r.outcome.err.find("commands.txt:3: expected"), std::string::npos) << bad << "\n" << r.outcome.err;
  }
}

TEST_F(Gui, ReplanAfterAnEditKeepsTheRunsTimeAndRefusesAStartInCollision) {
  // the history runs on across a replan: t is 0.3 + 0.2 s, not 0.2
  const CommandRun ok = run_commands("gui_history", "step 300\nmove side_box 0.45 0.40 0.15\nreplan\nstep 200\n"
                                                    "screenshot /dev/null\n");
  ASSERT_EQ(ok.outcome.code, 0) << ok.outcome.err;
  EXPECT_NEAR(number(ok.probe, "t"), 0.5, 1e-9);
  EXPECT_EQ(number(ok.probe, "generation"), 2);

  // the box moved onto the arm: the replan is refused, and says why
  const CommandRun refused = run_commands("gui_collision", "step 300\nmove side_box 0.30 0.0 0.45\nreplan\n");
  EXPECT_EQ(refused.outcome.code, 2) << refused.outcome.err;
  EXPECT_NE(refused.outcome.err.find("commands.txt:3: replan: the start pose is in collision: panda_"), std::string::npos)
      << refused.outcome.err;
  EXPECT_NE(refused.outcome.err.find("side_box"), std::string::npos) << refused.outcome.err;
}

TEST_F(Gui, AfterTheLastTaskAReplanRunsItAgainToTheMovedGoalAndUndoRedoRestoreEdits) {
  // the goal moved after the run: the replan runs the last task to it, from where the robot is
  const fs::path result = temp_dir("gui_after_last_result") / "result.json";
  const CommandRun again = run_commands("gui_after_last", "run\nscreenshot /dev/null\nmove goal 0.45 -0.25 0.3\n"
                                                          "replan\nrun\nresult " + result.string() + "\n");
  ASSERT_EQ(again.outcome.code, 0) << again.outcome.err;
  const vsnet::FlatJson r = vsnet::read_flat_json(result.string());
  EXPECT_EQ(r.at("status").text, "reached");
  EXPECT_NEAR(std::stod(r.at("final_position_error_m").text), 0.0, 1e-3);
  const CommandRun undo = run_commands("gui_undo", "move goal 0.45 -0.3 0.3\nmove goal 0.40 -0.3 0.3\nundo\n"
                                                   "screenshot /dev/null\nundo\nredo\nredo\nscreenshot /dev/null\nredo\n");
  EXPECT_EQ(undo.outcome.code, 2);  // the last redo has nothing to redo
  EXPECT_NE(undo.outcome.err.find("commands.txt:9: nothing to redo"), std::string::npos) << undo.outcome.err;
  EXPECT_DOUBLE_EQ(number(undo.probe, "goal[0]"), 0.40);
}

}  // namespace

namespace {

// Issue 18's GUI state items, from the probe (what the panel, the status bar
// and the view say and where the camera looks) of command-file runs.

const std::string kShelf = kSource + "/tests/gui/shelf_in_front.yaml";
const std::string kPerson = kSource + "/assets/scenarios/dynamic/person_reaches_across.yaml";

// A command file run on `scenario`, its probe and its last screenshot.
struct StateRun {
  Outcome outcome;
  vsnet::FlatJson probe;
  Image image;
};

StateRun run_state(const std::string& name, const std::string& scenario, const std::string& lines) {
  bool skip = false;
  const std::string prefix = display_prefix(skip);
  const fs::path dir = temp_dir(name);
  std::ofstream(dir / "commands.txt") << lines << "screenshot " << (dir / "shot.png").string() << "\n";
  StateRun r;
  r.outcome = run_gui(prefix, "gui " + scenario + " --commands " + (dir / "commands.txt").string() + " --probe " +
                                  (dir / "probe.json").string(), dir);
  if (fs::exists(dir / "probe.json")) r.probe = vsnet::read_flat_json((dir / "probe.json").string());
  r.image = load_png(dir / "shot.png");
  return r;
}

std::string probe_text(const vsnet::FlatJson& p, const std::string& key) {
  const auto it = p.find(key);
  return it == p.end() ? "(no " + key + " in the probe)" : it->second.text;
}

Eigen::Vector3f probe_vec(const vsnet::FlatJson& p, const std::string& key) {
  return {float(number(p, key + "[0]")), float(number(p, key + "[1]")), float(number(p, key + "[2]"))};
}

Eigen::AlignedBox3f probe_box(const vsnet::FlatJson& p, const std::string& key) {
  return {probe_vec(p, key + ".min"), probe_vec(p, key + ".max")};
}

// Where the probed camera puts a world point, in normalised device coordinates.
Eigen::Vector2f ndc(const vsnet::FlatJson& p, const Eigen::Vector3f& world) {
  Eigen::Matrix4f vp;
  for (int i = 0; i < 16; ++i) vp.data()[i] = static_cast<float>(number(p, "view_projection[" + std::to_string(i) + "]"));
  const Eigen::Vector4f c = vp * Eigen::Vector4f(world.x(), world.y(), world.z(), 1.0f);
  if (c.w() <= 0.0f) return {9.0f, 9.0f};
  return {c.x() / c.w(), c.y() / c.w()};
}

bool segment_hits_box(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::AlignedBox3f& box) {
  // dense sampling: the oracle for the GUI's slab test
  for (int i = 1; i < 2000; ++i)
    if (box.contains(a + (b - a) * (float(i) / 2000.0f))) return true;
  return false;
}

std::vector<Eigen::Vector3f> link_origins(const vsnet::FlatJson& p) {
  const vsnet::RobotModel model = vsnet::RobotModel::load_urdf(vsnet::bundled_urdf_path());
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) q[i] = number(p, "q[" + std::to_string(i) + "]");
  std::vector<Eigen::Vector3f> out;
  for (const Eigen::Isometry3d& pose : model.forward_kinematics(q)) out.push_back(pose.translation().cast<float>());
  return out;  // base at the origin in the scenarios below
}

TEST_F(Gui, TheDefaultCameraFramesTheRobotAndObstaclesAndSeesTheArmPastACabinet) {
  const StateRun r = run_state("gui_camera", kShelf, "");
  ASSERT_EQ(r.outcome.code, 0) << r.outcome.err;
  const Eigen::Vector3f eye = probe_vec(r.probe, "camera.eye");
  const Eigen::AlignedBox3f cabinet = probe_box(r.probe, "obstacles.cabinet.box");
  const Eigen::AlignedBox3f bench = probe_box(r.probe, "obstacles.bench.box");
  // the probe's boxes are the scenario's: the cabinet turned 45 degrees, the bench 1.6 m long
  EXPECT_NEAR(cabinet.sizes().x(), 0.4f * std::sqrt(2.0f), 1e-3f);
  EXPECT_NEAR(bench.sizes().x(), 1.6f, 1e-4f);
  // every link of the robot is in the view and no obstacle is in front of it
  for (const Eigen::Vector3f& link : link_origins(r.probe)) {
    const Eigen::Vector2f at = ndc(r.probe, link);
    EXPECT_TRUE(std::abs(at.x()) < 1.0f && std::abs(at.y()) < 1.0f) << "link at " << link.transpose() << " off screen";
    EXPECT_FALSE(segment_hits_box(eye, link, cabinet)) << "the cabinet hides the link at " << link.transpose();
    EXPECT_FALSE(segment_hits_box(eye, link, bench)) << "the bench hides the link at " << link.transpose();
  }
  // every corner of both obstacles (inside the map, y >= -1 m) is in the view
  for (const Eigen::AlignedBox3f& box : {cabinet, bench})
    for (int c = 0; c < 8; ++c) {
      Eigen::Vector3f corner = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(c));
      corner.y() = std::max(corner.y(), -1.0f);
      const Eigen::Vector2f at = ndc(r.probe, corner);
      EXPECT_TRUE(std::abs(at.x()) <= 1.0f && std::abs(at.y()) <= 1.0f) << "corner " << corner.transpose() << " off screen";
    }
}

TEST_F(Gui, ObstaclesHaveDistinctColoursAndMovingOnesAreDrawnWhereTheyAreNow) {
  const StateRun start = run_state("gui_moving_start", kPerson, "");
  const StateRun later = run_state("gui_moving_later", kPerson, "step 2000\n");
  ASSERT_EQ(later.outcome.code, 0) << later.outcome.err;
  const vsnet::Scenario scenario = vsnet::load_scenario(kPerson);
  std::vector<Eigen::Vector3f> colours;
  for (std::size_t i = 0; i < scenario.world.obstacles.size(); ++i) {
    const vsnet::ObstacleConfig& o = scenario.world.obstacles[i];
    const std::string key = "obstacles." + o.name;
    const Eigen::Vector3f colour = probe_vec(later.probe, key + ".colour");
    for (const Eigen::Vector3f& other : colours) EXPECT_GT((colour - other).norm(), 0.1f) << o.name;
    colours.push_back(colour);
    EXPECT_EQ(probe_text(later.probe, key + ".moving"), o.moves() ? "true" : "false") << o.name;
    // the box centre moved by the keyframes' linear interpolation at t = 2 s
    const Eigen::Vector3f moved = probe_box(later.probe, key + ".box").center() - probe_box(start.probe, key + ".box").center();
    Eigen::Vector3d expected = Eigen::Vector3d::Zero();
    if (o.moves()) {
      const auto& keys = o.motion.keyframes;
      Eigen::Vector3d from(o.pose.xyz[0], o.pose.xyz[1], o.pose.xyz[2]), at = from;
      double t_from = 0.0;
      for (const vsnet::Keyframe& k : keys) {
        const Eigen::Vector3d to(k.xyz[0], k.xyz[1], k.xyz[2]);
        if (k.t >= 2.0) {
          at = from + (to - from) * ((2.0 - t_from) / (k.t - t_from));
          break;
        }
        from = at = to, t_from = k.t;
      }
      expected = at - Eigen::Vector3d(o.pose.xyz[0], o.pose.xyz[1], o.pose.xyz[2]);
    }
    // boxes of turned shapes grow; their centres still follow the frame within a few mm
    EXPECT_LT((moved.cast<double>() - expected).norm(), 0.01) << o.name << " moved " << moved.transpose()
                                                              << ", the keyframes say " << expected.transpose();
  }
  EXPECT_GT(std::count_if(scenario.world.obstacles.begin(), scenario.world.obstacles.end(),
                          [](const vsnet::ObstacleConfig& o) { return o.moves(); }),
            0);
}

TEST_F(Gui, ThePanelCountsTasksAndTheClearanceIsLabelledNowAndMinimumSoFar) {
  const StateRun one = run_state("gui_labels", kDefault, "run\n");
  ASSERT_EQ(one.outcome.code, 0) << one.outcome.err;
  EXPECT_EQ(probe_text(one.probe, "task_label"), "task 1/1 reached");
  const std::string status = probe_text(one.probe, "status_clearance");
  EXPECT_EQ(status.rfind("clearance now ", 0), 0u) << status;
  EXPECT_NE(status.find(" mm, min so far "), std::string::npos) << status;
  EXPECT_NE(status.find(" mm (panda_"), std::string::npos) << status;
  EXPECT_EQ(probe_text(one.probe, "view_clearance").rfind("clearance now ", 0), 0u) << probe_text(one.probe, "view_clearance");

  const StateRun two = run_state("gui_labels_two", kSource + "/tests/scenarios_good/tasks.yaml", "step 1\n");
  EXPECT_EQ(probe_text(two.probe, "task_label"), "task 1/2");
  EXPECT_EQ(probe_text(two.probe, "status_clearance"), "clearance: no obstacles");
  const StateRun done = run_state("gui_labels_done", kSource + "/tests/scenarios_good/tasks.yaml", "run\nreplan\n");
  EXPECT_EQ(probe_text(done.probe, "task_label"), "task 2/2");  // the last task again, after a replan
}

TEST_F(Gui, OpenNamesTheNewFileInThePathAndSaveFields) {
  const std::string pole = kSource + "/assets/scenarios/whole_arm_pole.yaml";
  const StateRun r = run_state("gui_open_fields", kDefault, "step 10\nopen " + pole + "\n");
  ASSERT_EQ(r.outcome.code, 0) << r.outcome.err;
  EXPECT_EQ(probe_text(r.probe, "path"), pole);
  EXPECT_EQ(probe_text(r.probe, "open_path"), pole);
  EXPECT_EQ(probe_text(r.probe, "save_path"), "whole_arm_pole_edited.yaml");
}

TEST_F(Gui, TheSliceHasAColourScaleAndThePlotsATimeAxisAndWholeLabels) {
  const StateRun r = run_state("gui_scale_axis", kDefault, "step 1500\nslice 0.3\n");
  ASSERT_EQ(r.outcome.code, 0) << r.outcome.err;
  // the scale: dark red at 0 mm, deep blue at the far end, in the screenshot
  const double x = number(r.probe, "widgets.view.slice_scale.x"), y = number(r.probe, "widgets.view.slice_scale.y");
  const double w = number(r.probe, "widgets.view.slice_scale.w"), h = number(r.probe, "widgets.view.slice_scale.h");
  ASSERT_GT(w, 100.0);
  const unsigned char* near = r.image.at(int(x + 2), int(y + h / 2));
  const unsigned char* far = r.image.at(int(x + w - 3), int(y + h / 2));
  EXPECT_GT(near[0], near[2] + 60) << "red at 0 mm";
  EXPECT_GT(far[2], far[0] + 40) << "blue far from obstacles";
  // each plot: a time axis, and every legend label inside the plot
  int legends = 0;
  for (const std::string plot : {"cross-track", "joints", "tool speed", "controller"}) {
    const std::string k = "widgets.plots." + plot;
    ASSERT_TRUE(r.probe.count(k + ".time_axis.x")) << plot << " has no time axis";
    const double px = number(r.probe, k + ".x"), pw = number(r.probe, k + ".w");
    for (const auto& [key, value] : r.probe) {
      if (key.rfind(k + ".legend.", 0) != 0 || key.size() < 2 || key.substr(key.size() - 2) != ".x") continue;
      const std::string item = key.substr(0, key.size() - 2);
      ++legends;
      EXPECT_GE(std::stod(value.text), px) << item;
      EXPECT_LE(std::stod(value.text) + number(r.probe, item + ".w"), px + pw) << item << " is cut by the plot's edge";
    }
  }
  EXPECT_GE(legends, 1 + 7 + 2 + 2);
}

}  // namespace
