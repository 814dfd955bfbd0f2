#include "server/cli/report.hpp"

#include <nlohmann/json.hpp>
#include <thread>

#include "server/cli/exit_code.hpp"
#include "server/io/cli_options.hpp"
#include "server/io/json_input.hpp"
#include "server/report/report.hpp"

namespace psplab {

int cmd_report(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  const CliOptions opts(args, {"out", "assets", "jobs"}, {"quick"});
  if (!opts.positional().empty()) throw InputError(opts.positional()[0], "report takes no positional arguments");
  ReportOptions o;
  o.quick = opts.flag("quick");
  if (const auto dir = opts.get("out")) o.out = *dir;
  if (const auto dir = opts.get("assets")) o.assets = *dir;
  o.jobs = static_cast<int>(opts.integer("jobs", std::max(1U, std::thread::hardware_concurrency()), 1, 1024));
  // The command as the report names it: what reproduces it (the thread count changes no number).
  o.command = "psplab report";
  if (o.quick) o.command += " --quick";
  if (opts.get("out")) o.command += " --out " + *opts.get("out");
  if (opts.get("assets")) o.command += " --assets " + *opts.get("assets");

  const ReportOutcome r = write_report(o, err);
  const nlohmann::json j = {
      {"out", o.out.string()}, {"figures", r.figures}, {"tables", r.tables}, {"missing", r.missing}};
  out << j.dump(2) << "\n";
  if (!r.missing.empty()) {
    err << "psplab report: missing:";
    for (const std::string& m : r.missing) err << " [" << m << "]";
    err << "\n";
    return exit_code::internal;
  }
  return 0;
}

}  // namespace psplab
