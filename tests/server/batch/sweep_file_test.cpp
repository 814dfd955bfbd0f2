#include "server/batch/sweep_file.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

json base_scenario() {
  return json::parse(R"({"duration": 0.2, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
                         "output": {"windows": [{"name": "steady", "from": 0.1, "to": 0.2}]}})");
}

json grid_sweep() {
  return {{"base", base_scenario()},
          {"parameters", json::array({{{"name", "radius"}, {"path", "/trajectory/radius"}, {"values", {0.02, 0.03}}},
                                      {{"name", "k1"},
                                       {"path", "/controller/params/k1"},
                                       {"range", {{"from", 20}, {"to", 60}, {"steps", 3}}}}})}};
}

std::string error_of(const json& j) {
  try {
    parse_sweep(j, ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SweepFile, GridRunsInOrderWithTheLastParameterFastest) {
  const Sweep s = parse_sweep(grid_sweep(), ".");
  ASSERT_EQ(s.run_count(), 6);
  EXPECT_EQ(s.run_parameters(0), json({{"radius", 0.02}, {"k1", 20.0}}));
  EXPECT_EQ(s.run_parameters(1), json({{"radius", 0.02}, {"k1", 40.0}}));
  EXPECT_EQ(s.run_parameters(5), json({{"radius", 0.03}, {"k1", 60.0}}));
  const json scenario = s.run_scenario(4);
  EXPECT_EQ(scenario["trajectory"]["radius"], 0.03);
  EXPECT_EQ(scenario["controller"]["params"]["k1"], 40.0);  // created on the way
  EXPECT_EQ(scenario["duration"], 0.2);
}

TEST(SweepFile, LogRangesAndScaledTargets) {
  json j = grid_sweep();
  j["parameters"] = json::array({{{"name", "friction"},
                                  {"range", {{"from", 0.5}, {"to", 2}, {"steps", 3}, {"log", true}}},
                                  {"set", json::array({{{"path", "/robot/viscous_friction"}, {"scale", 1e-4}},
                                                       {{"path", "/robot/coulomb_friction"}, {"scale", 0.005}}})}}});
  const Sweep s = parse_sweep(j, ".");
  EXPECT_DOUBLE_EQ(s.run_parameters(1)["friction"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s.run_scenario(2)["robot"]["coulomb_friction"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(s.run_scenario(0)["robot"]["viscous_friction"].get<double>(), 0.5e-4);
}

TEST(SweepFile, RandomSamplesAreSeededAndIndependentOfEachOther) {
  json j = grid_sweep();
  j["mode"] = "random";
  j["samples"] = 50;
  j["seed"] = 7;
  j["parameters"][1]["range"].erase("steps");
  const Sweep s = parse_sweep(j, ".");
  EXPECT_EQ(s.run_count(), 50);
  EXPECT_EQ(s.run_parameters(17), parse_sweep(j, ".").run_parameters(17));
  bool differs = false;
  for (long k = 0; k < 50; ++k) {
    const double k1 = s.run_parameters(k)["k1"].get<double>();
    EXPECT_GE(k1, 20.0);
    EXPECT_LE(k1, 60.0);
    differs = differs || s.run_parameters(k) != s.run_parameters(0);
  }
  EXPECT_TRUE(differs);
  j["seed"] = 8;
  EXPECT_NE(parse_sweep(j, ".").run_parameters(17), s.run_parameters(17));
  EXPECT_NE(parse_sweep(j, ".").fingerprint(), s.fingerprint());
}

TEST(SweepFile, ErrorsNameTheFieldAndTheLimit) {
  json j = grid_sweep();
  j["parameters"][0]["values"] = {0.02, 0.5};
  EXPECT_EQ(error_of(j).rfind("parameters[0]: value 0.5 gives an invalid scenario: trajectory", 0), 0u) << error_of(j);
  j = grid_sweep();
  j["parameters"][0]["path"] = "trajectory/radius";
  EXPECT_EQ(error_of(j).rfind("parameters[0].path: must be a JSON pointer", 0), 0u) << error_of(j);
  j = grid_sweep();
  j["parameters"][1]["range"]["steps"] = 0;
  EXPECT_EQ(error_of(j), "parameters[1].range.steps: must be a whole number in [1, 10000], got 0");
  j = grid_sweep();
  j["parameters"][1]["range"]["from"] = 100;
  EXPECT_EQ(error_of(j), "parameters[1].range.to: must not be below from");
  j = grid_sweep();
  j["parameters"][0]["bogus"] = 1;
  EXPECT_EQ(error_of(j).rfind("parameters[0].bogus: unknown field", 0), 0u);
  j = grid_sweep();
  j["parameters"][1]["name"] = "radius";
  EXPECT_EQ(error_of(j), "parameters[1].name: repeats \"radius\"");
  j = grid_sweep();
  j["samples"] = 3;
  EXPECT_EQ(error_of(j), "samples: only a random sweep takes samples and seed");
  j = grid_sweep();
  j["mode"] = "random";
  EXPECT_EQ(error_of(j), "samples: is required");
  j["samples"] = 1e8;
  EXPECT_EQ(error_of(j), "samples: must be a whole number in [1, 10000000], got 100000000.0");
  j = grid_sweep();
  j["pass"] = {{"metric", "steady.rms"}, {"max", 0.01}};
  EXPECT_EQ(error_of(j).rfind("pass.metric: must be one of ", 0), 0u);
  j["pass"]["metric"] = "steady.rms_mm";
  EXPECT_EQ(error_of(j), "(no error)");
  j = grid_sweep();
  j["base"]["duration"] = -1;
  EXPECT_EQ(error_of(j).rfind("base: duration: must be in", 0), 0u) << error_of(j);
  j = grid_sweep();
  j["parameters"] = json::array();
  EXPECT_EQ(error_of(j), "parameters: must be an array of 1 to 32 parameters");
  j = grid_sweep();
  for (const char* name : {"p0", "p1", "p2", "p3", "p4", "p5", "p6", "p7"})
    j["parameters"].push_back(
        {{"name", name}, {"path", "/trajectory/phase"}, {"range", {{"from", 0}, {"to", 1}, {"steps", 10}}}});
  EXPECT_EQ(error_of(j), "parameters: the grid has 6e+08 runs, more than the limit of 10000000");
  j = grid_sweep();
  j["parameters"][0]["path"] = "/duration/x";
  EXPECT_EQ(error_of(j).rfind("parameters[0]: cannot write /duration/x", 0), 0u) << error_of(j);
  j = grid_sweep();
  j.erase("base");
  EXPECT_EQ(error_of(j), "base: needs exactly one of base (a scenario object) or base_file (a path)");
}

TEST(SweepFile, ShippedSweepsParse) {
  for (const char* name : {"circle-start.json", "circle-tuning.json"}) {
    const std::filesystem::path file = std::filesystem::path(PSPLAB_SOURCE_DIR) / "assets" / "sweeps" / name;
    EXPECT_GT(load_sweep(file).run_count(), 0) << name;
  }
}

TEST(SweepFile, MetricNamesIncludeTheWindows) {
  const auto names = sweep_metric_names({"steady"});
  EXPECT_NE(std::find(names.begin(), names.end(), "steady.rms_mm"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "recovery_s"), names.end());
}

}  // namespace
}  // namespace psplab
