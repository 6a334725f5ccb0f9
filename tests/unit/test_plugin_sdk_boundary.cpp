// The plugin SDK boundary: a plugin under plugins/ includes nothing of the
// engine but the SDK headers (kSdkHeaders, plugin_api.h), and the SDK is
// closed: its headers include only each other. Fails with the file, the
// line and the header that crosses the boundary.
//
// The boundary is vsnet's engine: a third-party library a plugin links
// itself (the ompl planner's <ompl/...>, installed by scripts/setup.sh) is
// the plugin's own dependency, not the engine's, and is not checked here;
// a quoted include must name a file that exists relative to the including
// file (the ompl planner reuses ../rrt_connect/rrt_connect_planner.h, a
// plugin's source, never an engine header).
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "vsnet/plugin/plugin_api.h"

namespace vsnet {
namespace {

namespace fs = std::filesystem;

const std::set<std::string>& sdk() {
  static const std::set<std::string> headers(std::begin(kSdkHeaders), std::end(kSdkHeaders));
  return headers;
}

struct Include {
  int line;
  std::string header;
};

// Every #include "..." or #include <vsnet/...> of a file.
std::vector<Include> includes_of(const fs::path& file) {
  static const std::regex directive(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<Include> out;
  std::ifstream in(file);
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    std::smatch m;
    if (!std::regex_search(text, m, directive)) continue;
    const std::string header = m[2];
    if (m[1] == "\"" || header.rfind("vsnet/", 0) == 0) out.push_back({line, header});
  }
  return out;
}

TEST(PluginSdkBoundary, EveryPluginIncludesOnlyTheSdkAndItsOwnFiles) {
  const fs::path root = fs::path(VSNET_SOURCE_DIR) / "plugins";
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension();
    if (ext != ".h" && ext != ".cpp" && ext != ".hpp" && ext != ".cc") continue;
    ++files;
    for (const Include& inc : includes_of(entry.path())) {
      // a plugin's own files sit beside it
      if (fs::exists(entry.path().parent_path() / inc.header)) continue;
      EXPECT_TRUE(sdk().count(inc.header))
          << entry.path().string() << ":" << inc.line << ": includes \"" << inc.header
          << "\", which is not in the plugin SDK (kSdkHeaders in vsnet/plugin/plugin_api.h)";
    }
  }
  EXPECT_GE(files, 9) << "no plugin sources found under " << root;
}

TEST(PluginSdkBoundary, TheSdkHeadersIncludeOnlyEachOther) {
  const fs::path engine = fs::path(VSNET_SOURCE_DIR) / "engine";
  for (const std::string& header : sdk()) {
    const fs::path file = engine / fs::path(header).lexically_relative("vsnet");
    ASSERT_TRUE(fs::exists(file)) << header << " is listed in kSdkHeaders but does not exist";
    for (const Include& inc : includes_of(file)) {
      EXPECT_TRUE(sdk().count(inc.header))
          << file.string() << ":" << inc.line << ": the SDK header includes \"" << inc.header
          << "\", which is outside the SDK";
    }
  }
}

}  // namespace
}  // namespace vsnet
