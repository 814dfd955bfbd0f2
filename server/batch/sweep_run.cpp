#include "server/batch/sweep_run.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "server/batch/scenario_run.hpp"
#include "server/io/json_input.hpp"
#include "server/io/scenario.hpp"

namespace psplab {
namespace {

using nlohmann::json;

double max_of(const json& array) {
  double m = 0;
  for (const json& v : array) m = std::max(m, v.get<double>());
  return m;
}

int sum_of(const json& array) {
  int n = 0;
  for (const json& v : array) n += v.get<int>();
  return n;
}

}  // namespace

long shard_size(long total, const SweepShard& shard) {
  return total > shard.index ? (total - shard.index + shard.count - 1) / shard.count : 0;
}

std::string shard_stem(const SweepShard& shard) {
  return shard.count == 1 ? "runs" : "runs-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

json sweep_metrics(const json& summary, const std::optional<SweepPass>& pass) {
  json m = {{"completed", summary["completed"]}, {"fault", summary["fault"]}};
  for (const json& w : summary["windows"]) {
    const std::string name = w["name"].get<std::string>();
    m[name + ".rms_mm"] = w["tool_error_rms_mm"];
    m[name + ".max_mm"] = w["tool_error_max_mm"];
  }
  m["max_mm"] = summary["tool_error_max_mm"];
  m["torque_max_nm"] = max_of(summary["torque"]["max_abs"]);
  m["saturation_s"] = max_of(summary["torque"]["saturation_time_s"]);
  m["rules"] = sum_of(summary["rules"]["final"]);
  m["rules_added"] = sum_of(summary["rules"]["added"]);
  m["rules_pruned"] = sum_of(summary["rules"]["pruned"]);
  m["last_rule_change_s"] = summary["rules"]["last_change_time"];
  const json& responses = summary["disturbance_responses"];
  m["peak_mm"] = responses.empty() ? json(nullptr) : responses[0]["peak_error_mm"];
  m["recovery_s"] = responses.empty() ? json(nullptr) : responses[0]["recovery_time_s"];
  if (pass) {
    const json& value = m[pass->metric];
    m["pass"] = summary["completed"].get<bool>() && value.is_number() && value.get<double>() <= pass->max;
  }
  return m;
}

SweepRow run_sweep_row(const Sweep& sweep, long run) {
  SweepRow r;
  r.row = {{"run", run}, {"params", sweep.run_parameters(run)}};
  Scenario scenario;
  std::vector<std::string> sequence;
  try {
    const json scenario_json = sweep.run_scenario(run, &sequence);
    if (!sequence.empty()) r.row["sequence"] = sequence;
    scenario = parse_scenario(scenario_json, sweep.base_dir);
  } catch (const InputError& e) {
    r.row["error"] = e.what();
    return r;
  }
  json summary = run_scenario(scenario, std::nullopt);
  r.row["metrics"] = sweep_metrics(summary, sweep.pass);
  r.simulated = (summary["steps"].get<double>() +
                 std::round(scenario.warm_start.learn_for / scenario.simulation.control_period)) *
                scenario.simulation.control_period;
  return r;
}

SweepProgress run_sweep(const Sweep& sweep, const SweepShard& shard, int jobs,
                        const std::function<void(const json&)>& write,
                        const std::function<void(const SweepProgress&)>& progress, double interval) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  SweepProgress p;
  p.total = shard_size(sweep.run_count(), shard);

  // Workers take the shard's runs in order; finished rows wait in a ring until they are next.
  const auto window = static_cast<long>(std::max(64, 16 * jobs));
  std::vector<std::optional<SweepRow>> ring(static_cast<std::size_t>(window));
  std::mutex mutex;
  std::condition_variable changed;
  long next_task = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      long task;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return failure || next_task >= p.total || next_task < p.done + window; });
        if (failure || next_task >= p.total) return;
        task = next_task++;
      }
      try {
        SweepRow row = run_sweep_row(sweep, shard.index + task * shard.count);
        const std::lock_guard lock(mutex);
        ring[static_cast<std::size_t>(task % window)] = std::move(row);
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
      }
      changed.notify_all();
    }
  };
  std::vector<std::jthread> pool;
  for (int i = 0; i < jobs; ++i) pool.emplace_back(worker);

  auto last_report = start;
  std::unique_lock lock(mutex);
  while (p.done < p.total) {
    auto& slot = ring[static_cast<std::size_t>(p.done % window)];
    changed.wait_for(lock, std::chrono::duration<double>(interval), [&] { return failure || slot.has_value(); });
    if (failure) break;
    while (p.done < p.total && ring[static_cast<std::size_t>(p.done % window)]) {
      auto& ready = ring[static_cast<std::size_t>(p.done % window)];
      const SweepRow row = std::move(*ready);
      ready.reset();
      ++p.done;
      p.simulated += row.simulated;
      lock.unlock();
      changed.notify_all();
      write(row.row);
      lock.lock();
    }
    const auto now = Clock::now();
    if (now - last_report >= std::chrono::duration<double>(interval)) {
      p.elapsed = std::chrono::duration<double>(now - start).count();
      lock.unlock();
      progress(p);
      lock.lock();
      last_report = now;
    }
  }
  const std::exception_ptr error = failure;
  lock.unlock();
  changed.notify_all();
  pool.clear();  // joins
  if (error) std::rethrow_exception(error);
  p.elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  progress(p);
  return p;
}

}  // namespace psplab
