#include "server/cli/dispatch.hpp"

#include <algorithm>
#include <string>

#include "server/cli/exit_code.hpp"
#include "server/cli/inspect.hpp"
#include "server/cli/report.hpp"
#include "server/cli/run.hpp"
#include "server/cli/serve.hpp"
#include "server/cli/sweep.hpp"
#include "server/cli/sweep_merge.hpp"
#include "server/io/json_input.hpp"
#include "tools/bench_ws/bench_ws.hpp"

namespace psplab {
namespace {

constexpr const char* kUsage =
    "usage: psplab <command> [options]\n"
    "  fk --d D1,D2,D3                          forward kinematics of actuator positions [m]\n"
    "  ik --tool X,Y,Z [--from D1,D2,D3]        tool-space inverse kinematics (Newton from --from, default home)\n"
    "  dynamics --d D --dd V --tau T [--payload KG]  M, bias, friction, accelerations, energy\n"
    "  run SCENARIO.json [--out DIR] [--preset NAME] [--save NAME [--data DIR]]\n"
    "                                           headless closed-loop run: samples.csv and summary.json\n"
    "                                           (and each of its ghosts' in DIR/ghost-K, summaries under \"ghosts\");\n"
    "                                           --preset: the controller's preset (dgfnc: default, paper);\n"
    "                                           --save: the run and its learned rules into the library of\n"
    "                                           the store in --data DIR (default ./psplab-data)\n"
    "  sweep SWEEP.json --out DIR [--jobs N] [--shard I/N | --shards N]\n"
    "                                           a grid or random sweep over scenario fields, one JSON row per run\n"
    "  sweep SWEEP.json --scenario K            the scenario of run K (to rerun it with `psplab run`)\n"
    "  sweep-merge DIR... [--out FILE] [--rank METRIC [--descending] [--top N]]\n"
    "                                           join a sweep's shards in run order, or rank its runs\n"
    "  report [--out docs/results] [--quick]    run the experiments, write the Markdown report with figures\n"
    "  params                                   every controller parameter (unit, range, default, meaning),\n"
    "                                           the robot defaults and the trajectory kinds\n"
    "  bench-ws [--mode ws|state] [--port P] [--clients N] [--rate HZ] [--duration S] [--server-pid PID]\n"
    "                                           load a running `psplab serve`: frames, latency, jitter, CPU;\n"
    "                                           --sessions N [--token T]: N student sessions too, clients\n"
    "                                           spread over them, each session's loop in the report\n"
    "common option: --robot FILE.json          robot parameter overrides (RobotParams names, SI units)\n";

/// The lines of `usage` (a list of "  name …" entries with indented continuation lines) that describe
/// `command`, as its own usage text; empty when the list has no such command.
std::string command_usage(const std::string& usage, const std::string& command) {
  std::string text;
  bool in_entry = false;
  std::size_t start = 0;
  while (start < usage.size()) {
    const std::size_t end = std::min(usage.find('\n', start), usage.size());
    const std::string line = usage.substr(start, end - start);
    start = end + 1;
    const bool head = line.size() > 2 && line.compare(0, 2, "  ") == 0 && line[2] != ' ';
    if (head)
      in_entry = line.compare(2, command.size() + 1, command + " ") == 0 || line.substr(2) == command;
    else if (line.compare(0, 4, "    ") != 0)
      in_entry = false;
    if (in_entry) text += line + "\n";
  }
  if (text.empty()) return text;
  const bool robot_option = command == "fk" || command == "ik" || command == "dynamics";
  return "usage: psplab\n" + text +
         (robot_option ? "common option: --robot FILE.json          robot parameter overrides\n" : "");
}

}  // namespace

int run_cli(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    (args.empty() ? err : out) << kUsage << kServeUsage;
    return args.empty() ? exit_code::input : 0;
  }
  const std::string& command = args[0];
  const auto rest = args.subspan(1);
  const bool help =
      std::any_of(rest.begin(), rest.end(), [](const std::string& a) { return a == "--help" || a == "-h"; });
  if (help) {
    const std::string usage = command_usage(std::string(kUsage) + kServeUsage, command);
    if (!usage.empty()) {
      out << usage;
      return 0;
    }
  }
  try {
    if (command == "fk") return cmd_fk(rest, out);
    if (command == "ik") return cmd_ik(rest, out, err);
    if (command == "dynamics") return cmd_dynamics(rest, out);
    if (command == "run") return cmd_run(rest, out);
    if (command == "params") return cmd_params(rest, out);
    if (command == "bench-ws") return cmd_bench_ws(rest, out, err);
    if (command == "sweep") return cmd_sweep(rest, out, err);
    if (command == "sweep-merge") return cmd_sweep_merge(rest, out, err);
    if (command == "report") return cmd_report(rest, out, err);
    if (command == "serve") return cmd_serve(rest, out, err);
    err << "psplab: unknown command '" << command << "'\n" << kUsage << kServeUsage;
    return exit_code::input;
  } catch (const InputError& e) {
    err << "psplab " << command << ": " << e.what() << "\n";
    return exit_code::input;
  } catch (const std::exception& e) {  // a failure no input check foresaw: report, never abort
    err << "psplab " << command << ": internal error: " << e.what() << "\n";
    return exit_code::internal;
  }
}

}  // namespace psplab
