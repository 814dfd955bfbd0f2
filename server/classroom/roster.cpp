// Classroom: the roster (sessions, tokens, the lock), who calls, and the one gate of writes.
#include <algorithm>

#include "server/classroom/class_entry.hpp"
#include "server/live/scenario_start.hpp"
#include "server/store/token_hash.hpp"

namespace psplab::classroom {

using nlohmann::json;

std::size_t utf8_characters(std::string_view text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) { return (c & 0xC0) != 0x80; }));
}

std::string session_name(const json& value, const std::string& field) {
  if (!value.is_string() || value.get<std::string>().empty() ||
      utf8_characters(value.get<std::string>()) > kMaxSessionName)
    throw Refused(Reason::invalid, field,
                  "must be a string of 1 to " + std::to_string(kMaxSessionName) + " characters");
  std::string name = value.get<std::string>();
  if (std::any_of(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    throw Refused(Reason::invalid, field, "must not hold control characters (it goes to the log)");
  return name;
}

Classroom::Classroom(ClassroomContext context) : context_(std::move(context)) {}

Classroom::~Classroom() {
  // Stopped first: a reply handler still running on a session's worker may hold the last reference
  // to its entry otherwise, and an entry must not be freed on its own session's thread.
  for (const auto& [id, e] : entries_) e->session->stop();
}

void Classroom::set_attach(Attach attach, std::shared_ptr<Attachment> main_attachment) {
  attach_ = std::move(attach);
  main_attachment_ = std::move(main_attachment);
}

Caller Classroom::identify(std::optional<std::string_view> token) const {
  if (!token || token->empty()) return Caller::anonymous();
  if (context_.access.token() && constant_time_equal(*token, *context_.access.token())) return Caller::teacher();
  const std::string hash = store::token_hash(*token);
  const std::lock_guard lock(mutex_);
  if (const auto it = student_hashes_.find(hash); it != student_hashes_.end()) return Caller::student(it->second);
  return Caller::unknown();
}

ClassSwitches Classroom::switches() const {
  const std::lock_guard lock(mutex_);
  return {context_.access.writes_open(), gains_locked_};
}

void Classroom::require(const Caller& caller, Act act, std::string_view session, std::string_view what) const {
  classroom::require(caller, act, session, switches(), what);
}

std::optional<Member> Classroom::find(std::string_view id) const {
  if (id == kMainSessionId)
    return Member{std::string(kMainSessionId), "teacher",       "", 0, &context_.main, &context_.main_history,
                  main_attachment_.get(),      main_attachment_};
  const std::lock_guard lock(mutex_);
  const auto it = entries_.find(id);
  if (it == entries_.end()) return std::nullopt;
  return member_of(it->second);
}

Member Classroom::get(std::string_view id, const std::string& field) const {
  auto member = find(id);
  if (!member) throw Refused(Reason::not_found, field, "no session with id '" + std::string(id) + "'");
  return std::move(*member);
}

std::vector<Member> Classroom::members() const {
  std::vector<Member> out;
  {
    const std::lock_guard lock(mutex_);
    for (const auto& [id, e] : entries_) out.push_back(member_of(e));
  }
  std::sort(out.begin(), out.end(), [](const Member& a, const Member& b) { return a.serial < b.serial; });
  return out;
}

std::vector<Member> Classroom::all() const {
  std::vector<Member> out{*find(kMainSessionId)};
  for (Member& m : members()) out.push_back(std::move(m));
  return out;
}

std::vector<Classroom::Attached> Classroom::attachments() const {
  std::vector<Attached> out;
  if (main_attachment_) out.push_back({main_attachment_.get(), main_attachment_});
  const std::lock_guard lock(mutex_);
  out.reserve(1 + entries_.size());
  for (const auto& [id, e] : entries_)
    if (e->attachment) out.push_back({e->attachment.get(), e});
  return out;
}

std::size_t Classroom::size() const {
  const std::lock_guard lock(mutex_);
  return entries_.size();
}

bool Classroom::locked() const {
  const std::lock_guard lock(mutex_);
  return gains_locked_;
}

void Classroom::lock_gains(const Caller& caller, bool locked) {
  require(caller, Act::teach, "", "locking the students' gains");
  restore_lock(locked);
  if (context_.log) context_.log(std::string("students' gains ") + (locked ? "locked" : "unlocked"));
}

void Classroom::restore_lock(bool locked) {
  const std::lock_guard lock(mutex_);
  gains_locked_ = locked;
}

void Classroom::submit(const Caller& caller, std::string_view session, live::Command command,
                       live::ReplyHandler on_reply) {
  const Member member = get(session);
  require(caller, act_of(command), member.id);
  if (std::holds_alternative<live::AddGhost>(command)) check_robots(1, 0, "controller");
  if (const auto* load = std::get_if<live::LoadScenario>(&command); load && load->start)
    check_robots(live::robot_count(*load->start), member.session->view()->robots.size(), "scenario");
  // the member lives until the reply is out, even if it is removed meanwhile
  auto reply = [keep = member.keep, on_reply = std::move(on_reply)](const live::Reply& r) {
    if (on_reply) on_reply(r);
  };
  switch (member.session->submit(std::move(command), std::move(reply))) {
    case live::SubmitStatus::accepted: return;
    case live::SubmitStatus::busy:
      throw Refused(Reason::queue_full, "", "the simulation's command queue is full; retry shortly");
    case live::SubmitStatus::stopped: throw Refused(Reason::stopped, "", "the simulation is not running");
  }
}

std::size_t Classroom::robots() const {
  std::size_t n = context_.main.view()->robots.size();
  const std::lock_guard lock(mutex_);
  for (const auto& [id, entry] : entries_) n += entry->session->view()->robots.size();
  return n + starting_robots_;
}

void Classroom::check_robots(std::size_t adding, std::size_t replacing, const std::string& field) const {
  const std::size_t now = robots();
  if (now - std::min(now, replacing) + adding > context_.max_robots)
    throw Refused(Reason::conflict, field,
                  "the server steps at most " + std::to_string(context_.max_robots) +
                      " robots in real time (--max-robots; " + std::to_string(now) +
                      " now, each session's own and its ghosts): remove a ghost or a session first");
}

void Classroom::remove(const Caller& caller, std::string_view id) {
  require(caller, Act::teach, id);
  collect();
  if (id == kMainSessionId) throw Refused(Reason::conflict, "session", "the main session cannot be removed");
  std::shared_ptr<Entry> entry;
  {
    const std::lock_guard lock(mutex_);
    const auto it = entries_.find(id);
    if (it == entries_.end())
      throw Refused(Reason::not_found, "session", "no session with id '" + std::string(id) + "'");
    entry = it->second;
    entries_.erase(it);
    student_hashes_.erase(entry->token_hash);
  }
  entry->session->stop();
  if (entry->attachment) entry->attachment->close("the session was removed");
  {
    const std::lock_guard lock(mutex_);
    retired_.push_back(entry);
  }
  if (context_.log) context_.log("session " + entry->id + " '" + entry->name + "' removed");
  if (context_.removed) context_.removed(entry->id);
}

std::shared_ptr<Classroom::Entry> Classroom::build_entry(const std::string& id, std::string name,
                                                         std::string token_hash, live::LiveConfig config,
                                                         std::shared_ptr<live::ScenarioStart> start) {
  auto entry = std::make_shared<Entry>();
  entry->id = id;
  entry->name = std::move(name);
  entry->token_hash = std::move(token_hash);
  entry->session = start ? std::make_unique<live::LiveSession>(std::move(config), std::move(*start))
                         : std::make_unique<live::LiveSession>(std::move(config));
  entry->history = context_.recorder.add(id, *entry->session);
  if (attach_) entry->attachment = attach_(id, *entry->session);
  entry->session->start();
  return entry;
}

void Classroom::register_entry(const std::shared_ptr<Entry>& entry, std::uint64_t serial) {
  student_hashes_[entry->token_hash] = entry->id;
  entry->serial = serial;
  serial_ = std::max(serial_, serial);
  entries_[entry->id] = entry;
}

void Classroom::restore(RestoredSession restored) {
  auto entry = build_entry(restored.id, std::move(restored.name), std::move(restored.token_hash),
                           std::move(restored.config), std::move(restored.start));
  {
    const std::lock_guard lock(mutex_);
    register_entry(entry, restored.serial);
  }
  if (context_.log) context_.log("session " + entry->id + " '" + entry->name + "' restored");
}

void Classroom::collect() {
  std::vector<std::shared_ptr<Entry>> gone;
  {
    const std::lock_guard lock(mutex_);
    std::erase_if(retired_, [&](std::shared_ptr<Entry>& e) {
      if (e.use_count() != 1) return false;
      gone.push_back(std::move(e));
      return true;
    });
  }
}  // `gone` frees them here, outside the lock

}  // namespace psplab::classroom
