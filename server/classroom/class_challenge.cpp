#include "server/classroom/class_challenge.hpp"

#include <algorithm>
#include <sstream>

#include "server/batch/run_score.hpp"
#include "server/batch/scenario_run.hpp"
#include "server/classroom/refusal.hpp"
#include "server/io/json_input.hpp"

namespace psplab::classroom {

using nlohmann::json;

json contestant_scenario(const json& challenge, const live::ControllerView& controller) {
  json s = challenge;
  s["controller"] = {{"kind", controller.kind}};
  s["simulation"]["loop_timing"] = "modelled";
  json timeline = json::array();
  for (std::size_t j = 0; j < 3; ++j) {
    json params = json::object();
    for (const auto& [name, value] : controller.params[j]) params[name] = value;
    timeline.push_back({{"time", 0.0}, {"controller", {{"params", params}, {"joint", j}}}});
  }
  for (const json& entry : challenge.value("timeline", json::array())) timeline.push_back(entry);
  s["timeline"] = std::move(timeline);
  s.erase("output");  // the default report windows: the score does not depend on them
  if (challenge.contains("output") && challenge["output"].contains("recovery_threshold"))
    s["output"] = {{"recovery_threshold", challenge["output"]["recovery_threshold"]}};
  return s;
}

ClassChallenge::~ClassChallenge() {
  if (worker_.joinable()) worker_.join();
}

void ClassChallenge::start(json challenge, std::vector<Contestant> contestants) {
  const std::lock_guard lock(mutex_);
  if (running_) throw Refused(Reason::conflict, "scenario", "a challenge is being scored; wait for its results");
  if (worker_.joinable()) worker_.join();  // the last one's thread, done
  running_ = true;
  info_ = {{"name", challenge.value("name", "")},
           {"title", challenge.value("title", "")},
           {"description", challenge.value("description", "")}};
  contestants_ = contestants.size();
  results_.clear();
  worker_ = std::thread([this, c = std::move(challenge), people = std::move(contestants)]() mutable {
    score_all(std::move(c), std::move(people));
  });
}

void ClassChallenge::score_all(json challenge, std::vector<Contestant> contestants) {
  for (const Contestant& c : contestants) {
    json scenario = contestant_scenario(challenge, c.controller);
    json result = {{"session", c.session}, {"name", c.name}, {"scenario", scenario}};
    try {
      result["score"] = run_scenario(parse_scenario(scenario, "."), std::nullopt)["score"];
    } catch (const std::exception& e) {  // a gain the challenge's scenario refuses: ranked last, with why
      result["score"] = {{"fault", {{"text", std::string("refused: ") + e.what()}, {"time", 0.0}}}};
    }
    const std::lock_guard lock(mutex_);
    results_.push_back(std::move(result));
  }
  const std::lock_guard lock(mutex_);
  std::stable_sort(results_.begin(), results_.end(), [](const json& a, const json& b) {
    const bool a_scored = a["score"].contains("tool_error_rms_mm"), b_scored = b["score"].contains("tool_error_rms_mm");
    if (a_scored != b_scored) return a_scored;
    return a_scored && ranks_before(a["score"], b["score"]);
  });
  running_ = false;
}

json ClassChallenge::results() const {
  const std::lock_guard lock(mutex_);
  json out = {{"state", info_.is_null() ? "none"
                        : running_      ? "running"
                                        : "done"},
              {"scenario", info_},
              {"contestants", contestants_},
              {"scored", results_.size()},
              {"results", json::array()}};
  if (running_) return out;  // ranked once every run is scored
  for (std::size_t k = 0; k < results_.size(); ++k) {
    json r = results_[k];
    r["rank"] = k + 1;
    out["results"].push_back(std::move(r));
  }
  return out;
}

void ClassChallenge::restore(const json& stored) {
  if (!stored.is_object() || stored.value("state", "") != "done" || !stored["scenario"].is_object() ||
      !stored["results"].is_array() || !stored["contestants"].is_number_unsigned())
    throw InputError("challenge", "must be the results of a finished challenge");
  const std::lock_guard lock(mutex_);
  if (running_) return;
  info_ = stored["scenario"];
  contestants_ = stored["contestants"].get<std::size_t>();
  results_.clear();
  for (json r : stored["results"]) {
    r.erase("rank");  // results() ranks them by their order
    results_.push_back(std::move(r));
  }
}

std::string ClassChallenge::results_csv() const {
  const json r = results();
  std::ostringstream csv;
  csv << "rank,session,name,tool_error_rms_mm,tool_error_max_mm,itae,control_effort,saturation_time_s,"
         "time_in_fault_s,fault\n";
  const auto field = [](const json& score, const char* key) {
    return score.contains(key) && score[key].is_number() ? score[key].dump() : std::string();
  };
  for (const json& x : r["results"]) {
    const json& s = x["score"];
    std::string name = x["name"].get<std::string>(), fault;
    if (s.contains("fault") && s["fault"].is_object()) fault = s["fault"]["text"].get<std::string>();
    const auto quoted = [](std::string text) {  // RFC 4180: quotes doubled inside quotes
      std::string q = "\"";
      for (char ch : text) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      return q + "\"";
    };
    csv << x["rank"].dump() << ',' << x["session"].get<std::string>() << ',' << quoted(name) << ','
        << field(s, "tool_error_rms_mm") << ',' << field(s, "tool_error_max_mm") << ',' << field(s, "itae") << ','
        << field(s, "control_effort") << ',' << field(s, "saturation_time_s") << ',' << field(s, "time_in_fault_s")
        << ',' << quoted(fault) << '\n';
  }
  return csv.str();
}

}  // namespace psplab::classroom
