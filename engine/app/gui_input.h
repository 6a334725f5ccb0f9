#pragma once
// Input that no frame loses. ImGui 1.86 (Debian 12) reads the keys and mouse
// buttons as "down at the frame's start": a click or a key press that begins
// and ends within one frame, or two clicks in one frame, vanish or land at
// the wrong place (`xdotool key space` did nothing; fast clicks were lost
// while a replan kept a frame busy). This queue takes GLFW's key, character,
// mouse-button and cursor events as they come and hands them to ImGui a few
// at a time: at most one change of each key or button per frame, and no
// cursor move after a button change within the same frame, so every press
// is seen down for a frame and every click is released where it was made.

#include <deque>
#include <map>

struct GLFWwindow;

namespace vsnet {

class InputTrickle {
 public:
  /// Installs the key, char, mouse-button and cursor callbacks on `window`
  /// (after ImGui's backend was initialised: it forwards to ImGui's).
  explicit InputTrickle(GLFWwindow* window);
  ~InputTrickle();
  InputTrickle(const InputTrickle&) = delete;
  InputTrickle& operator=(const InputTrickle&) = delete;

  /// Between ImGui_ImplGlfw_NewFrame and ImGui::NewFrame: delivers this
  /// frame's share of the queue and sets the mouse position and buttons.
  void deliver();
  /// Events still waiting for a frame.
  bool pending() const { return !queue_.empty(); }

  struct KeyPress {
    int key, mods;
  };
  /// The key presses delivered since the last call (for the app's shortcuts).
  std::deque<KeyPress> take_presses();

 private:
  struct Event {
    enum class Kind { Key, Char, Button, Move } kind;
    int code = 0, scancode = 0, action = 0, mods = 0;
    unsigned int character = 0;
    double x = 0.0, y = 0.0;
  };
  static InputTrickle* of(GLFWwindow* window);
  static void on_key(GLFWwindow* window, int key, int scancode, int action, int mods);
  static void on_char(GLFWwindow* window, unsigned int c);
  static void on_button(GLFWwindow* window, int button, int action, int mods);
  static void on_move(GLFWwindow* window, double x, double y);

  GLFWwindow* window_;
  std::deque<Event> queue_;
  std::deque<KeyPress> presses_;
  bool down_[5] = {false, false, false, false, false};  // mouse buttons as ImGui last saw them
  double x_ = -1e9, y_ = -1e9;                         // [px] window, as ImGui last saw it
};

}  // namespace vsnet
