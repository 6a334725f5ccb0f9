// Parameter schemas: defaults, types, ranges, choices, unknown keys; every
// message names the key and says what was expected and what was found.
#include <cmath>

#include <gtest/gtest.h>

#include "vsnet/plugin/plugin_api.h"

namespace vsnet {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Dummy : Controller {
  explicit Dummy(const Params&) {}
  void reset() override {}
  ControlStatus update(const ControllerInput&, ControllerOutput&) override { return ControlStatus::Ok; }
};

constexpr ParamSpec kParams[] = {
    {.name = "mu", .type = ParamType::Number, .default_value = "0.01", .unit = "1/s", .min = 0.0,
     .max = 1.0, .doc = "a gain"},
    {.name = "steps", .type = ParamType::Integer, .default_value = "3", .min = 1, .max = 10},
    {.name = "warm", .type = ParamType::Bool, .default_value = "true"},
    {.name = "mode", .type = ParamType::String, .default_value = "exponential",
     .choices = "exponential|linear"},
    {.name = "label", .type = ParamType::String, .default_value = ""},
    {.name = "axis", .type = ParamType::Vector, .default_value = "[0, 0, 1]", .min = -1, .max = 1,
     .size = 3},
    {.name = "free", .type = ParamType::Number, .default_value = "-2.5e3", .min = -kInf, .max = kInf},
};

constexpr PluginInfo kInfo = make_plugin_info<Dummy>("dummy", "1.0.0", "test", kParams);

std::string error_of(const std::vector<std::pair<std::string, std::string>>& raw) {
  try {
    make_params(kInfo, raw);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PluginParams, DefaultsAreFilledInAndTyped) {
  const Params p = make_params(kInfo);
  EXPECT_EQ(p.plugin(), "dummy");
  EXPECT_EQ(p.kind(), PluginKind::Controller);
  EXPECT_DOUBLE_EQ(p.number("mu"), 0.01);
  EXPECT_EQ(p.integer("steps"), 3);
  EXPECT_DOUBLE_EQ(p.number("steps"), 3.0);  // an integer reads as a number too
  EXPECT_TRUE(p.boolean("warm"));
  EXPECT_EQ(p.string("mode"), "exponential");
  EXPECT_EQ(p.string("label"), "");
  EXPECT_EQ(p.vector("axis"), (std::vector<double>{0, 0, 1}));
  EXPECT_DOUBLE_EQ(p.number("free"), -2500.0);
  ASSERT_EQ(p.values().size(), 7u);
  EXPECT_EQ(p.values()[0].name, "mu");  // schema order
  EXPECT_EQ(p.text("axis"), "[0, 0, 1]");
  EXPECT_EQ(p.text("mu"), "0.01");
}

TEST(PluginParams, GivenValuesOverrideDefaults) {
  const Params p = make_params(kInfo, {{"mu", "1"}, {"mode", "linear"}, {"warm", "false"},
                                       {"axis", "[1, -0.5, 0.25]"}, {"steps", "+10"}, {"label", "x y"}});
  EXPECT_DOUBLE_EQ(p.number("mu"), 1.0);
  EXPECT_EQ(p.string("mode"), "linear");
  EXPECT_FALSE(p.boolean("warm"));
  EXPECT_EQ(p.vector("axis"), (std::vector<double>{1, -0.5, 0.25}));
  EXPECT_EQ(p.integer("steps"), 10);
  EXPECT_EQ(p.string("label"), "x y");
  // block-style YAML is YAML too
  EXPECT_EQ(make_params(kInfo, {{"axis", "- 0\n- 1\n- 0\n"}}).vector("axis"),
            (std::vector<double>{0, 1, 0}));
}

TEST(PluginParams, MessagesNameTheKeyAndWhatWasExpected) {
  EXPECT_EQ(error_of({{"mu", "fast"}}), "mu: expected a number, got \"fast\"");
  EXPECT_EQ(error_of({{"mu", "\"0.5\""}}), "mu: expected a number, got \"0.5\"");
  EXPECT_EQ(error_of({{"mu", "2"}}), "mu: expected a number in [0, 1] 1/s, got 2");
  EXPECT_EQ(error_of({{"mu", "-0.1"}}), "mu: expected a number in [0, 1] 1/s, got -0.1");
  EXPECT_EQ(error_of({{"free", ".nan"}}), "free: expected a number, got \".nan\"");
  EXPECT_EQ(error_of({{"free", "1e999"}}), "free: expected a number, got \"1e999\"");
  EXPECT_EQ(error_of({{"free", "inf"}}), "free: expected a finite number, got \"inf\"");
  EXPECT_EQ(error_of({{"mu", "[1, 2]"}}), "mu: expected a number, got a list [1, 2]");
  EXPECT_EQ(error_of({{"steps", "2.5"}}), "steps: expected an integer, got \"2.5\"");
  EXPECT_EQ(error_of({{"steps", "11"}}), "steps: expected an integer in [1, 10], got 11");
  EXPECT_EQ(error_of({{"warm", "yes"}}), "warm: expected true or false, got \"yes\"");
  EXPECT_EQ(error_of({{"mode", "cubic"}}),
            "mode: expected one of exponential|linear, got \"cubic\"");
  EXPECT_EQ(error_of({{"mode", "{a: 1}"}}), "mode: expected a string, got a map {a: 1}");
  EXPECT_EQ(error_of({{"axis", "[0, 1]"}}), "axis: expected a list of 3 numbers, got 2");
  EXPECT_EQ(error_of({{"axis", "[0, x, 1]"}}),
            "axis: expected a list of numbers, element 1 is \"x\"");
  EXPECT_EQ(error_of({{"axis", "[0, 2, 1]"}}), "axis: expected numbers in [-1, 1], got 2");
  EXPECT_EQ(error_of({{"axis", "1"}}), "axis: expected a list of numbers, got \"1\"");
  EXPECT_EQ(error_of({{"mu", "[1, "}}).rfind("mu: not valid YAML", 0), 0u);
}

TEST(PluginParams, UnknownAndRepeatedKeys) {
  EXPECT_EQ(error_of({{"gain", "1"}}),
            "gain: unknown parameter of controller 'dummy' (declared: mu, steps, warm, mode, "
            "label, axis, free)");
  EXPECT_EQ(error_of({{"mu", "0.1"}, {"mu", "0.2"}}), "mu: given twice");
  // a typo is reported before any type error of another key
  EXPECT_EQ(error_of({{"mu", "fast"}, {"gian", "1"}}).rfind("gian: unknown parameter", 0), 0u);

  try {
    make_params(kInfo, {{"mu", "fast"}});
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "mu");
    EXPECT_EQ(e.message(), "expected a number, got \"fast\"");
  }
}

TEST(PluginParams, ReadingTheWrongTypeOrAnUndeclaredNameThrows) {
  const Params p = make_params(kInfo);
  EXPECT_THROW(p.number("mode"), ParamError);
  EXPECT_THROW(p.integer("mu"), ParamError);
  EXPECT_THROW(p.number("nope"), ParamError);
  EXPECT_TRUE(p.has("mu"));
  EXPECT_FALSE(p.has("nope"));
  EXPECT_TRUE(Params().empty());
}

TEST(PluginParams, PluginWithoutParameters) {
  constexpr PluginInfo info = make_plugin_info<Dummy>("bare", "1.0.0", "no params");
  EXPECT_EQ(info.param_count, 0u);
  EXPECT_TRUE(make_params(info).values().empty());
  try {
    make_params(info, {{"x", "1"}});
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "x: unknown parameter of controller 'bare' (it has none)");
  }
}

TEST(PluginParams, KindNames) {
  for (PluginKind kind : kAllPluginKinds) {
    PluginKind parsed{};
    ASSERT_TRUE(parse_plugin_kind(to_string(kind), parsed));
    EXPECT_EQ(parsed, kind);
  }
  PluginKind parsed{};
  EXPECT_FALSE(parse_plugin_kind("planer", parsed));
  EXPECT_EQ(kInfo.kind, PluginKind::Controller);
  EXPECT_EQ(kInfo.info_size, sizeof(PluginInfo));
  EXPECT_EQ(kInfo.api_version, kPluginApiVersion);
}

}  // namespace
}  // namespace vsnet
