#include "server/cli/sweep_merge.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "server/io/cli_options.hpp"
#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

/// One shard found on disk.
struct ShardFile {
  std::filesystem::path info;  ///< its runs*.json
  json description;
};

/// A row with its original text.
struct Row {
  long run;
  std::string line;
  json value;
};

std::vector<ShardFile> find_shards(const std::vector<std::string>& dirs) {
  static const std::regex name(R"(runs(-\d+-of-\d+)?\.json)");
  std::vector<ShardFile> shards;
  for (const std::string& d : dirs) {
    std::error_code error;
    std::filesystem::directory_iterator it(d, error);
    if (error) throw InputError(d, "cannot read the folder: " + error.message());
    std::vector<std::filesystem::path> files;
    for (const auto& entry : it)
      if (std::regex_match(entry.path().filename().string(), name)) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      const json j = read_json_file(f, f.string());
      if (!j.is_object()) throw InputError(f.string(), "is not a shard description (JSON object)");
      for (const char* key : {"fingerprint", "runs_total", "shard", "shards", "rows"})
        if (!j.contains(key))
          throw InputError(f.string(), std::string("has no \"") + key + "\": not written by psplab sweep");
      shards.push_back({f, j});
    }
  }
  if (shards.empty()) throw InputError("DIR", "no runs.json or runs-I-of-N.json in the given folders");
  return shards;
}

/// Checks that the shards form one whole sweep; returns its number of runs.
long check_complete(const std::vector<ShardFile>& shards) {
  const json& first = shards[0].description;
  const long count = first["shards"].get<long>();
  std::vector<std::string> seen(static_cast<std::size_t>(count));
  for (const ShardFile& s : shards) {
    const json& d = s.description;
    if (d["fingerprint"] != first["fingerprint"])
      throw InputError(s.info.string(), "belongs to another sweep (fingerprint " + d["fingerprint"].get<std::string>() +
                                            ", " + shards[0].info.string() + " has " +
                                            first["fingerprint"].get<std::string>() + ")");
    if (d["shards"].get<long>() != count)
      throw InputError(s.info.string(), "is a shard of " + d["shards"].dump() + ", " + shards[0].info.string() +
                                            " of " + std::to_string(count));
    const long index = d["shard"].get<long>();
    if (index < 0 || index >= count) throw InputError(s.info.string(), "shard index out of range");
    auto& slot = seen[static_cast<std::size_t>(index)];
    if (!slot.empty())
      throw InputError(s.info.string(), "repeats shard " + std::to_string(index) + " (also in " + slot + ")");
    slot = s.info.string();
  }
  std::string missing;
  for (long i = 0; i < count; ++i)
    if (seen[static_cast<std::size_t>(i)].empty()) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  if (!missing.empty()) throw InputError("DIR", "shards missing: " + missing + " of " + std::to_string(count));
  return first["runs_total"].get<long>();
}

std::vector<Row> read_rows(const std::vector<ShardFile>& shards, long total) {
  std::vector<Row> rows;
  for (const ShardFile& s : shards) {
    const std::filesystem::path file = s.info.parent_path() / s.description["rows"].get<std::string>();
    std::ifstream in(file);
    if (!in) throw InputError(file.string(), "cannot open the shard's rows");
    const long count = s.description["shards"].get<long>(), index = s.description["shard"].get<long>();
    std::string line;
    for (long n = 1; std::getline(in, line); ++n) {
      const std::string where = file.string() + ":" + std::to_string(n);
      json j = json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object() || !j.contains("run") || !j["run"].is_number_integer())
        throw InputError(where, "is not a sweep row");
      const long run = j["run"].get<long>();
      if (run < 0 || run >= total || run % count != index)
        throw InputError(where, "run " + std::to_string(run) + " does not belong to this shard");
      rows.push_back({run, line, std::move(j)});
    }
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.run < b.run; });
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto expected = static_cast<long>(i);
    if (rows[i].run < expected) throw InputError("DIR", "run " + std::to_string(rows[i].run) + " appears twice");
    if (rows[i].run > expected) throw InputError("DIR", "run " + std::to_string(expected) + " is missing");
  }
  if (static_cast<long>(rows.size()) != total)
    throw InputError("DIR", "has " + std::to_string(rows.size()) + " runs, the sweep " + std::to_string(total));
  return rows;
}

/// The metric of a completed run, or nothing.
std::optional<double> rank_value(const Row& r, const std::string& metric) {
  const auto m = r.value.find("metrics");
  if (m == r.value.end() || !(*m)["completed"].get<bool>()) return std::nullopt;
  const auto v = m->find(metric);
  if (v == m->end() || !v->is_number()) return std::nullopt;
  return v->get<double>();
}

}  // namespace

int cmd_sweep_merge(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  const CliOptions opts(args, {"out", "rank", "top"}, {"descending"});
  if (opts.positional().empty()) throw InputError("DIR", "sweep-merge takes one or more sweep output folders");
  const std::vector<ShardFile> shards = find_shards(opts.positional());
  const std::vector<Row> rows = read_rows(shards, check_complete(shards));

  if (const auto file = opts.get("out")) {
    std::ofstream merged(*file);
    if (!merged) throw InputError("--out", "cannot write '" + *file + "'");
    for (const Row& r : rows) merged << r.line << '\n';
  }
  const auto metric = opts.get("rank");
  if (!metric) {
    if (opts.flag("descending") || opts.get("top")) throw InputError("--rank", "is needed by --descending and --top");
    if (!opts.get("out"))
      for (const Row& r : rows) out << r.line << '\n';
    err << "sweep-merge: " << shards.size() << " shard(s), " << rows.size() << " runs\n";
    return 0;
  }
  const auto top =
      opts.integer("top", static_cast<std::int64_t>(rows.size()), 1, static_cast<std::int64_t>(rows.size()) + 1);
  std::vector<std::pair<double, const Row*>> ranked;
  std::vector<const Row*> unranked;
  for (const Row& r : rows) {
    if (const auto v = rank_value(r, *metric))
      ranked.emplace_back(*v, &r);
    else
      unranked.push_back(&r);
  }
  if (ranked.empty() && !rows.empty()) {
    std::string names;
    for (const Row& r : rows)
      if (const auto m = r.value.find("metrics"); m != r.value.end()) {
        for (const auto& [key, v] : m->items())
          if (v.is_number()) names += (names.empty() ? "" : ", ") + key;
        break;
      }
    throw InputError("--rank",
                     "no completed run has a number for \"" + *metric + "\" (numeric metrics: " + names + ")");
  }
  const bool descending = opts.flag("descending");
  std::stable_sort(ranked.begin(), ranked.end(),
                   [&](const auto& a, const auto& b) { return descending ? a.first > b.first : a.first < b.first; });
  long printed = 0;
  for (std::size_t i = 0; i < ranked.size() && printed < top; ++i, ++printed) {
    json j = ranked[i].second->value;
    j["rank"] = i + 1;
    out << j.dump() << '\n';
  }
  for (const Row* r : unranked)
    if (printed++ < top) out << r->line << '\n';
  err << "sweep-merge: " << shards.size() << " shard(s), " << rows.size() << " runs, " << ranked.size() << " ranked by "
      << *metric << (descending ? " (largest first)" : " (smallest first)") << ", " << unranked.size() << " unranked\n";
  return 0;
}

}  // namespace psplab
