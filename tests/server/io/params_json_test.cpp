#include "server/io/params_json.hpp"

#include <gtest/gtest.h>

namespace psplab {
namespace {

TEST(ParamsJson, TheSchemaListsEveryKindRobotAndTrajectory) {
  const nlohmann::json j = params_schema_json();
  for (std::string_view kind : controller_kinds()) EXPECT_TRUE(j["controllers"].contains(kind)) << kind;
  EXPECT_EQ(j["controllers"]["pid"][0]["name"], "kp");
  EXPECT_TRUE(j["robot"].contains("base_radius"));
  EXPECT_FALSE(j["trajectories"].empty());
  EXPECT_EQ(param_spec_json(kTorqueMaxParam.spec)["min_exclusive"], true);
}

}  // namespace
}  // namespace psplab
