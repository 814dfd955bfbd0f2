#include "server/cli/stored_class.hpp"

#include "server/io/json_input.hpp"

namespace psplab {

using nlohmann::json;

namespace {

/// Parses `text` (a column of `what` in the store's file) or throws InputError naming them.
json parse_stored(const store::Store& s, const std::string& what, const std::string& text) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) throw InputError("--data", s.file().string() + ": " + what + " is not JSON");
  return j;
}

}  // namespace

StoredClass read_stored_class(store::Store& s, const std::shared_ptr<const RobotModel>& model) {
  StoredClass out;
  for (store::SessionRecord& r : s.sessions()) {
    const std::string what = "session '" + r.id + "'";
    StoredSession stored{std::move(r), {}};
    try {
      stored.start = live::restore_session(parse_stored(s, what, stored.record.checkpoint), model);
    } catch (const FieldError& e) {
      throw InputError("--data", s.file().string() + ": " + what + ": its checkpoint's " +
                                     (e.field().empty() ? std::string("document") : e.field()) + " " + e.reason());
    } catch (const std::invalid_argument& e) {  // the engine's own checks of a restored robot
      throw InputError("--data", s.file().string() + ": " + what + ": " + e.what());
    }
    if (stored.record.id == "main")
      out.main = std::move(stored);
    else
      out.students.push_back(std::move(stored));
  }
  if (const auto text = s.meta("class")) {
    const json meta = parse_stored(s, "the class's meta", *text);
    if (!meta.is_object() || !meta["class_code"].is_string() || !meta["gains_locked"].is_boolean())
      throw InputError("--data", s.file().string() + ": the class's meta must hold class_code and gains_locked");
    out.class_code = meta["class_code"].get<std::string>();
    out.gains_locked = meta["gains_locked"].get<bool>();
  }
  if (const auto c = s.latest_challenge()) out.challenge = parse_stored(s, "the last challenge", c->results);
  return out;
}

}  // namespace psplab
