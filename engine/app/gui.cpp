// `vsnet gui`: the command line, the window and the batch mode (--frames,
// --commands) around GuiApp (gui_app.h).
#include "vsnet/app/gui.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "vsnet/app/cli_args.h"
#include "vsnet/app/gui_app.h"
#include "vsnet/runner/setup.h"

namespace vsnet {

const char* const kGuiHelp =
    "usage: vsnet gui [SCENARIO.yaml] [--variant V] [--frames N --screenshot FILE.png]\n"
    "                 [--commands FILE] [--speed X] [--size WxH] [--samples N] [--probe FILE.json]\n"
    "                 [--plugin-path DIR]...\n"
    "The interactive desktop simulator: the 3D view (robot, obstacles, map, distance-field\n"
    "slice, path, spline, tool trace, goal and approach frames, contacts, clearance), a panel\n"
    "(open, variants, plugins and their parameters, goal and obstacles, replan, play, speed,\n"
    "save, screenshot) and live plots, over the same runner as `vsnet run`. Without a file it\n"
    "opens the bundled default scenario.\n"
    "--frames N      render N frames while simulating (speed X, 1 by default: 1/60 s of\n"
    "                simulated time per frame at X=1), save --screenshot and exit; for tests\n"
    "                under xvfb-run -a -s \"-screen 0 1280x800x24\"\n"
    "--commands FILE run a command file first, one per line: open PATH [VARIANT] |\n"
    "                variant NAME | set KEY VALUE | plugin STAGE NAME | move goal|OBSTACLE X Y Z |\n"
    "                undo | redo | replan | reset | step N | run | save FILE.yaml |\n"
    "                result FILE.json | screenshot FILE.png | frames N | speed X | play |\n"
    "                pause | toggle | show grid|obstacles|voxels|slice|waypoints|spline|trace|\n"
    "                frames|clearance|handles on|off | slice Z | camera YAW PITCH DISTANCE\n"
    "                [X Y Z] | camera reset; then exit (unless --frames is given too). A bad\n"
    "                line (unknown verb, garbage number, refused edit or replan) exits 2\n"
    "                with FILE:LINE.\n"
    "--samples N     multisampling (default 4, 0 with --frames / --commands: software GL)\n"
    "--probe FILE    write the camera (view_projection, viewport), the robot's q, the session's\n"
    "                state and every widget's and handle's window rectangle as JSON: with\n"
    "                each screenshot (batch), after every frame (interactive), so tests find\n"
    "                the robot in the image and the widgets on the screen\n"
    "keys: space play/pause, right step (shift: 100), r reset, p replan, c camera,\n"
    "      l log, h help, ctrl+z/y undo/redo, ctrl+s save, ctrl+q quit\n"
    "exit: 0 done, 2 bad input or no display, 3 internal fault\n";

namespace {

constexpr int kExitOk = 0, kExitUsage = 2, kExitFault = 3;

// GLFW reports errors through a C callback; keep the last one for the message.
std::string g_glfw_error;
void on_glfw_error(int code, const char* text) { g_glfw_error = std::to_string(code) + ": " + text; }

void apply_style(ImGuiIO& io) {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0.0f;
  s.FrameRounding = 3.0f;
  s.GrabRounding = 3.0f;
  s.WindowBorderSize = 0.0f;
  s.FramePadding = ImVec2(6, 3);
  s.ItemSpacing = ImVec2(7, 5);
  s.IndentSpacing = 14.0f;
  ImVec4* c = s.Colors;
  c[ImGuiCol_WindowBg] = ImVec4(0.105f, 0.11f, 0.125f, 1.0f);
  c[ImGuiCol_ChildBg] = ImVec4(0.09f, 0.095f, 0.11f, 1.0f);
  c[ImGuiCol_FrameBg] = ImVec4(0.17f, 0.18f, 0.21f, 1.0f);
  c[ImGuiCol_FrameBgHovered] = ImVec4(0.23f, 0.25f, 0.29f, 1.0f);
  c[ImGuiCol_FrameBgActive] = ImVec4(0.26f, 0.30f, 0.36f, 1.0f);
  c[ImGuiCol_Header] = ImVec4(0.18f, 0.22f, 0.28f, 1.0f);
  c[ImGuiCol_HeaderHovered] = ImVec4(0.22f, 0.30f, 0.40f, 1.0f);
  c[ImGuiCol_HeaderActive] = ImVec4(0.24f, 0.36f, 0.50f, 1.0f);
  c[ImGuiCol_Button] = ImVec4(0.20f, 0.27f, 0.36f, 1.0f);
  c[ImGuiCol_ButtonHovered] = ImVec4(0.26f, 0.38f, 0.52f, 1.0f);
  c[ImGuiCol_ButtonActive] = ImVec4(0.30f, 0.46f, 0.64f, 1.0f);
  c[ImGuiCol_CheckMark] = ImVec4(0.45f, 0.72f, 1.0f, 1.0f);
  c[ImGuiCol_SliderGrab] = ImVec4(0.40f, 0.62f, 0.90f, 1.0f);
  c[ImGuiCol_TitleBgActive] = ImVec4(0.14f, 0.17f, 0.22f, 1.0f);
  c[ImGuiCol_Separator] = ImVec4(0.24f, 0.26f, 0.30f, 1.0f);
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (std::filesystem::exists(font)) io.Fonts->AddFontFromFileTTF(font, 15.0f);
}

std::string default_scenario() {
  // the bundled assets: <assets>/robots/panda.urdf -> <assets>/scenarios/default.yaml
  const std::filesystem::path urdf = bundled_urdf_path();
  return (urdf.parent_path().parent_path() / "scenarios" / "default.yaml").string();
}

struct GuiArgs {
  long long frames = 0;
  double speed = 1.0;
  int width = 1280, height = 800, samples = -1;
  bool batch = false;
  std::string scenario, variant, screenshot, probe, command_file;
  std::vector<CommandLine> commands;
  std::vector<std::string> plugin_path;
};

GuiArgs parse_gui_args(int argc, char** argv) {
  const Args args = parse_args(argc, argv, 2,
                               {"frames", "screenshot", "commands", "speed", "size", "variant", "plugin-path", "probe", "samples"}, {});
  if (args.positional.size() > 1) throw UsageError("gui takes at most one scenario file");
  GuiArgs g;
  g.frames = args.has("frames") ? parse_positive_int(args, "frames", 1) : 0;
  if (args.has("screenshot") && !g.frames && !args.has("commands"))
    throw UsageError("--screenshot needs --frames N (or use the screenshot command in --commands)");
  g.speed = args.has("speed") ? parse_positive_double(args, "speed", 1.0) : 1.0;
  if (args.has("size")) {
    const std::string size = args.get("size");
    const auto x = size.find('x');
    long long w = 0, h = 0;
    if (x == std::string::npos || !parse_count(size.substr(0, x), w) || !parse_count(size.substr(x + 1), h))
      throw UsageError("--size expects WxH, e.g. 1280x800, got \"" + size + "\"");
    g.width = static_cast<int>(std::min(w, 100000LL)), g.height = static_cast<int>(std::min(h, 100000LL));
  }
  if (g.width < 640 || g.height < 480) throw UsageError("--size must be at least 640x480");
  if (args.has("samples")) {
    long long samples = 0;
    if (!parse_count(args.get("samples"), samples) || samples > 16)
      throw UsageError("--samples expects a whole number from 0 to 16, got \"" + args.get("samples") + "\"");
    g.samples = static_cast<int>(samples);
  }
  g.command_file = args.get("commands");
  if (args.has("commands")) g.commands = read_command_file(g.command_file);
  g.batch = g.frames > 0 || args.has("commands");
  g.scenario = args.positional.empty() ? default_scenario() : args.positional[0];
  g.variant = args.get("variant");
  g.screenshot = args.get("screenshot");
  g.probe = args.get("probe");
  g.plugin_path = PluginRegistry::default_search_path(args.all("plugin-path"));
  return g;
}

GLFWwindow* create_window(const GuiArgs& g) {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  // multisampling is cheap on a GPU and slow in software GL (Xvfb): off for batch runs
  glfwWindowHint(GLFW_SAMPLES, g.samples >= 0 ? g.samples : (g.batch ? 0 : 4));
  GLFWwindow* window = glfwCreateWindow(g.width, g.height, "vsnet", nullptr, nullptr);
  if (!window) {
    glfwWindowHint(GLFW_SAMPLES, 0);  // some software GL stacks have no multisampled visual
    window = glfwCreateWindow(g.width, g.height, "vsnet", nullptr, nullptr);
  }
  return window;
}

// The command file, one line per frame so that screenshots show its state.
int run_command_file(GuiApp& app, const GuiArgs& g) {
  for (const CommandLine& line : g.commands) {
    std::string error;
    if (!app.run(line.words, error)) {
      std::fprintf(stderr, "error: %s:%d: %s\n", g.command_file.c_str(), line.line, error.c_str());
      return kExitUsage;
    }
    const std::string& verb = line.words[0];
    if (verb != "screenshot" && verb != "frames") app.frame();
  }
  return kExitOk;
}

int run_frames(GuiApp& app, const GuiArgs& g) {
  app.set_playing(true);
  for (long long f = 0; f + 1 < g.frames; ++f) app.frame();
  std::string error;
  if (!g.screenshot.empty()) {
    if (!app.screenshot(g.screenshot, error)) {
      std::fprintf(stderr, "error: %s\n", error.c_str());
      return kExitUsage;
    }
    std::fprintf(stderr, "wrote %s\n", g.screenshot.c_str());
  } else {
    app.frame();
  }
  if (const Simulation* sim = app.session().sim())
    std::printf("%s t=%.3f s after %lld frames\n", sim->done() ? to_string(sim->result().status) : "running",
                app.session().time(), g.frames);
  return kExitOk;
}

int run_app(GLFWwindow* window, const GuiArgs& g) {
  GuiOptions options;
  options.batch = g.batch;
  options.speed = g.speed;
  options.probe_path = g.probe;
  options.persist_recent = !g.batch;
  GuiApp app(window, g.plugin_path, options);
  std::string error;
  if (!app.init(error)) {
    std::fprintf(stderr, "error: OpenGL 3.3 core set-up failed: %s\n", error.c_str());
    return kExitFault;
  }
  if (!app.open(g.scenario, g.variant)) {
    std::fprintf(stderr, "error: %s\n", app.session().error().c_str());
    // interactive: show the window with the error and the path field
    if (g.batch) return kExitUsage;
  }
  int code = run_command_file(app, g);
  if (code == kExitOk && g.frames > 0) code = run_frames(app, g);
  if (code == kExitOk && !g.batch) app.loop();
  return code;
}

}  // namespace

int gui_command(int argc, char** argv) {
  const GuiArgs g = parse_gui_args(argc, argv);
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) {
    std::fprintf(stderr, "error: cannot open a window (%s); without a display run it under xvfb-run -a vsnet gui ...\n",
                 g_glfw_error.c_str());
    return kExitUsage;
  }
  GLFWwindow* window = create_window(g);
  if (!window) {
    std::fprintf(stderr, "error: cannot create an OpenGL 3.3 core window (%s)\n", g_glfw_error.c_str());
    glfwTerminate();
    return kExitUsage;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(g.batch ? 0 : 1);
  glEnable(GL_MULTISAMPLE);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // a fixed layout: nothing to remember in the working directory
  apply_style(io);
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  const int code = run_app(window, g);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}

}  // namespace vsnet
