#pragma once
// Command-line parsing shared by the vsnet subcommands.

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace vsnet {

/// A usage mistake: exit 2 with the message and a pointer to --help.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> options;

  bool has(const std::string& key) const { return options.count(key) > 0; }
  /// The last value given for `key`, or `fallback`.
  std::string get(const std::string& key, const std::string& fallback = "") const;
  /// Every value given for a repeatable option, in order.
  std::vector<std::string> all(const std::string& key) const;
};

/// Parses `--key value`, `--key=value` and `--flag` from argv[first..]; an
/// option in neither list is a UsageError.
Args parse_args(int argc, char** argv, int first, const std::vector<std::string>& with_value,
                const std::vector<std::string>& flags);

int parse_positive_int(const Args& args, const std::string& key, int fallback);
double parse_positive_double(const Args& args, const std::string& key, double fallback);

/// Creates the output folder `dir` (of option --`key`) and checks that files
/// can be made in it: a path through a file, an unwritable or a read-only
/// place is a UsageError naming it (exit 2), before anything runs.
void prepare_out_dir(const std::string& dir, const std::string& key);

}  // namespace vsnet
