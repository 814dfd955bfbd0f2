// The interaction generator (server/batch/interaction.hpp): sequences are reproducible, cover every kind,
// give valid scenarios for every controller, and scale the gain the controller starts with.
#include "server/batch/interaction.hpp"

#include <gtest/gtest.h>

#include <set>

#include "engine/controller.hpp"
#include "server/io/json_input.hpp"
#include "server/io/scenario.hpp"

namespace psplab {
namespace {

using nlohmann::json;

json base(const json& controller) {
  return {{"duration", 10}, {"trajectory", {{"kind", "circle"}}}, {"controller", controller}};
}

TEST(Interaction, SameSeedSameSequenceForEveryController) {
  json a = base({{"kind", "dgfnc"}}), b = base({{"kind", "dgfnc"}}), pid = base({{"kind", "pid"}});
  const auto kinds = write_interaction_sequence(a, 7);
  EXPECT_EQ(kinds, write_interaction_sequence(b, 7));
  EXPECT_EQ(a, b);
  EXPECT_EQ(kinds, write_interaction_sequence(pid, 7));
  EXPECT_EQ(a["duration"], pid["duration"]);
  ASSERT_EQ(a["timeline"].size(), pid["timeline"].size());
  for (std::size_t i = 0; i < kinds.size(); ++i) EXPECT_EQ(a["timeline"][i]["time"], pid["timeline"][i]["time"]);
  json other = base({{"kind", "dgfnc"}});
  write_interaction_sequence(other, 8);
  EXPECT_NE(a["timeline"], other["timeline"]);
}

TEST(Interaction, TwoHundredSequencesAreValidAndCoverEveryKind) {
  std::set<std::string> seen;
  for (const json& controller :
       {json{{"kind", "dgfnc"}}, json{{"kind", "dgfnc"}, {"preset", "paper"}}, json{{"kind", "pid"}}}) {
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      json scenario = base(controller);
      const auto kinds = write_interaction_sequence(scenario, seed);
      ASSERT_GE(kinds.size(), 2u);
      ASSERT_LE(kinds.size(), 4u);
      seen.insert(kinds.begin(), kinds.end());
      const Scenario parsed = parse_scenario(scenario, ".");  // throws on any invalid or unreachable change
      ASSERT_EQ(parsed.timeline.size(), kinds.size());
      const double last = parsed.timeline.back().time;
      EXPECT_DOUBLE_EQ(parsed.duration, last + kInteractionSettle);
      ASSERT_EQ(parsed.windows.size(), 1u);
      EXPECT_EQ(parsed.windows[0].name, "end");
      EXPECT_DOUBLE_EQ(parsed.windows[0].to - parsed.windows[0].from, kInteractionEndWindow);
      EXPECT_GE(parsed.timeline.front().time, 2.0);
      EXPECT_LE(parsed.timeline.front().time, 4.0);
    }
  }
  EXPECT_EQ(seen, std::set<std::string>(interaction_kinds().begin(), interaction_kinds().end()));
}

TEST(Interaction, GainChangesScaleTheStartingValueByAtMostTwo) {
  int gains = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    json scenario = base({{"kind", "dgfnc"}, {"params", {{"k1", 80}, {"k2", 400}, {"D1", 0.02}, {"eta_xi", 1}}}});
    write_interaction_sequence(scenario, seed);
    std::map<std::string, double> current{{"k1", 80}, {"k2", 400}, {"D1", 0.02}, {"eta_xi", 1}};
    for (const json& entry : scenario["timeline"]) {
      if (!entry.contains("controller_param")) continue;
      const std::string name = entry["controller_param"]["name"];
      const double value = entry["controller_param"]["value"];
      ASSERT_TRUE(current.contains(name)) << name;
      EXPECT_GE(value / current[name], 0.5 - 1e-12);
      EXPECT_LE(value / current[name], 2.0 + 1e-12);
      current[name] = value;
      ++gains;
    }
  }
  EXPECT_GT(gains, 20);
}

TEST(Interaction, GainsFromScalesAnotherControllersValuesAndIntensityScalesTheLoads) {
  const json paper = {{"kind", "dgfnc"}, {"preset", "paper"}};
  double default_d1 = 0;
  for (const auto& [name, value] : preset_values("dgfnc", "default"))
    if (name == "D1") default_d1 = value;
  int compared = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    int d1_changes = 0;
    json mild = base({{"kind", "dgfnc"}}), rough = base({{"kind", "dgfnc"}});
    write_interaction_sequence(mild, seed);
    write_interaction_sequence(rough, seed, 2.0, paper);
    ASSERT_EQ(mild["timeline"].size(), rough["timeline"].size());
    for (std::size_t i = 0; i < mild["timeline"].size(); ++i) {
      const json &a = mild["timeline"][i], &b = rough["timeline"][i];
      EXPECT_EQ(a["time"], b["time"]);
      if (a.contains("payload")) {
        EXPECT_DOUBLE_EQ(b["payload"].get<double>(), 2 * a["payload"].get<double>());
      }
      if (a.contains("disturbance")) {
        const char* amplitude = a["disturbance"].contains("force") ? "force" : "torque";
        for (int k = 0; k < 3; ++k)
          EXPECT_DOUBLE_EQ(b["disturbance"][amplitude][k].get<double>(),
                           2 * a["disturbance"][amplitude][k].get<double>());
      }
      if (a.contains("controller_param") && a["controller_param"]["name"] == "D1" && ++d1_changes == 1) {
        // the first D1 change of a sequence scales the default D1 and the paper's 0.01 by the same factor
        EXPECT_NEAR(b["controller_param"]["value"].get<double>() / 0.01,
                    a["controller_param"]["value"].get<double>() / default_d1, 1e-12);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 5);
  json pid = base({{"kind", "pid"}});
  EXPECT_THROW(write_interaction_sequence(pid, 1, 1.0, paper), InputError);
}

}  // namespace
}  // namespace psplab
