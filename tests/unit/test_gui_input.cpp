// `vsnet gui` under real hands: a private Xvfb server, the GUI started as a
// user would (no --frames, no --commands), and real X input events from
// xdotool (XTest): buttons pressed, keys typed, handles dragged, fields
// edited, files opened and saved. Every widget and handle is found from the
// GUI's own layout (--probe writes their window rectangles after each
// frame), never from hard-coded pixels. The test fails when the GUI dies
// (issue 20: Reset and Replan crashed it with SIGSEGV in 5 of 5 such runs).
// Skips when Xvfb or xdotool is missing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_harness.h"
#include "vsnet/runner/json_reader.h"
#include "vsnet/scenario/scenario.h"

namespace {

using namespace cli_harness;
using Clock = std::chrono::steady_clock;

bool installed(const char* tool) { return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0; }

pid_t spawn(const std::vector<std::string>& argv, const std::string& display, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setenv("DISPLAY", display.c_str(), 1);
    ::setenv("XDG_CONFIG_HOME", (log.parent_path() / "config").c_str(), 1);  // no recent-files of the user
    FILE* out = std::freopen(log.c_str(), "w", stderr);
    (void)out;
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  return pid;
}

// An X server of our own, so parallel tests never share a display.
class Display {
 public:
  explicit Display(const fs::path& dir) {
    for (int n = 300 + ::getpid() % 300; n < 700; ++n) {
      if (fs::exists("/tmp/.X11-unix/X" + std::to_string(n)) || fs::exists("/tmp/.X" + std::to_string(n) + "-lock")) continue;
      name_ = ":" + std::to_string(n);
      pid_ = spawn({"Xvfb", name_, "-screen", "0", "1280x800x24", "-nolisten", "tcp"}, "", dir / "xvfb.txt");
      for (int i = 0; i < 100 && !fs::exists("/tmp/.X11-unix/X" + std::to_string(n)); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (fs::exists("/tmp/.X11-unix/X" + std::to_string(n))) return;
      stop();
    }
  }
  ~Display() { stop(); }
  const std::string& name() const { return name_; }
  bool ok() const { return pid_ > 0; }

 private:
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  std::string name_;
  pid_t pid_ = -1;
};

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
};

class Gui {
 public:
  Gui(const Display& display, const fs::path& dir, const std::string& scenario)
      : display_(display.name()), dir_(dir), probe_(dir / "probe.json") {
    // VSNET_GUI_TEST_VSNET: another build of vsnet to drive (a sanitizer
    // build, see the README's GUI tests), VSNET_GUI_TEST_ARGS its extra arguments
    const char* binary = std::getenv("VSNET_GUI_TEST_VSNET");
    std::vector<std::string> argv = {binary && *binary ? binary : kVsnet, "gui", scenario, "--samples", "0",
                                     "--probe", probe_.string()};
    if (const char* extra = std::getenv("VSNET_GUI_TEST_ARGS")) {
      std::istringstream words(extra);
      for (std::string w; words >> w;) argv.push_back(w);
    }
    pid_ = spawn(argv, display_, dir / "gui_stderr.txt");
  }
  ~Gui() {
    if (alive()) ::kill(pid_, SIGKILL), ::waitpid(pid_, nullptr, 0);
  }

  // false once the process has ended; `status` then holds how
  bool alive() {
    if (ended_) return false;
    if (::waitpid(pid_, &status_, WNOHANG) == pid_) ended_ = true;
    return !ended_;
  }
  std::string how_it_ended() const {
    if (!ended_) return "(still running)\n" + slurp(dir_ / "gui_stderr.txt");
    if (WIFSIGNALED(status_)) return "killed by signal " + std::to_string(WTERMSIG(status_)) + "\n" + slurp(dir_ / "gui_stderr.txt");
    return "exit " + std::to_string(WEXITSTATUS(status_)) + "\n" + slurp(dir_ / "gui_stderr.txt");
  }
  int exit_code() const { return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1; }

  vsnet::FlatJson probe() {
    try {
      return vsnet::read_flat_json(probe_.string());
    } catch (const std::exception&) {
      return {};
    }
  }
  // Waits (up to `seconds`) until `done` holds on a probe written after now.
  bool wait(const std::function<bool(const vsnet::FlatJson&)>& done, double seconds = 30.0) {
    const auto until = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < until) {
      if (!alive()) return false;
      const vsnet::FlatJson p = probe();
      if (!p.empty() && done(p)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
    }
    return false;
  }
  double value(const std::string& key) { return number(probe(), key); }
  Rect widget(const std::string& name) {
    const vsnet::FlatJson p = probe();
    const std::string k = "widgets." + name + ".";
    return {number(p, k + "x"), number(p, k + "y"), number(p, k + "w"), number(p, k + "h")};
  }

  void xdo(const std::string& args) const {
    const std::string cmd = "DISPLAY=" + display_ + " xdotool " + args + " >/dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  // a left click at the widget's centre (or at fraction fx of its width)
  void click(const std::string& name, double fx = 0.5) {
    settle();  // a window that just appeared is placed in its second frame
    const Rect r = widget(name);
    ASSERT_FALSE(std::isnan(r.x)) << "no widget " << name << " in the probe";
    xdo("mousemove " + std::to_string(int(r.x + fx * r.w)) + " " + std::to_string(int(r.y + r.h / 2)) + " click 1");
  }
  // Waits until the GUI has drawn two more frames: it took the last input
  // (a replan can keep one frame busy for a while; keys typed into a field
  // in the frame that activates it are the field's only from the next one).
  void settle() {
    const double start = value("frames");
    double last = start;
    auto changed = Clock::now();
    while (alive() && Clock::now() - changed < std::chrono::milliseconds(300)) {
      const double now = value("frames");
      if (now >= start + 2) return;
      if (now != last) last = now, changed = Clock::now();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  // clicks a text field, replaces its text and presses Return
  void type_into(const std::string& name, const std::string& text, double fx = 0.5) {
    click(name, fx);
    settle();
    // ctrl held across frames, as a hand does (xdotool's ctrl+a is one instant)
    xdo("keydown ctrl");
    settle();
    xdo("key a");
    settle();
    xdo("keyup ctrl");
    xdo("type --delay 5 '" + text + "'");
    xdo("key Return");
  }
  void drag(double x0, double y0, double dx, double dy) {
    xdo("mousemove " + std::to_string(int(x0)) + " " + std::to_string(int(y0)));
    std::this_thread::sleep_for(std::chrono::milliseconds(120));  // a frame to hover the handle
    xdo("mousedown 1");
    for (int i = 1; i <= 6; ++i) {
      xdo("mousemove " + std::to_string(int(x0 + dx * i / 6)) + " " + std::to_string(int(y0 + dy * i / 6)));
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
    }
    xdo("mouseup 1");
  }

 private:
  std::string display_;
  fs::path dir_, probe_;
  pid_t pid_ = -1;
  int status_ = 0;
  bool ended_ = false;
};

const std::string kDefault = kSource + "/assets/scenarios/default.yaml";
const std::string kPole = kSource + "/assets/scenarios/whole_arm_pole.yaml";

TEST(GuiInput, ButtonsKeysDragsFieldsFilesUnderRealInputDoNotCrash) {
  if (!installed("Xvfb") || !installed("xdotool")) GTEST_SKIP() << "needs Xvfb and xdotool (scripts/setup.sh)";
  const fs::path dir = temp_dir("gui_input");
  const Display display(dir);
  ASSERT_TRUE(display.ok()) << slurp(dir / "xvfb.txt");
  Gui gui(display, dir, kDefault);
  ASSERT_TRUE(gui.wait([](const vsnet::FlatJson& p) { return p.count("widgets.run.reset.x") > 0; }, 30)) << gui.how_it_ended();

  // play, and a short press of space pauses (a press shorter than a frame was lost)
  gui.click("run.play");
  ASSERT_TRUE(gui.wait([](const auto& p) { return text(p, "playing") == "true" && number(p, "t") > 0.2; })) << gui.how_it_ended();
  gui.xdo("key space");
  ASSERT_TRUE(gui.wait([](const auto& p) { return text(p, "playing") == "false"; })) << gui.how_it_ended();

  // Reset and Replan, paused and playing, many times (each replaces the Simulation)
  for (int round = 0; round < 4; ++round) {
    for (const char* button : {"run.reset", "run.replan", "run.replan", "run.reset"}) {
      const double generation = gui.value("generation");
      gui.click(button);
      ASSERT_TRUE(gui.wait([&](const auto& p) { return number(p, "generation") > generation; }))
          << button << " in round " << round << ": " << gui.how_it_ended();
    }
    gui.click("run.play");  // toggles: playing in rounds 0 and 2
    gui.click("run.step");
    gui.click("run.step100");
  }
  for (const char* key : {"r", "p", "p", "r", "space", "p", "space", "Right", "shift+Right"}) gui.xdo(std::string("key ") + key);
  ASSERT_TRUE(gui.wait([](const auto& p) { return number(p, "frames") > 0; })) << gui.how_it_ended();

  // a handle dragged in the 3D view moves the goal (and replans live)
  const double goal_x = gui.value("goal[0]"), goal_y = gui.value("goal[1]");
  gui.drag(gui.value("handles.goal.x"), gui.value("handles.goal.y"), 40, 25);
  ASSERT_TRUE(gui.wait([&](const auto& p) {
    return std::hypot(number(p, "goal[0]") - goal_x, number(p, "goal[1]") - goal_y) > 0.01 && text(p, "unsaved") == "true";
  })) << gui.how_it_ended();
  gui.drag(gui.value("handles.side_box.x"), gui.value("handles.side_box.y"), -30, 20);

  // the goal's ring turns it about z: grabbed at 0 degrees, let go at 90
  const double yaw = gui.value("goal_rpy[2]");
  const double x0 = gui.value("handles.goal.ring0[0]"), y0 = gui.value("handles.goal.ring0[1]");
  gui.drag(x0, y0, gui.value("handles.goal.ring90[0]") - x0, gui.value("handles.goal.ring90[1]") - y0);
  ASSERT_TRUE(gui.wait([&](const auto& p) {
    return std::abs(std::remainder(number(p, "goal_rpy[2]") - yaw - M_PI / 2, 2 * M_PI)) < 0.35;
  })) << "yaw " << yaw << " -> " << gui.value("goal_rpy[2]") << "\n" << gui.how_it_ended();

  // a number field takes one click, then typing
  gui.type_into("field.tasks.0.goal.xyz", "0.45", 1.0 / 6.0);
  ASSERT_TRUE(gui.wait([](const auto& p) { return std::abs(number(p, "goal[0]") - 0.45) < 1e-9; }))
      << "goal x after typing 0.45: " << gui.value("goal[0]") << "\n" << gui.how_it_ended();

  // save: the file is written, the edits count as saved, `vsnet run` reads it
  const fs::path saved = dir / "saved.yaml";
  gui.type_into("file.save_path", saved.string());
  gui.click("file.save");
  ASSERT_TRUE(gui.wait([](const auto& p) { return text(p, "unsaved") == "false"; })) << gui.how_it_ended();
  EXPECT_EQ(vsnet::load_scenario(saved.string()).tasks.at(0).goal.xyz[0], 0.45);

  // a screenshot to a folder that does not exist reports why; a good one is written
  gui.type_into("file.shot_path", (dir / "no_such_folder" / "x.png").string());
  gui.click("file.png");
  ASSERT_TRUE(gui.wait([](const auto& p) {
    return text(p, "message").find("cannot write") != std::string::npos && p.count("widgets.log.window.x") > 0;
  })) << gui.how_it_ended();
  gui.type_into("file.shot_path", (dir / "shot.png").string());
  gui.click("file.png");
  ASSERT_TRUE(gui.wait([&](const auto&) { return fs::exists(dir / "shot.png"); })) << gui.how_it_ended();

  // the failed screenshot opened the message log; Escape closes it
  gui.xdo("key Escape");
  ASSERT_TRUE(gui.wait([](const auto& p) { return p.count("widgets.log.window.x") == 0; })) << gui.how_it_ended();

  // opening another file with unsaved edits asks first; Discard opens it, paused
  gui.drag(gui.value("handles.goal.x"), gui.value("handles.goal.y"), -30, 0);
  ASSERT_TRUE(gui.wait([](const auto& p) { return text(p, "unsaved") == "true"; })) << gui.how_it_ended();
  gui.type_into("file.open_path", kPole);
  ASSERT_TRUE(gui.wait([](const auto& p) { return text(p, "confirm_open") == "true" && p.count("widgets.confirm.discard.x"); }))
      << gui.how_it_ended();
  gui.click("confirm.discard");
  ASSERT_TRUE(gui.wait([](const auto& p) { return text(p, "path") == kPole && text(p, "playing") == "false"; }))
      << gui.how_it_ended();
  // the file fields name the new file, not the one before (issue 18)
  gui.settle();
  EXPECT_EQ(text(gui.probe(), "open_path"), kPole);
  EXPECT_EQ(text(gui.probe(), "save_path"), "whole_arm_pole_edited.yaml");

  // the new file: every handle on screen and draggable, then replan and play
  ASSERT_TRUE(gui.wait([](const auto& p) { return p.count("handles.pole.x") > 0; })) << gui.how_it_ended();
  const double pole_y = gui.value("handles.pole.y");
  EXPECT_GT(pole_y, 0.0) << "the pole's handle is off-screen";
  gui.drag(gui.value("handles.pole.x"), pole_y, 25, 0);
  for (const char* button : {"run.replan", "run.play", "run.reset", "run.replan", "run.play"}) gui.click(button);
  ASSERT_TRUE(gui.wait([](const auto& p) { return number(p, "t") > 0.1; })) << gui.how_it_ended();

  // quit with unsaved edits asks; Discard quits cleanly
  gui.xdo("key ctrl+q");
  ASSERT_TRUE(gui.wait([](const auto& p) { return text(p, "confirm_open") == "true"; })) << gui.how_it_ended();
  gui.click("confirm.discard");
  for (int i = 0; i < 200 && gui.alive(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_FALSE(gui.alive()) << "the GUI did not quit";
  EXPECT_EQ(gui.exit_code(), 0) << gui.how_it_ended();
}

}  // namespace
