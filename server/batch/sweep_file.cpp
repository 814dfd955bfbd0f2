#include "server/batch/sweep_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "server/batch/interaction.hpp"
#include "server/batch/random_stream.hpp"
#include "server/io/action_json.hpp"
#include "server/io/json_input.hpp"
#include "server/io/scenario.hpp"

namespace psplab {
namespace {

using nlohmann::json;

constexpr const char* kFixedMetrics[] = {"completed",          "fault",   "max_mm",      "torque_max_nm",
                                         "saturation_s",       "rules",   "rules_added", "rules_pruned",
                                         "last_rule_change_s", "peak_mm", "recovery_s"};

double interpolate(const SweepRange& r, double u) {
  return r.log ? r.from * std::pow(r.to / r.from, u) : r.from + (r.to - r.from) * u;
}

/// Grid value k of a range: exact at both ends.
double grid_value(const SweepRange& r, int k) {
  if (r.steps == 1 || k == 0) return r.from;
  if (k == r.steps - 1) return r.to;
  return interpolate(r, static_cast<double>(k) / (r.steps - 1));
}

std::size_t grid_size(const SweepParameter& p) {
  return p.range ? static_cast<std::size_t>(p.range->steps) : p.values.size();
}

json grid_json_value(const SweepParameter& p, std::size_t k) {
  return p.range ? json(grid_value(*p.range, static_cast<int>(k))) : p.values[k];
}

/// Writes `value` to every target of `p` in `scenario`, or the generated sequence it seeds; appends the
/// generated sequence's kinds to `sequence` when given.
void write_value(json& scenario, const SweepParameter& p, const json& value, const std::string& field,
                 std::vector<std::string>* sequence = nullptr) {
  if (p.generate) {
    const double given = value.is_number() ? value.get<double>() : -1;
    const double seed = std::round(given);  // a grid range's values are whole numbers up to round-off
    if (!(seed >= 0 && seed <= 1e15 && std::abs(given - seed) <= 1e-9 * std::max(1.0, seed)))
      throw InputError(field, "an interaction sequence needs a whole-number seed in [0, 1e15], got " + value.dump());
    try {
      const std::vector<std::string> kinds =
          write_interaction_sequence(scenario, static_cast<std::uint64_t>(seed), p.intensity, p.gains_from);
      if (sequence) sequence->insert(sequence->end(), kinds.begin(), kinds.end());
    } catch (const FieldError& e) {
      throw InputError(field, std::string("cannot generate the sequence: ") + e.what());
    }
    return;
  }
  for (const SweepTarget& t : p.targets) {
    json v = value;
    if (t.scale) {
      if (!value.is_number()) throw InputError(field, "a scaled target needs numeric values, got " + value.dump());
      v = value.get<double>() * *t.scale;
    }
    try {
      scenario[t.path] = v;
    } catch (const json::exception& e) {
      throw InputError(field, "cannot write " + t.path.to_string() + " in the scenario: " + e.what());
    }
  }
}

nlohmann::json::json_pointer read_pointer(const json& v, const std::string& path) {
  const std::string text = read_string(v, path);
  if (text.empty() || text[0] != '/')
    throw InputError(path, "must be a JSON pointer such as \"/trajectory/radius\", got \"" + text + "\"");
  try {
    return json::json_pointer(text);
  } catch (const json::exception& e) {
    throw InputError(path, "is not a valid JSON pointer: " + std::string(e.what()));
  }
}

double read_scale(const json& v, const std::string& path) {
  const double s = read_number(v, path);
  if (s == 0 || std::abs(s) > 1e12) throw InputError(path, "must be non-zero and within ±1e12, got " + v.dump());
  return s;
}

SweepRange parse_range(const json& j, const std::string& path, SweepMode mode) {
  require_keys(j, path, {"from", "to", "steps", "log"});
  SweepRange r;
  r.from = read_number(required_field(j, "from", path), path + ".from");
  r.to = read_number(required_field(j, "to", path), path + ".to");
  optional_field(j, "log", path, [&](const json& v, const std::string& f) { r.log = read_bool(v, f); });
  if (r.log && !(r.from > 0 && r.to > 0)) throw InputError(path, "a log range needs from > 0 and to > 0");
  if (mode == SweepMode::grid) {
    r.steps = static_cast<int>(
        read_integer(required_field(j, "steps", path), path + ".steps", 1, static_cast<long>(kMaxSweepValues)));
  } else if (j.contains("steps")) {
    throw InputError(path + ".steps", "only a grid sweep takes steps (random mode draws from [from, to])");
  }
  if (!(r.from <= r.to)) throw InputError(path + ".to", "must not be below from");
  return r;
}

SweepParameter parse_parameter(const json& j, const std::string& path, SweepMode mode) {
  require_keys(j, path, {"name", "path", "set", "generate", "intensity", "gains_from", "values", "range"});
  SweepParameter p;
  if (j.contains("path") + j.contains("set") + j.contains("generate") != 1)
    throw InputError(
        path, "needs exactly one of path (a JSON pointer), set (a list of targets) or generate (\"interactions\")");
  optional_field(j, "generate", path, [&](const json& v, const std::string& f) {
    if (read_string(v, f) != "interactions") throw InputError(f, "must be \"interactions\", got " + v.dump());
    p.generate = true;
  });
  optional_field(j, "intensity", path, [&](const json& v, const std::string& f) {
    if (!j.contains("generate")) throw InputError(f, "only a generated parameter (\"generate\") takes an intensity");
    p.intensity = read_number(v, f, kMinInteractionIntensity, kMaxInteractionIntensity);
  });
  optional_field(j, "gains_from", path, [&](const json& v, const std::string& f) {
    if (!j.contains("generate")) throw InputError(f, "only a generated parameter (\"generate\") takes gains_from");
    parse_controller_choice(v, f);  // a valid controller; its kind is checked against the scenario's per run
    p.gains_from = v;
  });
  optional_field(j, "path", path, [&](const json& v, const std::string& f) {
    p.targets.push_back({read_pointer(v, f), std::nullopt});
    p.name = p.targets[0].path.to_string();
  });
  optional_field(j, "set", path, [&](const json& v, const std::string& f) {
    if (!v.is_array() || v.empty() || v.size() > kMaxSweepTargets)
      throw InputError(f, "must be an array of 1 to " + std::to_string(kMaxSweepTargets) + " targets {path, scale}");
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string t = f + "[" + std::to_string(i) + "]";
      require_keys(v[i], t, {"path", "scale"});
      SweepTarget target{read_pointer(required_field(v[i], "path", t), t + ".path"), std::nullopt};
      optional_field(v[i], "scale", t, [&](const json& s, const std::string& sf) { target.scale = read_scale(s, sf); });
      p.targets.push_back(target);
    }
  });
  optional_field(j, "name", path, [&](const json& v, const std::string& f) {
    p.name = read_string(v, f);
    if (p.name.empty() || p.name.size() > 64) throw InputError(f, "must be 1 to 64 characters");
  });
  if (p.name.empty()) throw InputError(path + ".name", "is required with set or generate");
  if (p.generate && mode == SweepMode::random)
    throw InputError(path + ".generate", "needs a grid sweep (its values are the seeds)");
  if (j.contains("values") == j.contains("range"))
    throw InputError(path, "needs exactly one of values (a list) or range ({from, to, …})");
  optional_field(j, "values", path, [&](const json& v, const std::string& f) {
    if (!v.is_array() || v.empty() || v.size() > kMaxSweepValues)
      throw InputError(f, "must be an array of 1 to " + std::to_string(kMaxSweepValues) + " values");
    p.values.assign(v.begin(), v.end());
  });
  optional_field(j, "range", path, [&](const json& v, const std::string& f) { p.range = parse_range(v, f, mode); });
  return p;
}

/// Each value of `p` alone in the base scenario: catches a bad value before any run.
void check_values(const Sweep& s, const SweepParameter& p, const std::string& path) {
  std::vector<json> probes = p.values;
  if (p.range) {
    if (s.mode == SweepMode::grid)
      for (int k = 0; k < p.range->steps; ++k) probes.push_back(grid_value(*p.range, k));
    else
      probes = {p.range->from, p.range->to};
  }
  for (const json& value : probes) {
    json scenario = s.base;
    write_value(scenario, p, value, path);
    try {
      parse_scenario(scenario, s.base_dir);
    } catch (const InputError& e) {
      throw InputError(path, "value " + value.dump() + " gives an invalid scenario: " + e.what());
    }
  }
}

}  // namespace

std::vector<std::string> sweep_metric_names(const std::vector<std::string>& windows) {
  std::vector<std::string> names(std::begin(kFixedMetrics), std::end(kFixedMetrics));
  for (const std::string& w : windows) {
    names.push_back(w + ".rms_mm");
    names.push_back(w + ".max_mm");
  }
  return names;
}

long Sweep::run_count() const {
  if (mode == SweepMode::random) return samples;
  long n = 1;
  for (const SweepParameter& p : parameters) n *= static_cast<long>(grid_size(p));
  return n;
}

json Sweep::run_parameters(long run) const {
  json values = json::object();
  if (mode == SweepMode::grid) {
    std::vector<std::size_t> index(parameters.size());
    long rest = run;
    for (std::size_t i = parameters.size(); i-- > 0;) {  // the last parameter varies fastest
      const auto n = static_cast<long>(grid_size(parameters[i]));
      index[i] = static_cast<std::size_t>(rest % n);
      rest /= n;
    }
    for (std::size_t i = 0; i < parameters.size(); ++i)
      values[parameters[i].name] = grid_json_value(parameters[i], index[i]);
    return values;
  }
  RandomStream stream(seed ^ (static_cast<std::uint64_t>(run) + 1) * 0xD1B54A32D192ED03ULL);
  for (const SweepParameter& p : parameters) {
    const double u = stream.unit();
    if (p.range) {
      values[p.name] = interpolate(*p.range, u);
    } else {
      const auto k = std::min(p.values.size() - 1, static_cast<std::size_t>(u * static_cast<double>(p.values.size())));
      values[p.name] = p.values[k];
    }
  }
  return values;
}

json Sweep::run_scenario(long run, std::vector<std::string>* sequence) const {
  const json values = run_parameters(run);
  json scenario = base;
  for (const bool generated : {false, true}) {  // sequences last: they read the controller written before
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      if (parameters[i].generate != generated) continue;
      write_value(scenario, parameters[i], values[parameters[i].name], "parameters[" + std::to_string(i) + "]",
                  sequence);
    }
  }
  return scenario;
}

std::string Sweep::fingerprint() const {
  json canonical = {
      {"base", base}, {"mode", mode == SweepMode::grid ? "grid" : "random"}, {"seed", seed}, {"samples", samples}};
  json params = json::array();
  for (const SweepParameter& p : parameters) {
    json targets = json::array();
    for (const SweepTarget& t : p.targets)
      targets.push_back({t.path.to_string(), t.scale ? json(*t.scale) : json(nullptr)});
    params.push_back(
        {{"name", p.name},
         {"targets", targets},
         {"generate", p.generate},
         {"intensity", p.intensity},
         {"gains_from", p.gains_from},
         {"values", p.values},
         {"range", p.range ? json{p.range->from, p.range->to, p.range->steps, p.range->log} : json(nullptr)}});
  }
  canonical["parameters"] = params;
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : canonical.dump()) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  std::ostringstream os;
  os << std::hex << h;
  return os.str();
}

Sweep parse_sweep(const json& j, const std::filesystem::path& dir) {
  if (!j.is_object()) throw InputError("sweep", "must be a JSON object, got " + j.dump());
  require_keys(j, "", {"name", "description", "base", "base_file", "mode", "samples", "seed", "parameters", "pass"});
  Sweep s;
  s.base_dir = dir;
  optional_field(j, "name", "", [&](const json& v, const std::string& f) { s.name = read_string(v, f); });
  if (j.contains("base") == j.contains("base_file"))
    throw InputError("base", "needs exactly one of base (a scenario object) or base_file (a path)");
  optional_field(j, "base", "", [&](const json& v, const std::string&) { s.base = v; });
  optional_field(j, "base_file", "", [&](const json& v, const std::string& f) {
    const std::filesystem::path file = dir / read_string(v, f);
    s.base = read_json_file(file, f);
    s.base_dir = file.parent_path();
  });
  try {
    parse_scenario(s.base, s.base_dir);
  } catch (const InputError& e) {
    throw InputError("base", e.what());
  }
  optional_field(j, "mode", "", [&](const json& v, const std::string& f) {
    s.mode = read_enum<SweepMode>(v, f, {{"grid", SweepMode::grid}, {"random", SweepMode::random}});
  });
  if (s.mode == SweepMode::random) {
    s.samples = static_cast<long>(read_integer(required_field(j, "samples", ""), "samples", 1, kMaxSweepRuns));
    optional_field(j, "seed", "", [&](const json& v, const std::string& f) {
      if (!v.is_number_integer() || v.get<std::int64_t>() < 0)
        throw InputError(f, "must be a non-negative integer, got " + v.dump());
      s.seed = v.get<std::uint64_t>();
    });
  } else {
    for (const char* key : {"samples", "seed"})
      if (j.contains(key)) throw InputError(key, "only a random sweep takes samples and seed");
  }

  const json& params = required_field(j, "parameters", "");
  if (!params.is_array() || params.empty() || params.size() > kMaxSweepParameters)
    throw InputError("parameters", "must be an array of 1 to " + std::to_string(kMaxSweepParameters) + " parameters");
  double runs = 1;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string path = "parameters[" + std::to_string(i) + "]";
    s.parameters.push_back(parse_parameter(params[i], path, s.mode));
    for (std::size_t k = 0; k + 1 < s.parameters.size(); ++k)
      if (s.parameters[k].name == s.parameters.back().name)
        throw InputError(path + ".name", "repeats \"" + s.parameters[k].name + "\"");
    runs *= static_cast<double>(grid_size(s.parameters.back()));
  }
  if (s.mode == SweepMode::grid && runs > static_cast<double>(kMaxSweepRuns)) {
    std::ostringstream os;
    os << "the grid has " << runs << " runs, more than the limit of " << kMaxSweepRuns;
    throw InputError("parameters", os.str());
  }
  for (std::size_t i = 0; i < s.parameters.size(); ++i)
    check_values(s, s.parameters[i], "parameters[" + std::to_string(i) + "]");

  if (const auto pass = j.find("pass"); pass != j.end()) {
    require_keys(*pass, "pass", {"metric", "max"});
    SweepPass p{read_string(required_field(*pass, "metric", "pass"), "pass.metric"),
                read_number(required_field(*pass, "max", "pass"), "pass.max")};
    std::vector<std::string> windows;
    for (const ReportWindow& w : parse_scenario(s.base, s.base_dir).windows) windows.push_back(w.name);
    std::string list;
    bool known = false;
    for (const std::string& name : sweep_metric_names(windows)) {
      if (name == "completed" || name == "fault") continue;
      known = known || name == p.metric;
      list += (list.empty() ? "" : ", ") + name;
    }
    if (!known) throw InputError("pass.metric", "must be one of " + list + ", got \"" + p.metric + "\"");
    s.pass = p;
  }
  return s;
}

Sweep load_sweep(const std::filesystem::path& file) {
  return parse_sweep(read_json_file(file, "SWEEP.json"), file.parent_path());
}

}  // namespace psplab
