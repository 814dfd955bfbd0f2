#include "server/report/runs.hpp"

#include <gtest/gtest.h>

namespace psplab {
namespace {

using nlohmann::json;

TEST(ReportRuns, ShortenedScenariosKeepWhatFitsAndStayValid) {
  const json s = json::parse(R"({"duration": 8, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
    "timeline": [{"time": 3, "payload": 1}, {"time": 6, "payload": 2}],
    "output": {"windows": [{"name": "start", "from": 0, "to": 1}, {"name": "steady", "from": 2, "to": 8},
                           {"name": "late", "from": 6, "to": 8}]}})");
  const json q = shorten_scenario(s, 5);
  EXPECT_EQ(q["duration"], 5.0);
  EXPECT_EQ(q["timeline"].size(), 1u);
  ASSERT_EQ(q["output"]["windows"].size(), 2u);
  EXPECT_EQ(q["output"]["windows"][1]["to"], 5.0);
  EXPECT_NO_THROW(parse_scenario(q, "."));
  EXPECT_EQ(shorten_scenario(s, 10)["duration"], 8);
}

TEST(ReportRuns, QuickSweepsKeepTheEndsOfEachParameter) {
  const json sweep =
      json::parse(R"({"base": {"duration": 8, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"}},
    "parameters": [{"path": "/trajectory/radius", "values": [0.01, 0.02, 0.03, 0.04, 0.05]},
                   {"path": "/trajectory/period", "range": {"from": 2, "to": 8, "steps": 7}}]})");
  const json q = quicken_sweep(sweep, ".", 5);
  EXPECT_EQ(q["parameters"][0]["values"], json({0.01, 0.03, 0.05}));
  EXPECT_EQ(q["parameters"][1]["range"]["steps"], 3);
  EXPECT_EQ(q["base"]["duration"], 5.0);
}

TEST(ReportRuns, ARecordedRunHasItsTraceZoomRulesAndControllers) {
  const Scenario s = parse_scenario(json::parse(R"({"duration": 0.3, "trajectory": {"kind": "circle", "ramp_in": 0},
    "controller": {"kind": "dgfnc"}})"),
                                    ".");
  const RecordedRun r = record_run(s, 10, 0.1);
  EXPECT_EQ(r.trace.size(), 30u);
  EXPECT_EQ(r.zoom.size(), 101u);  // t = 0, 0.001, …, 0.1
  EXPECT_GT(r.mean_rules, 0.0);
  ASSERT_TRUE(r.final_controllers[2]);
  EXPECT_EQ(static_cast<int>(r.final_controllers[2]->rules().size()), r.summary["rules"]["final"][2].get<int>());
  EXPECT_EQ(r.last_errors.size(), 300u);
  const ControlTiming t = time_final_controllers(r, 2);
  EXPECT_GT(t.mean_ns, 0.0);
  EXPECT_GE(t.max_ns, t.mean_ns);
}

TEST(ReportRuns, AFaultedRunStillHasItsControllers) {
  const Scenario s = parse_scenario(
      json::parse(R"({"duration": 5, "trajectory": {"kind": "helix"}, "controller": {"kind": "smc"}})"), ".");
  const RecordedRun r = record_run(s, 10, 0.0);
  EXPECT_FALSE(r.summary["completed"].get<bool>()) << "SMC alone sinks onto the stops and faults";
  EXPECT_TRUE(r.final_controllers[0]);
}

}  // namespace
}  // namespace psplab
