#pragma once
// The GUI's one command language and its one dispatcher. A `--commands` file
// line, a panel button, a key and a handle drag all become the same words
// (`replan`, `set KEY VALUE`, `move goal X Y Z`, ...), queued during the
// frame and run by run_command between frames. Numbers are parsed strictly:
// the whole word must be one finite number, or the line is refused.

#include <string>
#include <vector>

namespace vsnet {

class GuiSession;

/// What only a window can do; the app implements it, a headless caller
/// passes nullptr and those verbs are refused.
class GuiWindow {
 public:
  virtual ~GuiWindow() = default;
  /// Writes the next frame to `path` (and the probe); false with `error`.
  virtual bool screenshot(const std::string& path, std::string& error) = 0;
  /// Renders n frames while playing.
  virtual void frames(long long n) = 0;
  virtual void set_speed(double speed) = 0;
  virtual void set_playing(bool playing) = 0;
  virtual void toggle_playing() = 0;
  /// `show NAME on|off`, `slice Z`, `camera YAW PITCH DISTANCE [X Y Z]`, `camera reset`.
  virtual bool view(const std::vector<std::string>& words, std::string& error) = 0;
  /// Asks to quit (the app may ask about unsaved changes first).
  virtual void quit() = 0;
};

/// Strict number parsing for command words: the whole text is one finite
/// decimal number ("1e-3", "-0.5"); "", "1x", "nan", "inf", "0x10" are not.
bool parse_number(const std::string& text, double& out);
/// A whole non-negative integer ("300"); "3.5", "-1", "1e3" are not.
bool parse_count(const std::string& text, long long& out);

/// Splits a command line into words; `#` starts a comment.
std::vector<std::string> split_command(const std::string& line);

/// A line of a command file, for file:line messages.
struct CommandLine {
  int line = 0;
  std::vector<std::string> words;
};
/// The non-empty lines of `path`; throws UsageError when unreadable.
std::vector<CommandLine> read_command_file(const std::string& path);

/// Runs one command. False with `error` on a bad line (unknown verb, wrong
/// arguments, a refused edit or replan). The verbs:
///   open PATH [VARIANT] | variant NAME | set KEY VALUE | plugin STAGE NAME |
///   move goal|OBSTACLE X Y Z | undo | redo | replan | reset | step N | run |
///   save FILE.yaml | result FILE.json
/// and with a window: screenshot FILE.png | frames N | speed X | play | pause |
///   toggle | show NAME on|off | slice Z | camera ... | quit
bool run_command(GuiSession& session, GuiWindow* window, const std::vector<std::string>& words,
                 std::string& error);

/// The verbs, for the help text and the unknown-verb message.
extern const char* const kCommandVerbs;

}  // namespace vsnet
