// Classroom: new sessions — a student joining with the class link, a fork of a session now, a
// branch from a session's past, a scenario file, a saved session of the library.
#include <algorithm>
#include <cmath>

#include "engine/overloaded.hpp"
#include "server/classroom/class_entry.hpp"
#include "server/io/json_input.hpp"
#include "server/live/scenario_start.hpp"
#include "server/store/token_hash.hpp"

namespace psplab::classroom {

using nlohmann::json;

namespace {

/// 8 hex digits: short enough for a link, unguessable enough beside its token.
std::string session_id() { return generate_token().substr(0, 8); }

}  // namespace

std::string Classroom::owner_of(std::string_view session) const {
  const std::lock_guard lock(mutex_);
  const auto it = entries_.find(session);
  return it == entries_.end() ? std::string() : it->second->owner.empty() ? it->second->id : it->second->owner;
}

void Classroom::check_create(const Caller& caller, const NewSession& request) {
  if (request.class_code) {  // a student joins with the class link
    const CodeGuard::Verdict verdict =
        code_guard_.check(request.address, *request.class_code, context_.class_code, CodeGuard::Clock::now());
    if (verdict.retry_after > CodeGuard::Clock::duration{}) {
      const double wait = std::ceil(std::chrono::duration<double>(verdict.retry_after).count());
      throw Refused(Reason::rate_limited, "class",
                    "too many wrong class codes from this address: try again in " + json(wait).dump() + " s", wait);
    }
    if (!verdict.right) throw Refused(Reason::forbidden, "class", "not this class's code (the class link gives it)");
    if (!std::holds_alternative<FromSession>(request.from) ||
        std::get<FromSession>(request.from).session != kMainSessionId)
      throw Refused(Reason::invalid, "from", "a student's session starts from the teacher's");
    return;
  }
  if (const auto* past = std::get_if<FromPast>(&request.from))  // a student may branch its own session
    return require(caller, Act::branch, past->session);
  require(caller, Act::teach, "");
}

void Classroom::created_one(const std::string& owner) {
  const std::lock_guard lock(mutex_);
  --creating_;
  if (!owner.empty() && --pending_branches_[owner] == 0) pending_branches_.erase(owner);
}

void Classroom::create(const Caller& caller, NewSession request, CreateDone done) {
  collect();
  check_create(caller, request);
  // a student's branch counts against the student's quota: the session it descends from
  const std::string owner =
      caller.kind == Caller::Kind::student && !request.class_code ? owner_of(caller.session) : std::string();
  const bool own = request.class_code.has_value();  // a joining student owns its session
  {
    const std::lock_guard lock(mutex_);
    if (!owner.empty()) {
      const auto branches =
          static_cast<std::size_t>(std::count_if(entries_.begin(), entries_.end(), [&](const auto& e) {
            return e.second->owner == owner && e.first != owner;
          }));
      const auto pending = pending_branches_.find(owner);
      if (branches + (pending == pending_branches_.end() ? 0 : pending->second) >= context_.max_branches_per_student)
        throw Refused(Reason::conflict, "from.session",
                      "a student may keep at most " + std::to_string(context_.max_branches_per_student) +
                          " branches (--max-branches-per-student); remove one first");
    }
    if (entries_.size() + creating_ >= context_.max_sessions)
      throw Refused(
          Reason::conflict, "sessions",
          "at most " + std::to_string(context_.max_sessions) + " student sessions (--max-sessions); remove one first");
    ++creating_;
    if (!owner.empty()) ++pending_branches_[owner];
  }
  live::LiveConfig config = context_.config;
  try {
    if (const auto* saved = std::get_if<FromSaved>(&request.from)) {
      if (!saved_) throw Refused(Reason::not_found, "from.saved", "this server has no library");
      live::RestoredStart restored = saved_(saved->id);
      config.start_paused = restored.paused;
      config.speed = restored.speed;
      return start_entry(std::move(request.name), std::move(config),
                         std::make_shared<live::ScenarioStart>(std::move(restored.start)), owner, own, std::move(done));
    }
    if (const auto* scenario = std::get_if<FromScenario>(&request.from)) {
      std::shared_ptr<live::ScenarioStart> start;
      try {  // held to what the main session may load (robot, period, no files)
        start = context_.main.prepare_scenario(scenario->scenario);
      } catch (const InputError& e) {
        throw Refused(Reason::invalid, e.field().empty() ? "from.scenario" : "from.scenario." + e.field(), e.message());
      }
      return start_entry(std::move(request.name), std::move(config), std::move(start), owner, own, std::move(done));
    }
    const auto* past = std::get_if<FromPast>(&request.from);
    const std::string& source_id = past ? past->session : std::get<FromSession>(request.from).session;
    const Member source = get(source_id, "from.session");
    auto into = std::make_shared<live::ScenarioStart>();
    if (past) config.start_paused = true;  // a branch waits at its step for the student's change
    auto on_fork = [this, keep = source.keep, into, name = std::move(request.name), config, owner, own,
                    done](const live::Reply& reply) mutable {
      if (!reply.ok) {
        created_one(owner);
        Refusal refusal = from_command(reply.error);
        if (refusal.field == "at_step") refusal.field = "from.at_step";
        return done(std::move(refusal));
      }
      start_entry(std::move(name), std::move(config), into, owner, own, std::move(done));
    };
    const live::SubmitStatus submitted = past ? source.session->branch(past->at_step, into, std::move(on_fork))
                                              : source.session->submit(live::Fork{into}, std::move(on_fork));
    if (submitted != live::SubmitStatus::accepted)
      throw Refused(Reason::busy, "from.session", "the session to fork from is busy or stopped; retry shortly");
  } catch (...) {
    created_one(owner);
    throw;
  }
}

void Classroom::start_entry(std::string name, live::LiveConfig config, std::shared_ptr<live::ScenarioStart> start,
                            std::string owner, bool own, CreateDone done) {
  const std::size_t robots = start ? live::robot_count(*start) : 1;
  try {  // the robots it brings (a fork's ghosts too) must fit what the simulation thread steps
    check_robots(robots, 0, "sessions");
  } catch (const Refused& e) {
    created_one(owner);
    return done(e.refusal());
  }
  {
    const std::lock_guard lock(mutex_);
    starting_robots_ += robots;
  }
  const std::string token = generate_token();
  std::shared_ptr<Entry> entry;
  try {
    entry = build_entry(session_id(), std::move(name), store::token_hash(token), std::move(config), std::move(start));
  } catch (const std::exception& e) {
    {
      const std::lock_guard lock(mutex_);
      starting_robots_ -= robots;
    }
    created_one(owner);
    return done(Refusal{Reason::internal, "", std::string("the session could not start: ") + e.what()});
  }
  Created created;
  {
    const std::lock_guard lock(mutex_);
    starting_robots_ -= robots;
    --creating_;
    if (!owner.empty() && --pending_branches_[owner] == 0) pending_branches_.erase(owner);
    entry->owner = own ? entry->id : std::move(owner);
    register_entry(entry, serial_ + 1);
    created = {entry->id, entry->name, token};
  }
  if (context_.log) context_.log("session " + created.id + " '" + created.name + "' created");  // never its token
  if (!persist_) return done(std::move(created));
  // answered once the store holds it: a 201 is never lost to a crash right after it; one the store
  // cannot keep is removed again and refused
  persist_(member_of(entry),
           [this, done = std::move(done), created = std::move(created)](std::optional<Refusal> failure) mutable {
             if (!failure) return done(std::move(created));
             try {
               remove(Caller::teacher(), created.id);
             } catch (const Refused&) {  // removed meanwhile
             }
             done(std::move(*failure));
           });
}

}  // namespace psplab::classroom
