#include "vsnet/app/gui_input.h"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <set>
#include <utility>

namespace vsnet {

InputTrickle::InputTrickle(GLFWwindow* window) : window_(window) {
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, &InputTrickle::on_key);
  glfwSetCharCallback(window_, &InputTrickle::on_char);
  glfwSetMouseButtonCallback(window_, &InputTrickle::on_button);
  glfwSetCursorPosCallback(window_, &InputTrickle::on_move);
  glfwGetCursorPos(window_, &x_, &y_);
}

InputTrickle::~InputTrickle() {
  // ImGui's own again, for the frames after this one
  glfwSetKeyCallback(window_, ImGui_ImplGlfw_KeyCallback);
  glfwSetCharCallback(window_, ImGui_ImplGlfw_CharCallback);
  glfwSetMouseButtonCallback(window_, ImGui_ImplGlfw_MouseButtonCallback);
  glfwSetCursorPosCallback(window_, nullptr);
  glfwSetWindowUserPointer(window_, nullptr);
}

InputTrickle* InputTrickle::of(GLFWwindow* window) { return static_cast<InputTrickle*>(glfwGetWindowUserPointer(window)); }

void InputTrickle::on_key(GLFWwindow* window, int key, int scancode, int action, int mods) {
  if (InputTrickle* self = of(window)) self->queue_.push_back({Event::Kind::Key, key, scancode, action, mods, 0, 0, 0});
}
void InputTrickle::on_char(GLFWwindow* window, unsigned int c) {
  if (InputTrickle* self = of(window)) self->queue_.push_back({Event::Kind::Char, 0, 0, 0, 0, c, 0, 0});
}
void InputTrickle::on_button(GLFWwindow* window, int button, int action, int mods) {
  if (InputTrickle* self = of(window)) self->queue_.push_back({Event::Kind::Button, button, 0, action, mods, 0, 0, 0});
}
void InputTrickle::on_move(GLFWwindow* window, double x, double y) {
  if (InputTrickle* self = of(window)) self->queue_.push_back({Event::Kind::Move, 0, 0, 0, 0, 0, x, y});
}

void InputTrickle::deliver() {
  std::set<int> keys_changed;
  bool buttons_changed[5] = {false, false, false, false, false};
  bool any_button = false, any_key = false, any_char = false;
  while (!queue_.empty()) {
    const Event& e = queue_.front();
    if (e.kind == Event::Kind::Move) {
      if (any_button) break;  // the click is released where it was made
      x_ = e.x, y_ = e.y;
    } else if (e.kind == Event::Kind::Button) {
      if (e.code < 0 || e.code >= 5) {
        queue_.pop_front();
        continue;
      }
      if (buttons_changed[e.code]) break;
      buttons_changed[e.code] = any_button = true;
      down_[e.code] = e.action == GLFW_PRESS;
    } else if (e.kind == Event::Kind::Key) {
      // a text field reads its characters before its editing keys (Enter,
      // Backspace, ctrl+a): keep the two in separate frames; a plain letter
      // key edits nothing, so typing runs at one character a frame or faster
      const bool editing = (e.mods & (GLFW_MOD_CONTROL | GLFW_MOD_ALT | GLFW_MOD_SUPER)) != 0 ||
                           e.code < GLFW_KEY_SPACE || e.code > GLFW_KEY_GRAVE_ACCENT;
      if ((editing && any_char) || (e.action != GLFW_REPEAT && keys_changed.count(e.code))) break;
      if (e.action != GLFW_REPEAT) keys_changed.insert(e.code);
      any_key |= editing;
      ImGui_ImplGlfw_KeyCallback(window_, e.code, e.scancode, e.action, e.mods);
      if (e.action != GLFW_RELEASE) presses_.push_back({e.code, e.mods});
    } else {
      if (any_key) break;
      any_char = true;
      ImGui_ImplGlfw_CharCallback(window_, e.character);
    }
    queue_.pop_front();
  }
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = ImVec2(static_cast<float>(x_), static_cast<float>(y_));
  for (int b = 0; b < 5; ++b) io.MouseDown[b] = down_[b];
}

std::deque<InputTrickle::KeyPress> InputTrickle::take_presses() { return std::exchange(presses_, {}); }

}  // namespace vsnet
