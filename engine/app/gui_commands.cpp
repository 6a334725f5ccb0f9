#include "vsnet/app/gui_commands.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "vsnet/app/cli_args.h"
#include "vsnet/app/gui_session.h"
#include "vsnet/runner/json_writer.h"

namespace vsnet {

const char* const kCommandVerbs =
    "open, variant, set, plugin, move, undo, redo, replan, reset, step, run, save, result, "
    "screenshot, frames, speed, play, pause, toggle, show, slice, camera, quit";

bool parse_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  const char* first = text.data();
  const char* last = first + text.size();
  if (*first == '+') ++first;  // from_chars takes no plus sign
  const auto [end, ec] = std::from_chars(first, last, out, std::chars_format::general);
  return ec == std::errc() && end == last && std::isfinite(out);
}

bool parse_count(const std::string& text, long long& out) {
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size() && out >= 0;
}

std::vector<std::string> split_command(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line.substr(0, line.find('#')));
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

std::vector<CommandLine> read_command_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError(path + ": cannot read the command file");
  std::vector<CommandLine> out;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    auto words = split_command(line);
    if (!words.empty()) out.push_back({n, std::move(words)});
  }
  return out;
}

namespace {

std::string join(const std::vector<std::string>& words, std::size_t from) {
  std::string s;
  for (std::size_t i = from; i < words.size(); ++i) s += (i > from ? " " : "") + words[i];
  return s;
}

struct Call {
  GuiSession& session;
  GuiWindow* window;
  const std::vector<std::string>& words;
  std::string& error;

  std::size_t size() const { return words.size(); }
  bool usage(const std::string& text) const {
    error = "expected " + text;
    return false;
  }
  bool result(bool ok) const {
    if (!ok) error = session.error();
    return ok;
  }
  bool needs_window() const {
    if (window) return true;
    error = "\"" + words[0] + "\" needs the window";
    return false;
  }
};

using Verb = std::function<bool(const Call&)>;

bool file_verb(const Call& c) {
  const std::string& verb = c.words[0];
  if (verb == "open") {
    if (c.size() < 2 || c.size() > 3) return c.usage("open PATH [VARIANT]");
    return c.result(c.session.open(c.words[1], c.size() == 3 ? c.words[2] : ""));
  }
  if (verb == "variant") {
    if (c.size() != 2) return c.usage("variant NAME");
    return c.result(c.session.select_variant(c.words[1]));
  }
  if (verb == "save") {
    if (c.size() != 2) return c.usage("save FILE.yaml");
    return c.result(c.session.save(c.words[1]));
  }
  // result FILE.json
  if (c.size() != 2 || !c.session.sim()) return c.usage("result FILE.json, with a scenario open");
  std::ofstream out(c.words[1]);
  out << to_json(c.session.sim()->result());
  if (!out) return c.usage("a writable file for result, got " + c.words[1]);
  return true;
}

bool edit_verb(const Call& c) {
  const std::string& verb = c.words[0];
  if (verb == "set") {
    if (c.size() < 3) return c.usage("set KEY VALUE");
    return c.result(c.session.set(c.words[1], join(c.words, 2)));
  }
  if (verb == "plugin") {
    if (c.size() != 3) return c.usage("plugin STAGE NAME");
    for (Stage stage : kStages)
      if (c.words[1] == to_string(stage)) return c.result(c.session.set_plugin(stage, c.words[2]));
    return c.usage("a stage: planner, trajectory, guidance or controller, got \"" + c.words[1] + "\"");
  }
  if (verb == "move") {
    Eigen::Vector3d p;
    if (c.size() != 5 || !parse_number(c.words[2], p.x()) || !parse_number(c.words[3], p.y()) ||
        !parse_number(c.words[4], p.z()))
      return c.usage("move goal|OBSTACLE X Y Z (m)");
    return c.result(c.session.move(c.words[1], p));
  }
  if (c.size() != 1) return c.usage(verb + " (no arguments)");
  return c.result(verb == "undo" ? c.session.undo() : c.session.redo());
}

bool run_verb(const Call& c) {
  const std::string& verb = c.words[0];
  if (verb == "step") {
    long long ticks = 0;
    if (c.size() != 2 || !parse_count(c.words[1], ticks)) return c.usage("step N (ticks, a whole number)");
    if (!c.session.sim()) return c.usage("an open scenario before step");
    c.session.step(ticks);
    return true;
  }
  if (c.size() != 1) return c.usage(verb + " (no arguments)");
  if (verb == "replan") return c.result(c.session.replan());
  if (verb == "reset") return c.result(c.session.reset());
  c.session.run_to_end();
  return true;
}

bool window_verb(const Call& c) {
  if (!c.needs_window()) return false;
  const std::string& verb = c.words[0];
  if (verb == "screenshot") {
    if (c.size() != 2) return c.usage("screenshot FILE.png");
    return c.window->screenshot(c.words[1], c.error);
  }
  if (verb == "frames") {
    long long n = 0;
    if (c.size() != 2 || !parse_count(c.words[1], n) || n == 0) return c.usage("frames N (N > 0)");
    c.window->frames(n);
    return true;
  }
  if (verb == "speed") {
    double s = 0.0;
    if (c.size() != 2 || !parse_number(c.words[1], s) || !(s > 0)) return c.usage("speed X (X > 0, e.g. 0.1 or 10)");
    c.window->set_speed(s);
    return true;
  }
  if (verb == "show" || verb == "slice" || verb == "camera") return c.window->view(c.words, c.error);
  if (c.size() != 1) return c.usage(verb + " (no arguments)");
  if (verb == "quit") c.window->quit();
  else if (verb == "toggle") c.window->toggle_playing();
  else c.window->set_playing(verb == "play");
  return true;
}

const std::map<std::string, Verb>& verbs() {
  static const std::map<std::string, Verb> table = {
      {"open", file_verb},     {"variant", file_verb},  {"save", file_verb},      {"result", file_verb},
      {"set", edit_verb},      {"plugin", edit_verb},   {"move", edit_verb},      {"undo", edit_verb},
      {"redo", edit_verb},     {"replan", run_verb},    {"reset", run_verb},      {"step", run_verb},
      {"run", run_verb},       {"screenshot", window_verb}, {"frames", window_verb}, {"speed", window_verb},
      {"play", window_verb},   {"pause", window_verb},  {"toggle", window_verb},  {"show", window_verb},
      {"slice", window_verb},  {"camera", window_verb}, {"quit", window_verb}};
  return table;
}

}  // namespace

bool run_command(GuiSession& session, GuiWindow* window, const std::vector<std::string>& words, std::string& error) {
  if (words.empty()) return true;
  const auto it = verbs().find(words[0]);
  if (it == verbs().end()) {
    error = "unknown command \"" + words[0] + "\" (" + kCommandVerbs + ")";
    return false;
  }
  return it->second(Call{session, window, words, error});
}

}  // namespace vsnet
