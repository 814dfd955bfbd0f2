#include "server/classroom/library.hpp"

#include <algorithm>
#include <cctype>

#include "server/classroom/session_capture.hpp"
#include "server/io/json_input.hpp"
#include "server/live/command_json.hpp"

namespace psplab::classroom {

using nlohmann::json;
using store::LibraryKind;

namespace {

constexpr std::string_view kWhat = "changing the library";

json item_json(const store::LibraryItem& item, LibraryKind kind) {
  json j = {{"id", item.id},     {"kind", store::library_kind_name(kind)},
            {"name", item.name}, {"created", item.created},
            {"size", item.size}, {"source", item.source}};
  if (kind == LibraryKind::rules) j["run_id"] = item.run_id ? json(*item.run_id) : json(nullptr);
  return j;
}

json list_json(store::Store& s, LibraryKind kind) {
  json entries = json::array();
  for (const store::LibraryItem& item : s.library(kind)) entries.push_back(item_json(item, kind));
  return entries;
}

std::string kind_name(LibraryKind kind) { return std::string(store::library_kind_name(kind)); }

/// Adds an entry of `kind` called `name` through `add` once the name is free and the kind has room;
/// returns its item. Runs on the writer's thread.
json add_entry(store::Store& s, LibraryKind kind, const std::string& name,
               const std::function<std::int64_t(store::Store&)>& add) {
  if (s.library_find(kind, name))
    throw Refused(Reason::conflict, "name",
                  "the library has " + kind_name(kind) + " called '" + name + "' already: pick another name");
  if (s.library(kind).size() >= kMaxLibraryEntries)
    throw Refused(Reason::conflict, kind_name(kind),
                  "the library holds at most " + std::to_string(kMaxLibraryEntries) + " " + kind_name(kind) +
                      "; delete one first");
  const std::int64_t id = add(s);
  return item_json(*s.library_item(kind, id), kind);
}

/// not_found naming path.id: no entry `id` of `kind`.
Refused missing_entry(LibraryKind kind, std::int64_t id) {
  return Refused(Reason::not_found, "path.id",
                 "the library has no " + kind_name(kind) + " entry " + std::to_string(id));
}

/// too_large naming `field` when `bytes` exceed kMaxLibraryEntryBytes.
void check_size(std::size_t bytes, const std::string& field) {
  if (bytes > kMaxLibraryEntryBytes)
    throw Refused(Reason::too_large, field,
                  "this entry's JSON is " + std::to_string(bytes) + " bytes, more than the " +
                      std::to_string(kMaxLibraryEntryBytes) + " an entry may hold");
}

/// A download's file name: the entry's name in [A-Za-z0-9._-] (others as '-') and `suffix`.
std::string file_name(const std::string& name, std::string_view suffix) {
  std::string out;
  for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ? c : '-';
  return (out.empty() ? std::string("entry") : out) + std::string(suffix);
}

/// Runs `f` and hands its item, or the refusal it threw, to `done` (on a thread that has no catch).
void answer(const EntryDone& done, const std::function<json()>& f) {
  try {
    done(f());
  } catch (const Refused& e) {
    done(e.refusal());
  } catch (const store::StoreError& e) {
    done(store_refusal(e));
    throw;  // the writer counts and logs the store's failure
  } catch (const std::exception& e) {
    done(Refusal{Reason::internal, "", e.what()});
  }
}

}  // namespace

std::string library_entry_name(const json& value, const std::string& field) {
  if (!value.is_string() || value.get<std::string>().empty() ||
      utf8_characters(value.get<std::string>()) > kMaxLibraryName)
    throw InputError(field, "must be a string of 1 to " + std::to_string(kMaxLibraryName) + " characters");
  std::string name = value.get<std::string>();
  if (std::any_of(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    throw InputError(field, "must not hold control characters");
  return name;
}

json Library::overview() const {
  json all = context_.writer.call([](store::Store& s) {
    json j = json::object();
    for (LibraryKind k : {LibraryKind::run, LibraryKind::rules, LibraryKind::session})
      j[kind_name(k)] = list_json(s, k);
    return j;
  });
  all["limits"] = {{"entries", kMaxLibraryEntries}, {"name", kMaxLibraryName}, {"entry_bytes", kMaxLibraryEntryBytes}};
  return all;
}

json Library::list(LibraryKind kind) const {
  json list = context_.writer.call([kind](store::Store& s) { return list_json(s, kind); });
  return {{"kind", kind_name(kind)}, {"entries", std::move(list)}, {"max", kMaxLibraryEntries}};
}

json Library::entry(LibraryKind kind, std::int64_t id) const {
  json found = context_.writer.call([kind, id](store::Store& s) -> json {
    const auto item = s.library_item(kind, id);
    if (!item) return nullptr;
    json j = item_json(*item, kind);
    if (kind == LibraryKind::run) {
      const store::SavedRun run = *s.run(id);
      j["scenario"] = json::parse(run.scenario);
      j["summary"] = json::parse(run.summary);
    } else if (kind == LibraryKind::rules) {
      j["rules"] = json::parse(s.rules(id)->rules);
    } else {
      const store::SavedSession saved = *s.saved_session(id);
      j["step"] = saved.step;
      j["time"] = saved.time;
      j["checkpoint"] = json::parse(saved.checkpoint);
      j["export"] = json::parse(saved.export_scenario);
    }
    return j;
  });
  if (found.is_null()) throw missing_entry(kind, id);
  return found;
}

Library::File Library::file(LibraryKind kind, std::int64_t id) const {
  json found = entry(kind, id);
  const char* part = kind == LibraryKind::run ? "scenario" : kind == LibraryKind::rules ? "rules" : "export";
  const std::string suffix = kind == LibraryKind::rules ? ".rules.json" : ".scenario.json";
  return {file_name(found["name"].get<std::string>(), suffix), std::move(found[part])};
}

json Library::upload(const Caller& caller, LibraryKind kind, const std::string& name, const json& content) {
  context_.classroom.require(caller, Act::teach, "", kWhat);
  const Member main = context_.classroom.get(kMainSessionId);
  if (kind == LibraryKind::run) {
    if (!content.is_object()) throw Refused(Reason::invalid, "scenario", "must be a scenario file's object");
    try {
      main.session->prepare_scenario(content);  // exactly what POST /session/scenario checks
    } catch (const InputError& e) {
      throw Refused(Reason::invalid, e.field().empty() ? "scenario" : "scenario." + e.field(), e.message());
    }
  } else {
    live::parse_command("snapshot", {{"rules", content}}, main.session->action_context(), "");  // as PUT /snapshot
  }
  const std::string text = content.dump();
  json item = context_.writer.call([&](store::Store& s) {
    return add_entry(s, kind, name, [&](store::Store& st) {
      return kind == LibraryKind::run ? st.add_run({name, "upload", text, "{}"})
                                      : st.add_rules({name, "upload", text, std::nullopt});
    });
  });
  if (context_.log) context_.log("library: " + kind_name(kind) + " " + item["id"].dump() + " '" + name + "' uploaded");
  return item;
}

void Library::save(const Caller& caller, LibraryKind kind, const std::string& name, const std::string& session,
                   live::RobotId robot, EntryDone done) {
  context_.classroom.require(caller, Act::teach, "", kWhat);
  const Member member = context_.classroom.get(session);
  store::StoreWriter& writer = context_.writer;
  auto saved = [name, log = context_.log, kind](const json& item, const std::string& from) {
    if (log) log("library: " + kind_name(kind) + " " + item["id"].dump() + " '" + name + "' saved from " + from);
  };
  if (kind == LibraryKind::session) {
    // the handlers hold no reference to the session (as the keeper's): one removed meanwhile refuses
    capture_session(*member.session, [&writer, done, name, session, saved](std::shared_ptr<SessionCapture> capture,
                                                                           const std::string& why_not) {
      if (!capture) return done(Refusal{Reason::busy, "session", why_not});
      writer.post([done, name, session, saved, capture](store::Store& s) {
        answer(done, [&] {
          const std::string source = "session " + session + " at step " + std::to_string(capture->state.step);
          store::SavedSession entry{name,
                                    source,
                                    capture->state.step,
                                    capture->state.time,
                                    capture->checkpoint().dump(),
                                    capture->export_scenario.dump()};
          check_size(entry.checkpoint.size() + entry.export_scenario.size(), "session");
          json item =
              add_entry(s, LibraryKind::session, name, [&](store::Store& st) { return st.add_saved_session(entry); });
          saved(item, source);
          return item;
        });
      });
    });
    return;
  }
  if (kind == LibraryKind::rules) {
    context_.classroom.submit(caller, session, live::ExportSnapshot{robot},
                              [&writer, done, name, session, robot, saved](const live::Reply& r) {
                                if (!r.ok) return done(from_command(r.error));
                                writer.post([done, name, session, robot, saved, text = r.body.dump()](store::Store& s) {
                                  answer(done, [&] {
                                    const std::string source =
                                        "session " + session + (robot == 0 ? "" : " robot " + std::to_string(robot));
                                    json item = add_entry(s, LibraryKind::rules, name, [&](store::Store& st) {
                                      return st.add_rules({name, source, text, std::nullopt});
                                    });
                                    saved(item, source);
                                    return item;
                                  });
                                });
                              });
    return;
  }
  // a run: the session's figures now (its entry in the class's list) and its scenario export
  json summary = context_.classroom.describe(member);
  summary.erase("clients");
  context_.classroom.submit(
      caller, session, live::ExportScenario{}, [&writer, done, name, session, saved, summary](const live::Reply& r) {
        if (!r.ok) return done(from_command(r.error));
        writer.post([done, name, session, saved, summary, text = r.body.dump()](store::Store& s) {
          answer(done, [&] {
            const std::string source = "session " + session + " at step " + summary.value("step", json(0)).dump();
            check_size(text.size(), "session");
            json item = add_entry(s, LibraryKind::run, name, [&](store::Store& st) {
              return st.add_run({name, source, text, summary.dump()});
            });
            saved(item, source);
            return item;
          });
        });
      });
}

json Library::rename(const Caller& caller, LibraryKind kind, std::int64_t id, const std::string& name) {
  context_.classroom.require(caller, Act::teach, "", kWhat);
  json item = context_.writer.call([&](store::Store& s) -> json {
    if (!s.library_item(kind, id)) return nullptr;
    if (const auto other = s.library_find(kind, name); other && *other != id)
      throw Refused(Reason::conflict, "name", "the library has " + kind_name(kind) + " called '" + name + "' already");
    s.rename_library_item(kind, id, name);
    return item_json(*s.library_item(kind, id), kind);
  });
  if (item.is_null()) throw missing_entry(kind, id);
  if (context_.log) context_.log("library: " + kind_name(kind) + " " + std::to_string(id) + " renamed '" + name + "'");
  return item;
}

void Library::remove(const Caller& caller, LibraryKind kind, std::int64_t id) {
  context_.classroom.require(caller, Act::teach, "", kWhat);
  if (!context_.writer.call([kind, id](store::Store& s) { return s.remove_library_item(kind, id); }))
    throw missing_entry(kind, id);
  if (context_.log) context_.log("library: " + kind_name(kind) + " " + std::to_string(id) + " deleted");
}

void Library::load(const Caller& caller, LibraryKind kind, std::int64_t id, const std::string& session,
                   const json& robot, live::ReplyHandler on_reply) {
  const Member member = context_.classroom.get(session);
  if (kind == LibraryKind::rules) {
    const auto rules = context_.writer.call([id](store::Store& s) { return s.rules(id); });
    if (!rules) throw missing_entry(kind, id);
    json put = {{"rules", json::parse(rules->rules)}};
    if (!robot.is_null()) put["robot"] = robot;
    return context_.classroom.submit(caller, session,
                                     live::parse_command("snapshot", put, member.session->action_context(), ""),
                                     std::move(on_reply));
  }
  const auto run = context_.writer.call([id](store::Store& s) { return s.run(id); });
  if (!run) throw missing_entry(kind, id);
  context_.classroom.submit(caller, session,
                            live::LoadScenario{member.session->prepare_scenario(json::parse(run->scenario))},
                            std::move(on_reply));
}

void Library::load_session(const Caller& caller, std::int64_t id, std::string name, CreateDone done) {
  context_.classroom.create(caller, NewSession{std::move(name), FromSaved{id}, std::nullopt, {}}, std::move(done));
}

live::RestoredStart Library::restore(std::int64_t id) const {
  const auto saved = context_.writer.call([id](store::Store& s) { return s.saved_session(id); });
  if (!saved) throw Refused(Reason::not_found, "from.saved", "the library has no saved session " + std::to_string(id));
  try {
    return live::restore_session(json::parse(saved->checkpoint), context_.model);
  } catch (const FieldError& e) {
    throw Refused(Reason::conflict, "from.saved",
                  "saved session " + std::to_string(id) + " does not read back on this server: " +
                      (e.field().empty() ? std::string("its checkpoint") : e.field()) + " " + e.reason());
  } catch (const std::invalid_argument& e) {  // the engine's own checks of a restored robot
    throw Refused(Reason::conflict, "from.saved",
                  "saved session " + std::to_string(id) + " does not fit this server: " + e.what());
  }
}

}  // namespace psplab::classroom
