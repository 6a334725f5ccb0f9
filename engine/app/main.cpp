// The vsnet command: run, validate, plugins, check (ARCHITECTURE.md Part 1).
// Data goes to stdout, diagnostics to stderr. Exit codes: 0 success, 1 the
// run completed but failed, 2 bad input or usage, 3 internal fault.

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "vsnet/runner/trace_check.h"
#include "vsnet/runner/trace_writer.h"
#include "vsnet/app/cli_args.h"
#include "vsnet/app/compare.h"
#ifndef VSNET_WITHOUT_GUI
#include "vsnet/app/gui.h"
#endif
#include "vsnet/app/reach.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_registry.h"
#include "vsnet/runner/feasibility.h"
#include "vsnet/runner/map_setup.h"
#include "vsnet/runner/runner.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/scenario/scenario_variants.h"

namespace {

using namespace vsnet;

constexpr int kExitOk = 0, kExitUsage = 2, kExitFault = 3;

#ifdef VSNET_WITHOUT_GUI
// A build configured with -DVSNET_BUILD_GUI=OFF (the sanitizer build) has no
// GLFW/OpenGL front end: say so instead of "unknown command".
const char* const kGuiHelp =
    "usage: vsnet gui [SCENARIO.yaml]\n"
    "This vsnet was built without the GUI (-DVSNET_BUILD_GUI=OFF, as ./scripts/test_sanitized builds it).\n";
int gui_command(int, char**) {
  std::fputs("error: this vsnet was built without the GUI (-DVSNET_BUILD_GUI=OFF)\n", stderr);
  return kExitUsage;
}
#endif

const char* kUsage =
    "usage: vsnet <command> [options]\n"
    "\n"
    "commands:\n"
    "  run SCENARIO.yaml [--variant V] [--out DIR] [--set KEY=VALUE]... [--no-trace]\n"
    "                                 run one scenario; writes DIR/result.json, trace.csv,\n"
    "                                 effective_scenario.yaml (default DIR: out/<name>/<variant>)\n"
    "  validate SCENARIO.yaml...      check scenario files (every variant) without running:\n"
    "                                 well formed, a free start, goals within reach\n"
    "  plugins [--json]               list discovered plugins and their parameters\n"
    "  compare SCENARIO.yaml... [--variants V1,V2|all] [--jobs N] [--out DIR] [--shard K/N]\n"
    "          [--resume] [--timeout S]\n"
    "                                 every scenario x variant, each in its own process; a table,\n"
    "                                 DIR/results.csv and DIR/<scenario>/<variant>/result.json\n"
    "  merge DIR... [--out DIR]       join the results.csv of sharded compare runs\n"
    "  check SCENARIO.yaml --trace trace.csv [--substeps N] [--variant V] [--set KEY=VALUE]...\n"
    "                                 re-check a recorded joint trajectory for contacts\n"
    "  map SCENARIO.yaml --out map.bt the occupancy map the planner sees, for OctoMap tools\n"
    "  reach [SCENARIO.yaml] [--pose X,Y,Z,ROLL,PITCH,YAW] [--margin M] [--json]\n"
    "                                 is each goal reachable: its IK solutions, which collide\n"
    "                                 with what, the whole-arm clearance of each\n"
    "  gui [SCENARIO.yaml] [--frames N --screenshot FILE.png]\n"
    "                                 the interactive desktop simulator (see vsnet gui --help)\n"
    "\n"
    "every command takes --plugin-path DIR (repeatable; searched before $VSNET_PLUGIN_PATH\n"
    "and the built-in plugin folder). vsnet --version prints the version.\n"
    "exit codes: 0 success, 1 run failed (not reached, contact, limit), 2 bad input, 3 fault\n";

const std::map<std::string, const char*> kCommandHelp = {
    {"run",
     "usage: vsnet run SCENARIO.yaml [--variant V] [--out DIR] [--set KEY=VALUE]... [--no-trace]\n"
     "                [--plugin-path DIR]...\n"
     "Runs one scenario headless and prints a one-line summary (for a failed run: what\n"
     "ended it, then what held the robot: errors out of tolerance, a stall, the nearest\n"
     "damper pair, a joint at its limit; result.json's \"why\"). Writes DIR/result.json,\n"
     "DIR/trace.csv (unless --no-trace) and DIR/effective_scenario.yaml (defaults filled in;\n"
     "running it reproduces the run). DIR defaults to out/<scenario name>/<variant>.\n"
     "--set takes dotted paths into the scenario: --set pipeline.controller.params.lambda=0.1\n"
     "exit: 0 success, 1 run failed, 2 bad input, 3 plugin fault\n"},
    {"validate",
     "usage: vsnet validate SCENARIO.yaml... [--plugin-path DIR]...\n"
     "Checks each file, with every variant applied, against the schema, the robot and the\n"
     "plugins' parameter schemas, without running; then whether it can work: the start\n"
     "configuration free of contact (as a run judges contacts), each goal pose within the\n"
     "Panda's reach (analytic IK, q7 swept) with an IK solution free of contact, each goal_q\n"
     "free of contact. Prints 'ok FILE' per good file.\n"
     "exit: 0 all good, 2 at least one bad file (each error on stderr)\n"},
    {"plugins",
     "usage: vsnet plugins [--json] [--plugin-path DIR]...\n"
     "Lists the discovered plugins: kind, name, version, parameters with their defaults,\n"
     "units and ranges, and any library that was refused, with the reason.\n"},
    {"compare",
     "usage: vsnet compare SCENARIO.yaml... [--variants V1,V2|all] [--jobs N] [--out DIR]\n"
     "                     [--shard K/N] [--resume] [--timeout S] [--plugin-path DIR]...\n"
     "Runs every scenario x variant (default all: base and each variant of each file), each\n"
     "case as its own `vsnet run` process, --jobs at a time (default: the number of cores).\n"
     "A crash or a case over --timeout seconds of wall time (default 900) loses only that\n"
     "case: status error. Writes DIR/results.csv as each case finishes (default DIR:\n"
     "out/compare), DIR/<scenario>/<variant>/{result.json,trace.csv,log.txt}, and prints a\n"
     "table. --resume skips cases whose result.json exists and keeps the rows of DIR/results.csv\n"
     "it does not rerun (other files, variants, shards). --shard K/N runs the cases whose\n"
     "index i has i % N == K-1; join shards with vsnet merge.\n"
     "exit: 0 every case produced a result, 1 some case errored, 2 bad input\n"},
    {"merge",
     "usage: vsnet merge DIR... [--out DIR]\n"
     "Joins DIR/results.csv of sharded compare runs into one results.csv (default --out\n"
     "out/merged), sorted by scenario and variant like an unsharded run, and prints the table.\n"},
    {"map",
     "usage: vsnet map SCENARIO.yaml --out map.bt [--variant V] [--set KEY=VALUE]...\n"
     "Writes the occupancy map the planner sees (obstacles rasterised conservatively at\n"
     "map.voxel_size over map.bounds, the ground) as a binary OctoMap, for octovis and other\n"
     "OctoMap tools and for a scenario's `octomap:` obstacle. The robot's base column is left\n"
     "out (it is the robot, not an obstacle): the scenario that loads the map adds it again\n"
     "(map.robot_base_as_obstacle), so its planner sees the same grid.\n"},
    {"gui", kGuiHelp},
    {"reach", kReachHelp},
    {"check",
     "usage: vsnet check SCENARIO.yaml --trace trace.csv [--substeps N] [--variant V]\n"
     "                  [--set KEY=VALUE]... [--plugin-path DIR]...\n"
     "Replays a recorded joint trajectory (columns t, q1..qn) through the contact monitor,\n"
     "interpolating N sub-steps between rows (default 10), and reports every contact and\n"
     "the minimum clearance. A run's trace ends with the state a collision or a limit\n"
     "violation ended in, so check on it finds the contacts its result.json lists. Give\n"
     "the run's --variant and --set (or its effective_scenario.yaml): they may move obstacles.\n"
     "exit: 0 collision-free, 1 contact found, 2 bad input\n"},
};

PluginRegistry make_registry(const Args& args) {
  return PluginRegistry(PluginRegistry::default_search_path(args.all("plugin-path")));
}

int cmd_run(int argc, char** argv) {
  const Args args = parse_args(argc, argv, 2, {"variant", "out", "set", "plugin-path"}, {"no-trace"});
  if (args.positional.size() != 1) throw UsageError("run takes exactly one scenario file");
  const Scenario scenario = load_scenario(args.positional[0], args.get("variant"), args.all("set"));
  const PluginRegistry registry = make_registry(args);
  RunOptions options;
  options.out_dir = args.get("out", "out/" + scenario.name + "/" + scenario.variant);
  options.write_trace = !args.has("no-trace");
  prepare_out_dir(options.out_dir, "out");
  const RunResult result = run_scenario(scenario, registry, options);
  std::printf("%s\n", result.summary().c_str());
  std::fprintf(stderr, "wrote %s/result.json\n", options.out_dir.c_str());
  return result.exit_code();
}

int cmd_validate(int argc, char** argv) {
  const Args args = parse_args(argc, argv, 2, {"plugin-path"}, {});
  if (args.positional.empty()) throw UsageError("validate takes one or more scenario files");
  const PluginRegistry registry = make_registry(args);
  int bad = 0;
  for (const auto& file : args.positional) {
    try {
      // base first, then each variant (the file parsed once: linear in variants)
      // then whether it can work: a free start, goals within reach and free
      for (const Scenario& scenario : load_scenario_variants(file)) {
        validate_setup(scenario, registry);
        check_feasible(scenario);
      }
      std::printf("ok %s\n", file.c_str());
    } catch (const ScenarioError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      ++bad;
    }
  }
  return bad ? kExitUsage : kExitOk;
}

int cmd_plugins(int argc, char** argv) {
  const Args args = parse_args(argc, argv, 2, {"plugin-path"}, {"json"});
  if (!args.positional.empty()) throw UsageError("plugins takes no positional arguments");
  const PluginRegistry registry = make_registry(args);
  std::fputs((args.has("json") ? to_json(registry) : to_text(registry)).c_str(), stdout);
  return kExitOk;
}

int cmd_map(int argc, char** argv) {
  const Args args = parse_args(argc, argv, 2, {"out", "variant", "set"}, {});
  if (args.positional.size() != 1) throw UsageError("map takes exactly one scenario file");
  if (!args.has("out")) throw UsageError("map needs --out map.bt");
  const Scenario scenario = load_scenario(args.positional[0], args.get("variant"), args.all("set"));
  write_octomap(scenario, build_obstacles(scenario), args.get("out"));
  std::fprintf(stderr, "wrote %s\n", args.get("out").c_str());
  return kExitOk;
}

int cmd_check(int argc, char** argv) {
  const Args args = parse_args(argc, argv, 2, {"trace", "substeps", "plugin-path", "variant", "set"}, {});
  if (args.positional.size() != 1) throw UsageError("check takes exactly one scenario file");
  if (!args.has("trace")) throw UsageError("check needs --trace trace.csv");
  const int substeps = parse_positive_int(args, "substeps", 10);
  // the scenario as the run had it: a variant or --set may move obstacles
  const Scenario scenario = load_scenario(args.positional[0], args.get("variant"), args.all("set"));
  const CheckReport report = check_trace(scenario, args.get("trace"), substeps);
  std::fputs(report.text().c_str(), stdout);
  return report.contacts.empty() ? kExitOk : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return kExitUsage;
  }
  const std::string command = argv[1];
  if (command == "--version" || command == "version") {
    std::printf("vsnet %s (plugin API %d)\n", VSNET_VERSION, kPluginApiVersion);
    // where this copy finds what it bundles: an installed vsnet names its prefix
    std::printf("assets: %s\n", bundled_asset_dir().c_str());
    std::string plugin_dirs;
    for (const std::string& dir : PluginRegistry::default_search_path())
      plugin_dirs.append(plugin_dirs.empty() ? "" : ":")
          .append(std::filesystem::path(dir).lexically_normal().string());
    std::printf("plugins: %s\n", plugin_dirs.c_str());
    return kExitOk;
  }
  if (command == "--help" || command == "-h" || command == "help") {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      auto it = kCommandHelp.find(command);
      if (it == kCommandHelp.end()) break;
      std::fputs(it->second, stdout);
      return kExitOk;
    }
  }
  const std::map<std::string, std::function<int(int, char**)>> commands = {
      {"run", cmd_run},         {"validate", cmd_validate},     {"plugins", cmd_plugins},
      {"check", cmd_check},     {"compare", compare_command}, {"merge", merge_command},
      {"map", cmd_map},         {"gui", gui_command},         {"reach", reach_command}};
  auto it = commands.find(command);
  if (it == commands.end()) {
    std::fprintf(stderr, "error: unknown command '%s'\n%s", command.c_str(), kUsage);
    return kExitUsage;
  }
  try {
    return it->second(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "error: %s\n(see vsnet %s --help)\n", e.what(), command.c_str());
    return kExitUsage;
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  } catch (const TraceError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  } catch (const PluginError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return kExitFault;
  }
}
