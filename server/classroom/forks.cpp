// Classroom: new sessions — a student joining with the class link, a fork of a session now, a
// branch from a session's past, a scenario file, a saved session of the library.
#include "server/classroom/class_entry.hpp"
#include "server/io/json_input.hpp"
#include "server/store/token_hash.hpp"
#include "engine/overloaded.hpp"

namespace psplab::classroom {

namespace {

/// 8 hex digits: short enough for a link, unguessable enough beside its token.
std::string session_id() { return generate_token().substr(0, 8); }

}  // namespace

void Classroom::check_create(const Caller& caller, const NewSession& request) const {
  if (request.class_code) {  // a student joins with the class link
    if (!constant_time_equal(*request.class_code, context_.class_code))
      throw Refused(Reason::forbidden, "class", "not this class's code (the class link gives it)");
    if (!std::holds_alternative<FromSession>(request.from) ||
        std::get<FromSession>(request.from).session != kMainSessionId)
      throw Refused(Reason::invalid, "from", "a student's session starts from the teacher's");
    return;
  }
  if (const auto* past = std::get_if<FromPast>(&request.from))  // a student may branch its own session
    return require(caller, Act::branch, past->session);
  require(caller, Act::teach, "");
}

void Classroom::created_one() {
  const std::lock_guard lock(mutex_);
  --creating_;
}

void Classroom::create(const Caller& caller, NewSession request, CreateDone done) {
  collect();
  check_create(caller, request);
  {
    const std::lock_guard lock(mutex_);
    if (entries_.size() + creating_ >= context_.max_sessions)
      throw Refused(Reason::conflict, "sessions",
                    "at most " + std::to_string(context_.max_sessions) +
                        " student sessions (--max-sessions); remove one first");
    ++creating_;
  }
  live::LiveConfig config = context_.config;
  try {
    if (const auto* saved = std::get_if<FromSaved>(&request.from)) {
      if (!saved_) throw Refused(Reason::not_found, "from.saved", "this server has no library");
      live::RestoredStart restored = saved_(saved->id);
      config.start_paused = restored.paused;
      config.speed = restored.speed;
      return start_entry(std::move(request.name), std::move(config),
                         std::make_shared<live::ScenarioStart>(std::move(restored.start)), std::move(done));
    }
    if (const auto* scenario = std::get_if<FromScenario>(&request.from)) {
      std::shared_ptr<live::ScenarioStart> start;
      try {  // held to what the main session may load (robot, period, no files)
        start = context_.main.prepare_scenario(scenario->scenario);
      } catch (const InputError& e) {
        throw Refused(Reason::invalid, e.field().empty() ? "from.scenario" : "from.scenario." + e.field(),
                      e.message());
      }
      return start_entry(std::move(request.name), std::move(config), std::move(start), std::move(done));
    }
    const auto* past = std::get_if<FromPast>(&request.from);
    const std::string& source_id = past ? past->session : std::get<FromSession>(request.from).session;
    const Member source = get(source_id, "from.session");
    auto into = std::make_shared<live::ScenarioStart>();
    if (past) config.start_paused = true;  // a branch waits at its step for the student's change
    auto on_fork = [this, keep = source.keep, into, name = std::move(request.name), config,
                    done](const live::Reply& reply) mutable {
      if (!reply.ok) {
        created_one();
        Refusal refusal = from_command(reply.error);
        if (refusal.field == "at_step") refusal.field = "from.at_step";
        return done(std::move(refusal));
      }
      start_entry(std::move(name), std::move(config), into, std::move(done));
    };
    const live::SubmitStatus submitted = past ? source.session->branch(past->at_step, into, std::move(on_fork))
                                              : source.session->submit(live::Fork{into}, std::move(on_fork));
    if (submitted != live::SubmitStatus::accepted)
      throw Refused(Reason::busy, "from.session", "the session to fork from is busy or stopped; retry shortly");
  } catch (...) {
    created_one();
    throw;
  }
}

void Classroom::start_entry(std::string name, live::LiveConfig config, std::shared_ptr<live::ScenarioStart> start,
                            CreateDone done) {
  const std::string token = generate_token();
  std::shared_ptr<Entry> entry;
  try {
    entry = build_entry(session_id(), std::move(name), store::token_hash(token), std::move(config), std::move(start));
  } catch (const std::exception& e) {
    created_one();
    return done(Refusal{Reason::internal, "", std::string("the session could not start: ") + e.what()});
  }
  Created created;
  {
    const std::lock_guard lock(mutex_);
    --creating_;
    register_entry(entry, serial_ + 1);
    created = {entry->id, entry->name, token};
  }
  if (context_.log) context_.log("session " + created.id + " '" + created.name + "' created");  // never its token
  done(std::move(created));
}

}  // namespace psplab::classroom
