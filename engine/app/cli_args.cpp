#include "vsnet/app/cli_args.h"

#include <algorithm>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace vsnet {

std::string Args::get(const std::string& key, const std::string& fallback) const {
  auto it = options.find(key);
  return it == options.end() || it->second.empty() ? fallback : it->second.back();
}

std::vector<std::string> Args::all(const std::string& key) const {
  auto it = options.find(key);
  return it == options.end() ? std::vector<std::string>{} : it->second;
}

Args parse_args(int argc, char** argv, int first, const std::vector<std::string>& with_value,
                const std::vector<std::string>& flags) {
  Args args;
  auto listed = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      args.positional.push_back(a);
      continue;
    }
    std::string key = a.substr(2), value;
    const auto eq = key.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
    }
    if (listed(flags, key)) {
      if (inline_value) throw UsageError("--" + key + " takes no value");
      args.options[key].push_back("");
    } else if (listed(with_value, key)) {
      if (!inline_value) {
        if (i + 1 >= argc) throw UsageError("--" + key + " needs a value");
        value = argv[++i];
      }
      args.options[key].push_back(value);
    } else {
      throw UsageError("unknown option --" + key);
    }
  }
  return args;
}

namespace {

// The option's text parsed whole by `parse` (std::stoi or std::stod);
// `accept` says whether the value is in range. A bad text or value is a
// UsageError that names the option and what it expected.
template <typename T, typename Parse, typename Accept>
T parse_option(const Args& args, const std::string& key, T fallback, Parse parse, Accept accept,
               const char* expected) {
  if (!args.has(key)) return fallback;
  const std::string text = args.get(key);
  std::size_t used = 0;
  T value = 0;
  try {
    value = parse(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !accept(value))
    throw UsageError("--" + key + ": expected " + expected + ", got \"" + text + "\"");
  return value;
}

}  // namespace

int parse_positive_int(const Args& args, const std::string& key, int fallback) {
  return parse_option(
      args, key, fallback, [](const std::string& text, std::size_t* used) { return std::stoi(text, used); },
      [](int value) { return value >= 1; }, "a positive integer");
}

double parse_positive_double(const Args& args, const std::string& key, double fallback) {
  return parse_option(
      args, key, fallback, [](const std::string& text, std::size_t* used) { return std::stod(text, used); },
      [](double value) { return value > 0 && std::isfinite(value); }, "a positive number");
}

void prepare_out_dir(const std::string& dir, const std::string& key) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw UsageError("--" + key + " " + dir + ": cannot create the folder: " + ec.message());
  if (!std::filesystem::is_directory(dir)) throw UsageError("--" + key + " " + dir + ": not a folder");
  // access(W_OK) says yes to root on a read-only mount: make a file to know
  const std::string probe = (std::filesystem::path(dir) / ".vsnet_write_probe").string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw UsageError("--" + key + " " + dir + ": cannot write in the folder: " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace vsnet
