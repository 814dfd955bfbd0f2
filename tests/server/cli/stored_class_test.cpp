#include "server/cli/stored_class.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"
#include "server/live/live_session.hpp"
#include "server/live/scenario_start.hpp"
#include "tests/server/live/live_testing.hpp"
#include "tests/server/store/store_testing.hpp"

namespace psplab {
namespace {

using nlohmann::json;

struct Fixture {
  live::LiveConfig config = live::testing::paused_config();
  std::shared_ptr<const RobotModel> model = live::parse_live_scenario(config.scenario, {}).robot;
  store::testing::TempFolder folder;
  store::Store store{folder.path()};

  /// A real checkpoint of a session stepped `steps` times.
  std::string checkpoint(std::int64_t steps) {
    live::LiveSession s(config);
    s.start();
    live::testing::ok(s, live::StepN{steps});
    auto forked = std::make_shared<live::ScenarioStart>();
    const live::Reply r = live::testing::ok(s, live::Fork{forked});
    live::SessionState state = s.state();
    state.step = r.step;
    return live::session_checkpoint(*forked, state).dump();
  }
};

TEST(StoredClass, ReadsBackTheMainSessionTheStudentsAndTheClass) {
  Fixture f;
  f.store.put_session({"main", 0, "teacher", "", 40, 0.04, f.checkpoint(40), "{}"});
  f.store.put_session({"b0b0b0b0", 2, "Grace", "hash-b", 7, 0.007, f.checkpoint(7), "{}"});
  f.store.put_session({"a0a0a0a0", 1, "Ada", "hash-a", 5, 0.005, f.checkpoint(5), "{}"});
  f.store.set_meta("class", R"({"class_code": "ABC123", "gains_locked": true})");
  const StoredClass c = read_stored_class(f.store, f.model);
  ASSERT_TRUE(c.main);
  EXPECT_EQ(c.main->start.step, 40);
  ASSERT_EQ(c.students.size(), 2u);
  EXPECT_EQ(c.students[0].record.name, "Ada");
  EXPECT_EQ(c.students[0].start.start.main->steps(), 5);
  EXPECT_EQ(c.students[1].record.token_hash, "hash-b");
  EXPECT_EQ(c.class_code, "ABC123");
  EXPECT_TRUE(c.gains_locked);
  EXPECT_FALSE(c.challenge);
}

TEST(StoredClass, ACheckpointThatDoesNotReadBackNamesTheFileTheSessionAndTheField) {
  Fixture f;
  json broken = json::parse(f.checkpoint(3));
  broken["robots"][0]["slot"] = 2;
  f.store.put_session({"a0a0a0a0", 1, "Ada", "h", 3, 0.003, broken.dump(), "{}"});
  try {
    read_stored_class(f.store, f.model);
    FAIL() << "a broken checkpoint was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--data");
    const std::string m = e.message();
    EXPECT_NE(m.find(f.store.file().string()), std::string::npos) << m;
    EXPECT_NE(m.find("session 'a0a0a0a0'"), std::string::npos) << m;
    EXPECT_NE(m.find("robots[0].slot"), std::string::npos) << m;
  }
  f.store.put_session({"a0a0a0a0", 1, "Ada", "h", 3, 0.003, "{not json", "{}"});
  EXPECT_THROW(read_stored_class(f.store, f.model), InputError);
}

}  // namespace
}  // namespace psplab
