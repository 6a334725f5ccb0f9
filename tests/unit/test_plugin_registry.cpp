// The loader: discovery, the refusals (each with its reason and file), name
// lookup errors, instance lifetime, and the listings behind `vsnet plugins`.
#include <cstdlib>
#include <filesystem>
#include <functional>

#include <gtest/gtest.h>

#include "stage_harness.h"

#include "vsnet/plugin/plugin_registry.h"

namespace vsnet {
namespace {

const std::string kPluginDir = VSNET_BINARY_DIR "/plugins";
const std::string kRefusedDir = VSNET_BINARY_DIR "/test_plugins/refused";

// The one diagnostic about `file`, or "" when there is none.
std::string diagnostic_for(const PluginRegistry& registry, const std::string& file) {
  std::string found;
  for (const std::string& line : registry.diagnostics()) {
    if (line.find("/" + file + ":") != std::string::npos) {
      EXPECT_TRUE(found.empty()) << "two diagnostics for " << file;
      found = line;
    }
  }
  return found;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PluginRegistry, RefusesWrongApiVersionWithBothNumbers) {
  PluginRegistry registry({kRefusedDir});
  EXPECT_EQ(diagnostic_for(registry, "libvsnet_planner_wrong_api.so"),
            "refused " + kRefusedDir + "/libvsnet_planner_wrong_api.so: built for plugin API version " +
                std::to_string(kPluginApiVersion + 1) + ", this engine implements version " +
                std::to_string(kPluginApiVersion) + "; rebuild the plugin against this engine");
  EXPECT_EQ(registry.lookup(PluginKind::Planner, "wrong_api"), nullptr);
}

// A plugin built against API 4 (the previous version) is refused before
// anything but its version is read, with both numbers and what to do.
TEST(PluginRegistry, RefusesAPluginBuiltAgainstApi4) {
  PluginRegistry registry({kRefusedDir});
  EXPECT_EQ(diagnostic_for(registry, "libvsnet_guidance_legacy_api4.so"),
            "refused " + kRefusedDir +
                "/libvsnet_guidance_legacy_api4.so: built for plugin API version 4, this engine implements "
                "version 5; rebuild the plugin against this engine");
}

TEST(PluginRegistry, RefusesWrongInfoSize) {
  PluginRegistry registry({kRefusedDir});
  EXPECT_EQ(diagnostic_for(registry, "libvsnet_planner_wrong_size.so"),
            "refused " + kRefusedDir + "/libvsnet_planner_wrong_size.so: PluginInfo has size " +
                std::to_string(sizeof(PluginInfo) + 8) + " bytes in the plugin, " +
                std::to_string(sizeof(PluginInfo)) +
                " in this engine (same API version, different headers); rebuild the plugin");
}

TEST(PluginRegistry, RefusesMissingEntryPoint) {
  PluginRegistry registry({kRefusedDir});
  EXPECT_EQ(diagnostic_for(registry, "libvsnet_planner_no_entry.so"),
            "refused " + kRefusedDir +
                "/libvsnet_planner_no_entry.so: missing entry point vsnet_plugin_info() (a plugin "
                "defines it with VSNET_PLUGIN(info))");
}

TEST(PluginRegistry, RefusesAFileThatIsNotALibrary) {
  PluginRegistry registry({kRefusedDir});
  const std::string d = diagnostic_for(registry, "libvsnet_planner_garbage.so");
  EXPECT_EQ(d.rfind("refused " + kRefusedDir + "/libvsnet_planner_garbage.so: cannot load: ", 0), 0u) << d;
}

TEST(PluginRegistry, RefusesAnInvalidDefaultAndSaysWhyOnLookup) {
  PluginRegistry registry({kRefusedDir});
  const std::string d = diagnostic_for(registry, "libvsnet_controller_bad_default.so");
  EXPECT_EQ(d, "refused " + kRefusedDir +
                   "/libvsnet_controller_bad_default.so: controller 'bad_default': parameter gain: "
                   "invalid default in the plugin's schema: expected a number in [0, 1] 1/s, got 2.5");
  EXPECT_EQ(message_of([&] { registry.find(PluginKind::Controller, "bad_default"); }),
            "controller plugin 'bad_default' was " + d + "; available controller plugins: throwing");
}

TEST(PluginRegistry, RefusesTheSecondOfTwoPluginsWithTheSameName) {
  PluginRegistry registry({kRefusedDir});
  EXPECT_EQ(diagnostic_for(registry, "libvsnet_guidance_twin_b.so"),
            "refused " + kRefusedDir + "/libvsnet_guidance_twin_b.so: duplicate guidance 'twin'; the one in " +
                kRefusedDir + "/libvsnet_guidance_twin_a.so comes first on the search path and is used");
  EXPECT_STREQ(registry.find(PluginKind::Guidance, "twin").version, "a");
  EXPECT_EQ(diagnostic_for(registry, "libvsnet_guidance_twin_a.so"), "");
}

TEST(PluginRegistry, EarlierDirectoriesWinAndADirectoryGivenTwiceIsReadOnce) {
  PluginRegistry registry({kPluginDir, kPluginDir, kRefusedDir});
  ASSERT_NE(registry.lookup(PluginKind::Controller, "dls"), nullptr);
  for (const std::string& line : registry.diagnostics()) {
    EXPECT_EQ(line.find(kPluginDir), std::string::npos) << line;
  }
  EXPECT_EQ(registry.plugins().size(), registry.of_kind(PluginKind::Planner).size() +
                                           registry.of_kind(PluginKind::Trajectory).size() +
                                           registry.of_kind(PluginKind::Guidance).size() +
                                           registry.of_kind(PluginKind::Controller).size());
}

TEST(PluginRegistry, MissingDirectoryIsADiagnostic) {
  PluginRegistry registry({"/nonexistent/vsnet"});
  ASSERT_EQ(registry.diagnostics().size(), 1u);
  EXPECT_EQ(registry.diagnostics()[0], "plugin directory /nonexistent/vsnet does not exist");
  EXPECT_TRUE(registry.plugins().empty());
}

TEST(PluginRegistry, UnknownNameListsTheAvailablePluginsOfThatKind) {
  PluginRegistry registry({kPluginDir});
  const std::string m = message_of([&] { registry.find(PluginKind::Controller, "qp_sfot"); });
  EXPECT_EQ(m.rfind("unknown controller plugin 'qp_sfot' (searched " + kPluginDir + "); available controller plugins: ", 0), 0u) << m;
  EXPECT_NE(m.find("dls"), std::string::npos) << m;
  EXPECT_EQ(m.find("polyline"), std::string::npos) << m;  // only plugins of that kind
}

TEST(PluginRegistry, WrongKindForTheStage) {
  PluginRegistry registry({kPluginDir});
  const std::string m = message_of([&] { registry.create_planner("polyline"); });
  EXPECT_EQ(m.rfind("planner plugin 'polyline': 'polyline' (" + kPluginDir +
                        "/libvsnet_trajectory_polyline.so) is a trajectory plugin, not a planner "
                        "plugin; available planner plugins: ",
                    0),
            0u)
      << m;
}

TEST(PluginRegistry, ParamsMustMatchThePlugin) {
  PluginRegistry registry({kPluginDir});
  const Params dls = registry.make_params(PluginKind::Controller, "dls");
  EXPECT_EQ(message_of([&] { registry.create_guidance("pursuit", dls); }),
            "guidance plugin 'pursuit': parameters were validated for controller plugin 'dls'");
}

TEST(PluginRegistry, CreateFailureCarriesThePluginsMessage) {
  PluginRegistry registry({kRefusedDir});
  EXPECT_EQ(message_of([&] { registry.create_controller("throwing"); }),
            "controller plugin 'throwing' (" + kRefusedDir +
                "/libvsnet_controller_throwing.so) failed to create an instance: cannot configure: "
                "the flux capacitor is missing");
  // an engine exception (ParamError) thrown inside the plugin is caught there too
  const Params p = registry.make_params(PluginKind::Controller, "throwing", {{"bad_lookup", "true"}});
  const std::string m = message_of([&] { registry.create_controller("throwing", p); });
  EXPECT_NE(m.find("failed to create an instance: no_such_parameter: no such parameter of 'throwing'"),
            std::string::npos)
      << m;
}

TEST(PluginRegistry, InstancesKeepTheirLibraryAlive) {
  PluginInstance<Trajectory> trajectory;
  {
    PluginRegistry registry({kPluginDir});
    trajectory = registry.create_trajectory("polyline");
  }
  // the registry is gone; the code of the instance must still be mapped
  ASSERT_TRUE(trajectory);
  Path path;
  path.waypoints = {Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0)};
  const Curve* curve = test::build(*trajectory, path);
  ASSERT_NE(curve, nullptr);
  EXPECT_DOUBLE_EQ(curve->length(), 1.0);
  EXPECT_STREQ(trajectory.info().name, "polyline");
  PluginInstance<Trajectory> moved = std::move(trajectory);
  EXPECT_FALSE(trajectory);
  EXPECT_TRUE(moved);
  moved.reset();
  EXPECT_FALSE(moved);
}

TEST(PluginRegistry, DefaultSearchPath) {
  ::setenv("VSNET_PLUGIN_PATH", "/a:/b::/c", 1);
  const auto dirs = PluginRegistry::default_search_path({"/x", "/y"});
  ::unsetenv("VSNET_PLUGIN_PATH");
  ASSERT_EQ(dirs.size(), 6u);
  EXPECT_EQ(dirs[0], "/x");
  EXPECT_EQ(dirs[1], "/y");
  EXPECT_EQ(dirs[2], "/a");
  EXPECT_EQ(dirs[3], "/b");
  EXPECT_EQ(dirs[4], "/c");
  EXPECT_EQ(dirs[5], kPluginDir);  // a build-tree engine uses the build's plugin folder
  EXPECT_EQ(PluginRegistry::default_search_path(), std::vector<std::string>{kPluginDir});
}

TEST(PluginRegistry, BaselinePluginsAreDiscoveredCleanly) {
  PluginRegistry registry(PluginRegistry::default_search_path());
  for (const std::string& line : registry.diagnostics()) ADD_FAILURE() << line;
  EXPECT_NE(registry.lookup(PluginKind::Planner, "straight_line"), nullptr);
  EXPECT_NE(registry.lookup(PluginKind::Trajectory, "polyline"), nullptr);
  EXPECT_NE(registry.lookup(PluginKind::Guidance, "pursuit"), nullptr);
  EXPECT_NE(registry.lookup(PluginKind::Controller, "dls"), nullptr);
}

TEST(PluginRegistry, Listings) {
  PluginRegistry registry({kPluginDir, kRefusedDir});
  const std::string json = to_json(registry);
  EXPECT_NE(json.find("\"schema\": \"vsnet.plugins/1\""), std::string::npos);
  EXPECT_NE(json.find("{\"kind\": \"controller\", \"name\": \"dls\", \"version\": \"1.0.0\""),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("{\"name\": \"lambda\", \"type\": \"number\", \"default\": 0.05, \"unit\": \"\", "
                      "\"min\": 0, \"max\": null, \"choices\": null, \"doc\": "),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"diagnostics\": [\n    \"refused "), std::string::npos) << json;
  // balanced: a cheap well-formedness check without a JSON parser
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < json.size(); ++i) {
    if (json[i] == '\\') { ++i; continue; }
    if (json[i] == '"') in_string = !in_string;
    if (in_string) continue;
    if (json[i] == '{' || json[i] == '[') ++depth;
    if (json[i] == '}' || json[i] == ']') --depth;
    ASSERT_GE(depth, 0);
  }
  EXPECT_EQ(depth, 0);
  EXPECT_FALSE(in_string);

  const std::string text = to_text(registry);
  EXPECT_NE(text.find("controller plugins:\n"), std::string::npos) << text;
  EXPECT_NE(text.find("    lambda (number) = 0.05, in [0, inf]: damping"), std::string::npos) << text;
  EXPECT_NE(text.find("    v_max (number) = 0.15 m/s, in [0, inf]: "), std::string::npos) << text;
  EXPECT_NE(text.find("diagnostics:\n  refused "), std::string::npos) << text;
}

}  // namespace
}  // namespace vsnet
