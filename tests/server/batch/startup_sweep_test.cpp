// Start-up robustness at the defaults (docs/dgfnc-startup.md: every trajectory leaves rest smoothly): the 105 circles
// of scripts/circle-sweep.sh and a wider set of circles, helices, figure eights and waypoints, each
// run headless from rest and passing when the tool-error RMS from 2 s to the end is ≤ 0.010 mm with
// no fault. The paper's jump start (ramp_in 0) is swept too: with the paper preset it is chaotic
// (docs/dgfnc-startup.md); at the defaults (D1 above the hold torque) it is tracked.
#include "server/batch/scenario_run.hpp"

#include <gtest/gtest.h>

#include <iostream>

namespace psplab {
namespace {

using nlohmann::json;

struct Case {
  json trajectory;
  double duration = 8.0;  ///< [s]
};

const json kDefaults = {{"kind", "dgfnc"}};
const json kPaper = {{"kind", "dgfnc"}, {"preset", "paper"}};

/// Runs one case with `controller`; an empty string when it passes, else why not.
std::string failure(const Case& c, const json& controller) {
  const json scenario = {
      {"name", "sweep"},
      {"duration", c.duration},
      {"trajectory", c.trajectory},
      {"controller", controller},
      {"output", {{"windows", json::array({{{"name", "steady"}, {"from", 2}, {"to", c.duration}}})}}}};
  const json summary = run_scenario(parse_scenario(scenario, "."), std::nullopt);
  const double rms = summary["windows"][0]["tool_error_rms_mm"];
  if (summary["completed"].get<bool>() && rms <= 0.010) return {};
  return c.trajectory.dump() + ": rms " + std::to_string(rms) + " mm" +
         (summary["completed"].get<bool>() ? "" : ", " + summary["fault"].get<std::string>());
}

/// Runs every case and returns the failures, printing the count.
std::vector<std::string> failures(const std::vector<Case>& cases, const std::string& label,
                                  const json& controller = kDefaults) {
  std::vector<std::string> failed;
  for (const Case& c : cases)
    if (std::string why = failure(c, controller); !why.empty()) failed.push_back(std::move(why));
  std::cout << label << ": " << cases.size() - failed.size() << " of " << cases.size() << " pass\n";
  return failed;
}

/// The circles of scripts/circle-sweep.sh, with extra trajectory fields (e.g. a ramp_in).
std::vector<Case> script_circles(const json& extra) {
  std::vector<Case> cases;
  for (double period : {3.0, 3.5, 3.9, 4.0, 4.1, 4.5, 5.0})
    for (double radius : {0.02, 0.028, 0.03, 0.032, 0.04})
      for (double phase : {0.0, 1.0, 2.5}) {
        json t = {{"kind", "circle"}, {"period", period}, {"radius", radius}, {"phase", phase}};
        t.update(extra);
        cases.push_back({t});
      }
  return cases;
}

/// Circles and helices faster than this [m/s] are left out of the wide set: from r = 40 mm at
/// T = 2 s (126 mm/s) joint 1 loses track at the paper's constants whatever the ramp (0.5 to 4 s
/// tried, README), a limit of the controller's constants rather than of the start.
constexpr double kMaxCircleSpeed = 0.11;

bool within_speed(double radius, double period) { return 2 * kPi * radius / period <= kMaxCircleSpeed; }

/// Radii 10–50 mm, periods 2–8 s, both directions; helices through both turn-arounds; eights.
std::vector<Case> wide_set() {
  std::vector<Case> cases;
  for (double radius : {0.01, 0.02, 0.03, 0.04, 0.05})
    for (double period : {2.0, 3.0, 5.0, 8.0})
      for (double phase : {0.0, 2.0})
        for (bool clockwise : {false, true})
          if (within_speed(radius, period))
            cases.push_back({{{"kind", "circle"},
                              {"radius", radius},
                              {"period", period},
                              {"phase", phase},
                              {"clockwise", clockwise}}});
  for (double radius : {0.01, 0.03, 0.05})
    for (double period : {2.0, 4.0, 8.0})  // one turn up, one down: both turn-arounds inside the run
      if (within_speed(radius, period))
        cases.push_back({{{"kind", "helix"}, {"radius", radius}, {"period", period}, {"turns", 1}, {"rise", 0.04}},
                         2.0 * period + 2.0});
  for (double amplitude : {0.01, 0.03, 0.05})
    for (double period : {2.0, 4.0, 8.0})
      cases.push_back(
          {{{"kind", "figure_eight"}, {"x_amplitude", amplitude}, {"y_amplitude", amplitude / 2}, {"period", period}}});
  cases.push_back({{{"kind", "waypoints"}}});
  return cases;
}

TEST(StartupSweep, EveryCircleOfTheScriptSweepPassesAtTheDefaults) {
  const auto failed = failures(script_circles(json::object()), "circle sweep at the defaults");
  for (const std::string& f : failed) ADD_FAILURE() << f;
}

TEST(StartupSweep, WideSetOfTrajectoriesPassesAtTheDefaults) {
  const auto failed = failures(wide_set(), "wide sweep at the defaults");
  for (const std::string& f : failed) ADD_FAILURE() << f;
}

TEST(StartupSweep, ThePapersJumpStartIsNotRobustWithThePapersController) {
  // docs/dgfnc-startup.md: at ramp_in 0 with the paper preset most nearby circles sink; if this ever
  // passes broadly, that document and the README's paper-* notes are out of date.
  const auto cases = script_circles({{"ramp_in", 0}});
  const auto failed = failures(cases, "circle sweep with the paper's start and controller", kPaper);
  EXPECT_GT(failed.size(), cases.size() / 2);
}

TEST(StartupSweep, TheDefaultsAlsoTrackFromTheJumpStart) {
  // docs/dgfnc-interaction.md: with D1 above the hold torque the jump start no longer sinks the robot.
  const auto cases = script_circles({{"ramp_in", 0}});
  const auto failed = failures(cases, "circle sweep with the paper's start at the defaults");
  EXPECT_LE(failed.size(), 5u);
}

}  // namespace
}  // namespace psplab
