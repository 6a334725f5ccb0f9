#pragma once
// `vsnet gui [SCENARIO.yaml] [--frames N --screenshot FILE.png] [--commands FILE]`:
// the interactive desktop simulator (GLFW, OpenGL 3.3 core, Dear ImGui), a
// thin view over the same Simulation that `vsnet run` drives.

namespace vsnet {

int gui_command(int argc, char** argv);

/// The text of `vsnet gui --help`.
extern const char* const kGuiHelp;

}  // namespace vsnet
