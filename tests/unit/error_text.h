#pragma once
// What an error says, for the tests that compare messages
// (test_input_bounds.cpp, test_plugin_params.cpp, test_plugin_registry.cpp,
// test_scenario.cpp, test_scenario_robot.cpp).
#include <exception>
#include <string>

namespace vsnet::test {

/// The what() of the `Error` that `f` throws, or "(no error)". Any other
/// exception passes through (and fails the test).
template <class Error = std::exception, class Fn>
std::string error_text(Fn&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace vsnet::test

namespace vsnet::test {

/// `text` without its leading `prefix`; unchanged when it does not start
/// with it ("(no error)" among others).
inline std::string after_prefix(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0 ? text.substr(prefix.size()) : text;
}

}  // namespace vsnet::test
