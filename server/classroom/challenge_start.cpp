// Classroom: the teacher starts the class's challenge.
#include "server/classroom/classroom.hpp"
#include "server/io/json_input.hpp"
#include "server/io/scenario.hpp"

namespace psplab::classroom {

using nlohmann::json;

namespace {

constexpr double kMaxChallengeDuration = 300;  // [s] of simulated time: scoring 31 runs takes a few seconds

}  // namespace

json Classroom::start_challenge(const Caller& caller, const json& challenge) {
  require(caller, Act::teach, "", "starting a challenge");
  const auto duration = challenge.find("duration");
  if (!challenge.is_object() || duration == challenge.end() || !duration->is_number() ||
      !(duration->get<double>() > 0) || duration->get<double>() > kMaxChallengeDuration)
    throw Refused(Reason::invalid, "scenario.duration",
                  "must be a number of seconds in (0, " + json(kMaxChallengeDuration).dump() + "]");
  const std::vector<Member> sessions = all();
  std::vector<Contestant> contestants;
  for (const Member& m : sessions) contestants.push_back({m.id, m.name, m.session->view()->robots[0].controller});
  std::vector<std::shared_ptr<live::ScenarioStart>> starts;  // all checked before any session changes
  for (std::size_t k = 0; k < contestants.size(); ++k) {
    try {
      const json scenario = contestant_scenario(challenge, contestants[k].controller);
      if (k == 0) parse_scenario(scenario, ".");  // as the scoring will read it
      starts.push_back(sessions[k].session->prepare_scenario(scenario));
    } catch (const InputError& e) {
      if (k > 0) {  // this student's gains do not fit the challenge: scored as refused, not loaded
        starts.push_back(nullptr);
        continue;
      }
      throw Refused(Reason::invalid, e.field().empty() ? "scenario" : "scenario." + e.field(), e.message());
    }
  }
  challenge_.start(challenge, contestants);
  for (std::size_t k = 0; k < sessions.size(); ++k)  // the students watch their robot run it
    if (starts[k]) sessions[k].session->submit(live::LoadScenario{starts[k]}, {});
  if (context_.log)
    context_.log("challenge '" + challenge.value("name", "") + "' started for " + std::to_string(contestants.size()) +
                 " sessions");
  return challenge_.results();
}

}  // namespace psplab::classroom
