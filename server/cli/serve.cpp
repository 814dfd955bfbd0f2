#include "server/cli/serve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <sstream>

#include "server/batch/scenario_run.hpp"
#include "server/classroom/classroom.hpp"
#include "server/classroom/demo_library.hpp"
#include "server/classroom/library.hpp"
#include "server/classroom/session_keeper.hpp"
#include "server/cli/exit_code.hpp"
#include "server/cli/serve_links.hpp"
#include "server/cli/stored_class.hpp"
#include "server/io/cli_options.hpp"
#include "server/io/json_input.hpp"
#include "server/live/history_recorder.hpp"
#include "server/live/live_session.hpp"
#include "server/live/loop_clock.hpp"
#include "server/live/loop_group.hpp"
#include "server/live/robot_budget.hpp"
#include "server/live/scenario_start.hpp"
#include "server/net/class_routes.hpp"
#include "server/net/http_server.hpp"
#include "server/net/library_routes.hpp"
#include "server/net/session_endpoint.hpp"
#include "server/net/session_routes.hpp"
#include "server/net/site.hpp"
#include "server/net/stream_router.hpp"
#include "server/store/store_writer.hpp"

namespace psplab {
namespace {

using nlohmann::json;

const char* const kDefaultHost = "127.0.0.1";
constexpr int kDefaultPort = 8080;
constexpr double kMinAutoReset = 0.1;  // [s] --auto-reset range
constexpr double kMaxAutoReset = 3600;
constexpr std::size_t kHeavyRequests = 8;  // expensive requests waiting or running at once (then 503 busy)

/// The session `psplab serve` starts without --scenario: the paper's circle, DGFNC from rest,
/// the trajectory's default ramp-in.
json default_scenario() {
  return {{"name", "serve-default"},
          {"duration", 3600},
          {"trajectory", {{"kind", "circle"}, {"centre", {0, 0, 0.40}}, {"radius", 0.03}, {"period", 4.0}}},
          {"controller", {{"kind", "dgfnc"}}}};
}

/// The comma-separated values of `--name`, none when absent.
std::vector<std::string> list_option(const CliOptions& opts, const std::string& name) {
  std::vector<std::string> values;
  std::string text = opts.get(name).value_or("");
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    if (end > start) values.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return values;
}

/// Whether the value-less switch `flag` (`--paused`) is among args, and takes it out of them: serve
/// removes its switches before CliOptions parses the `--name value` rest.
bool take_flag(std::vector<std::string>& args, const std::string& flag) {
  const auto it = std::find(args.begin(), args.end(), flag);
  if (it == args.end()) return false;
  args.erase(it);
  return true;
}

/// Every value of the repeatable `--name V` (and comma lists in each), taken out of args.
std::vector<std::string> take_repeated(std::vector<std::string>& args, const std::string& name) {
  std::vector<std::string> values;
  for (auto it = args.begin(); it != args.end();) {
    if (*it != name) {
      ++it;
      continue;
    }
    if (it + 1 == args.end()) throw InputError(name, "needs a value");
    for (std::size_t start = 0; start <= (it + 1)->size();) {
      const std::size_t end = std::min((it + 1)->find(',', start), (it + 1)->size());
      if (end > start) values.push_back((it + 1)->substr(start, end - start));
      start = end + 1;
    }
    it = args.erase(it, it + 2);
  }
  return values;
}

/// One line on stderr per start, stop, client, change and refusal, from any thread.
class ServerLog {
 public:
  explicit ServerLog(std::ostream& err) : err_(err) {}
  void operator()(const std::string& line) {
    const auto now = std::chrono::system_clock::now();
    const std::time_t t = std::chrono::system_clock::to_time_t(now);
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
    std::tm tm{};
    localtime_r(&t, &tm);
    const std::lock_guard lock(mutex_);
    err_ << std::put_time(&tm, "%H:%M:%S") << '.' << std::setw(3) << std::setfill('0') << ms << std::setfill(' ')
         << " psplab serve: " << line << std::endl;
  }

 private:
  std::ostream& err_;
  std::mutex mutex_;
};

/// The simulation thread's sleep-then-spin window [µs]: measured in docs/load.md ("On time").
constexpr std::int64_t kDefaultSpinUs = 100;

/// --loop-cpu: "auto" (the last allowed CPU when there are two or more, else none), "none", or a CPU.
int loop_cpu(const std::string& text) {
  const std::vector<int> cpus = live::allowed_cpus();
  if (text == "none") return -1;
  if (text == "auto") return cpus.size() >= 2 ? cpus.back() : -1;
  const auto cpu = static_cast<int>(parse_integer_argument(text, "--loop-cpu", 0, 1023));
  if (std::find(cpus.begin(), cpus.end(), cpu) == cpus.end())
    throw InputError("--loop-cpu", "CPU " + text + " is not one this process may run on (auto, none or one of " +
                                       std::to_string(cpus.front()) + "…" + std::to_string(cpus.back()) + ")");
  return cpu;
}

/// Events worth a log line (the frequent controller events are left to the stream).
bool logged(live::EventKind kind) {
  return kind != live::EventKind::rule_added && kind != live::EventKind::rule_pruned &&
         kind != live::EventKind::hard_stop;
}

}  // namespace

const char* const kServeUsage =
    "  serve [--host 127.0.0.1] [--port 8080] [--token T | --open-writes] [--scenario FILE] [--web DIR]\n"
    "        [--demos DIR] [--loop-timing measured|modelled] [--paused] [--speed F] [--auto-reset S]\n"
    "        [--rate-limit N] [--max-clients N] [--max-clients-per-address N] [--header-timeout S]\n"
    "        [--max-body BYTES] [--threads N] [--ws-idle-timeout S] [--spin-us N] [--loop-cpu auto|none|K]\n"
    "        [--no-mlock] [--data DIR] [--checkpoint-interval S] [--max-sessions N]\n"
    "        [--allow-host NAME,…|*] [--allow-origin ORIGIN,…|*] [--public-url URL] [--trusted-proxy CIDR]…\n"
    "                                           live simulation behind HTTP + WebSocket (docs/protocol.md);\n"
    "                                           --port 0 picks a free port; prints the link with the token\n"
    "                                           (generated unless --token; --open-writes: writes need none);\n"
    "                                           --public-url: the address people open (its host and origin\n"
    "                                           allowed, every printed link on it); --trusted-proxy CIDR\n"
    "                                           (repeatable): the client of its connections is the one\n"
    "                                           X-Forwarded-For / Forwarded names;\n"
    "                                           --demos: scenario files with a title (default assets/scenarios);\n"
    "                                           --auto-reset S in [0.1, 3600]: reset S s after the robot faults;\n"
    "                                           --allow-host: more names the server answers to (Host header);\n"
    "                                           --allow-origin: other pages that may write (e.g. http://lab:8000);\n"
    "                                           --max-clients N (default 256), --max-clients-per-address N\n"
    "                                           (default 4 × (--max-sessions + 1) + 64, at least 128):\n"
    "                                           open connections; at a limit the oldest idle one is closed for a\n"
    "                                           new one, 503 when none is idle; --header-timeout S in [1, 3600]\n"
    "                                           (default 10): a request header must arrive within S s;\n"
    "                                           --spin-us N in [0, 900] (default 100): the simulation thread\n"
    "                                           polls the clock the last N µs before a deadline, at most a\n"
    "                                           quarter of the period (CPU: N/1000 of a core at 1 kHz);\n"
    "                                           --loop-cpu (default auto: the last CPU\n"
    "                                           when there are two or more) pins it there and the other\n"
    "                                           threads off it; --no-mlock: do not lock memory (mlockall);\n"
    "                                           --data DIR (default ./psplab-data): the SQLite store that a\n"
    "                                           restart restores every session from; --checkpoint-interval S\n"
    "                                           in [0.1, 60] (default 1): simulated s between checkpoints;\n"
    "                                           --max-sessions N in [0, 5000] (default: 100 per core, within a\n"
    "                                           half of the memory at 16 MiB each and --max-robots):\n"
    "                                           student sessions; --threads N in [1, 64] (default: the cores):\n"
    "                                           I/O threads\n";

int cmd_serve(std::span<const std::string> argv, std::ostream& out, std::ostream& err) {
  std::vector<std::string> args(argv.begin(), argv.end());
  const bool open_writes = take_flag(args, "--open-writes");
  const bool paused = take_flag(args, "--paused");
  const bool no_mlock = take_flag(args, "--no-mlock");
  const std::vector<std::string> proxy_cidrs = take_repeated(args, "--trusted-proxy");
  const net::ProxyTrust proxies(proxy_cidrs);
  const CliOptions opts(args, {"host",
                               "port",
                               "token",
                               "scenario",
                               "web",
                               "demos",
                               "loop-timing",
                               "speed",
                               "auto-reset",
                               "rate-limit",
                               "max-clients",
                               "max-clients-per-address",
                               "header-timeout",
                               "max-body",
                               "threads",
                               "ws-idle-timeout",
                               "allow-host",
                               "allow-origin",
                               "spin-us",
                               "loop-cpu",
                               "max-sessions",
                               "max-branches-per-student",
                               "max-robots",
                               "data",
                               "checkpoint-interval",
                               "public-url"});
  if (!opts.positional().empty()) throw InputError(opts.positional()[0], "serve takes no positional arguments");
  const std::string host = opts.get("host").value_or(kDefaultHost);
  const auto port = static_cast<unsigned short>(opts.integer("port", kDefaultPort, 0, 65535));
  const std::optional<std::string> token = opts.get("token");
  if (token && open_writes) throw InputError("--open-writes", "cannot be combined with --token");
  if (token && (token->size() < 8 || token->find_first_of(" \t\r\n") != std::string::npos))
    throw InputError("--token", "must be at least 8 characters without spaces");

  ServerLog log(err);
  auto log_line = [&log](const std::string& line) { log(line); };
  live::LiveConfig config;
  if (const auto file = opts.get("scenario")) {
    config.scenario = read_json_file(*file, "--scenario");
    config.base_dir = std::filesystem::path(*file).parent_path();
  } else {
    config.scenario = default_scenario();
  }
  config.loop_timing = read_enum<LoopTiming>(json(opts.get("loop-timing").value_or("measured")), "--loop-timing",
                                             {{"measured", LoopTiming::measured}, {"modelled", LoopTiming::modelled}});
  if (const auto speed = opts.get("speed"); speed && *speed == "max")
    config.speed = live::kUnlimitedSpeed;
  else
    config.speed = opts.number("speed", 1.0, live::kMinSpeed, live::kMaxSpeed);
  config.start_paused = paused;
  config.log = log_line;
  config.auto_reset = opts.number("auto-reset", 0, kMinAutoReset, kMaxAutoReset);
  config.spin_ns = 1000 * opts.integer("spin-us", kDefaultSpinUs, 0, 900);
  config.loop_cpu = loop_cpu(opts.get("loop-cpu").value_or("auto"));

  // What the simulation thread steps in real time: a robot's period measured now, on this machine
  const Scenario start_scenario = live::parse_live_scenario(config.scenario, {config.base_dir, config.loop_timing});
  const double step_cost = live::measure_step_cost(make_simulation(start_scenario));
  const double period = start_scenario.simulation.control_period;
  const auto max_robots = static_cast<std::size_t>(opts.integer(
      "max-robots", static_cast<std::int64_t>(std::min<std::size_t>(live::robots_within(period, step_cost), 10'000)), 1,
      10'000));
  log("a robot's control period costs " + json(std::round(step_cost * 1e8) / 100).dump() + " µs here: at most " +
      std::to_string(max_robots) + " robots (--max-robots" +
      (opts.get("max-robots") ? "" : ", the default: half of each " + json(period * 1e3).dump() + " ms period") + ")");
  // Students the machine holds: by its cores, its memory and the robots (docs/load.md, "A class").
  const unsigned cores = static_cast<unsigned>(live::allowed_cpus().size());
  const std::uint64_t memory = live::usable_memory_bytes();
  const auto max_sessions = static_cast<std::size_t>(opts.integer(
      "max-sessions", static_cast<std::int64_t>(live::sessions_within(cores, memory, max_robots)), 0, 5000));
  log("at most " + std::to_string(max_sessions) + " student sessions (--max-sessions" +
      (opts.get("max-sessions")
           ? ")"
           : ", the default: " + std::to_string(live::kSessionsPerCore) + " per core of " + std::to_string(cores) +
                 ", within half of " + std::to_string(memory >> 20) + " MiB and the robots)"));
  net::ServerLimits limits;
  // A class behind one NAT or proxy address: every student's sockets, the teacher's and some viewers.
  limits.max_clients_per_address =
      std::max(limits.max_clients_per_address, net::kMaxStudentSockets * (max_sessions + 1) + 64);
  limits.max_clients = std::max(limits.max_clients, limits.max_clients_per_address);
  limits.max_clients =
      static_cast<std::size_t>(opts.integer("max-clients", static_cast<std::int64_t>(limits.max_clients), 1, 10000));
  limits.max_clients_per_address = static_cast<std::size_t>(
      opts.integer("max-clients-per-address", static_cast<std::int64_t>(limits.max_clients_per_address), 1, 10000));
  limits.header_timeout = std::chrono::seconds(opts.integer("header-timeout", limits.header_timeout.count(), 1, 3600));
  limits.max_body =
      static_cast<std::size_t>(opts.integer("max-body", static_cast<std::int64_t>(limits.max_body), 64, 64 << 20));
  limits.idle_timeout = std::chrono::seconds(opts.integer("ws-idle-timeout", 30, 2, 3600));
  const double rate = opts.number("rate-limit", 50, 0, 1e6);  // commands/s per client; 0 = no limit
  // I/O threads: one per core by default (the simulation thread has its own, pinned to the last)
  const int threads = static_cast<int>(opts.integer("threads", std::max(1u, cores), 1, 64));

  const classroom::AccessPolicy access(token, open_writes);
  const std::optional<PublicUrl> public_url =
      opts.get("public-url") ? std::optional(parse_public_url(*opts.get("public-url"))) : std::nullopt;
  std::vector<std::string> allow_hosts = list_option(opts, "allow-host");
  std::vector<std::string> allow_origins = list_option(opts, "allow-origin");
  if (public_url) {
    allow_hosts.push_back(public_url->host);
    allow_origins.push_back(public_url->origin);
  }
  const net::OriginPolicy origins({host, allow_hosts, allow_origins});
  const double checkpoint_interval = opts.number("checkpoint-interval", 1.0, 0.1, 60);
  const auto max_branches = static_cast<std::size_t>(opts.integer("max-branches-per-student", 3, 0, 50));

  // The store first: a file that cannot be opened or read back stops the start, naming it.
  std::unique_ptr<store::Store> store;
  try {
    store = std::make_unique<store::Store>(opts.get("data").value_or("psplab-data"));
  } catch (const store::StoreError& e) {
    throw InputError("--data", e.what());
  }
  StoredClass stored = read_stored_class(*store, start_scenario.robot);
  store::StoreWriter writer(*store, log_line);

  // One simulation thread steps the main session and every student's, on one set of deadlines.
  live::LoopGroup loops({config.realtime_priority, config.spin_ns, config.loop_cpu, 1 + max_sessions});
  log(loops.setup_message());
  config.group = &loops;
  std::unique_ptr<live::LiveSession> main_session;
  if (stored.main) {
    live::LiveConfig restored = config;
    restored.start_paused = stored.main->start.paused;
    restored.speed = stored.main->start.speed;
    main_session = std::make_unique<live::LiveSession>(restored, std::move(stored.main->start.start));
  } else {
    main_session = std::make_unique<live::LiveSession>(config);
  }
  live::LiveSession& session = *main_session;
  net::NetMetrics metrics;
  net::RateLimiter limiter(rate, std::max(1.0, 2 * rate));
  const std::filesystem::path demos_dir = opts.get("demos")
                                              ? std::filesystem::path(*opts.get("demos"))
                                              : classroom::default_demos_dir("/proc/self/exe", PSPLAB_SOURCE_DIR);
  if (opts.get("demos") && !std::filesystem::is_directory(demos_dir))
    throw InputError("--demos", "'" + demos_dir.string() + "' is not a folder");
  const classroom::DemoLibrary demos(
      demos_dir, [&session](const json& scenario) { session.prepare_scenario(scenario); },
      [&log](const std::filesystem::path& file, const std::string& reason) {
        log("demo " + file.string() + " left out: " + reason);
      });
  // One thread records the history of every session (the main one, each student's) off their loops.
  live::HistoryRecorder recorder(log_line);
  const live::HistoryRecorder::Registration main_history =
      recorder.add(std::string(classroom::kMainSessionId), session);
  // A student session (docs/load.md, "Memory"): on the same thread, 4 s of samples of its robot and
  // 2 s of each ghost's (the recorder and the worker read them every 100 ms: 0.4 and 0.2 s at the
  // fastest real-time speed), the last 4096 events, no auto reset.
  live::LiveConfig student = config;
  student.sample_capacity = 1u << 12;
  student.ghost_sample_capacity = 1u << 11;
  student.event_log_capacity = 1u << 12;
  student.auto_reset = 0;
  std::unique_ptr<classroom::SessionKeeper> keeper;  // from when the class is restored; stopped before the class
  classroom::Classroom room({session, main_history.history(), recorder, student, access, max_sessions, max_branches,
                             max_robots, stored.class_code.value_or(classroom::generate_class_code()), log_line,
                             [&keeper](const std::string& id) {
                               if (keeper) keeper->forget(id);
                             }});
  const struct StopKeeper {
    std::unique_ptr<classroom::SessionKeeper>& keeper;
    ~StopKeeper() { keeper.reset(); }
  } stop_keeper{keeper};
  classroom::Library library({writer, room, start_scenario.robot, log_line});
  room.set_saved_sessions([&library](std::int64_t id) { return library.restore(id); });

  // The REST API: one router for the sessions' routes, the class's and the library's.
  net::Router router(room, limiter);
  const net::SessionRoutesContext session_routes{room,   recorder, metrics, std::chrono::steady_clock::now(),
                                                 &demos, &writer};
  net::add_session_routes(router, session_routes);
  net::add_class_routes(router, room);
  net::add_library_routes(router, library);
  const std::filesystem::path web = opts.get("web") ? std::filesystem::path(*opts.get("web"))
                                                    : net::default_web_dir("/proc/self/exe", PSPLAB_SOURCE_DIR);
  net::Site site(router, net::StaticFiles(web), origins, log_line);
  // Each session's socket hub; its commands come back through the site.
  const net::EndpointContext endpoints{room, access, origins, site, metrics, log_line};
  const auto main_endpoint =
      std::make_shared<net::SessionEndpoint>(endpoints, std::string(classroom::kMainSessionId), session);
  room.set_attach(net::attach_endpoints(endpoints), main_endpoint);
  net::StreamRouter streams(room);
  for (StoredSession& s : stored.students) {
    live::LiveConfig restored = student;
    restored.start_paused = s.start.paused;
    restored.speed = s.start.speed;
    room.restore({s.record.id, s.record.name, s.record.token_hash, static_cast<std::uint64_t>(s.record.serial),
                  restored, std::make_shared<live::ScenarioStart>(std::move(s.start.start))});
  }
  room.restore_lock(stored.gains_locked);
  if (stored.challenge) room.challenge().restore(*stored.challenge);
  keeper =
      std::make_unique<classroom::SessionKeeper>(classroom::KeeperContext{room, writer, checkpoint_interval, log_line});
  room.set_persist([&keeper](const classroom::Member& member, classroom::Kept then) {
    if (keeper) return keeper->keep_now(member, std::move(then));
    then(std::nullopt);  // stopping: the final checkpoint keeps it
  });
  log("store " + store->file().string() + " (schema " + std::to_string(store->schema_version()) + "): " +
      (stored.main ? "restored the main session at step " + std::to_string(stored.main->record.step) + " and " +
                         std::to_string(stored.students.size()) + " student sessions"
                   : std::string("a new class")) +
      "; a checkpoint every " + json(checkpoint_interval).dump() + " s of simulated time");
  session.set_event_handler([&endpoint = *main_endpoint, &log](const live::Event& e) {
    endpoint.publish(e);
    if (logged(e.kind))
      log("event " + std::to_string(e.seq) + " at step " + std::to_string(e.step) + ": " + e.description);
  });

  std::unique_ptr<net::HttpServer> server;
  try {
    server = std::make_unique<net::HttpServer>(host, port,
                                               net::ServerServices{site, streams, metrics, limits, log_line, proxies});
  } catch (const std::runtime_error& e) {
    throw InputError("--host/--port", e.what());
  }
  if (!no_mlock) log(live::lock_memory());
  session.start();
  if (config.loop_cpu >= 0) live::pin_thread(live::cpus_except(config.loop_cpu));  // the io threads inherit it
  recorder.start();                         // after the pinning: off the loop's CPU too
  net::HeavyWork heavy(1, kHeavyRequests);  // history, library uploads and files: off the I/O threads
  router.set_heavy_work(&heavy);
  const std::string origin = public_url ? public_url->origin : listen_origin(host, server->port());
  for (const std::string& line : start_links(origin, access.token(), room.class_code())) out << line << std::endl;
  std::string writes = access.writes_open() ? "open to every client (--open-writes)" : "need the bearer token";
  log("started on " + host + ":" + std::to_string(server->port()) + ", session " + session.id() + ", writes " + writes +
      ", web " + web.string() + ", " + std::to_string(demos.demos().size()) + " demos from " + demos_dir.string() +
      ", loop timing " + opts.get("loop-timing").value_or("measured") + (paused ? ", paused" : "") +
      (config.auto_reset > 0 ? ", auto reset " + json(config.auto_reset).dump() + " s after a fault" : ""));
  std::string names;
  for (const std::string& n : origins.host_names()) names += (names.empty() ? "" : ", ") + n;
  log("answers to the host names " + names +
      (opts.get("allow-host") ? " (and --allow-host " + *opts.get("allow-host") + ")" : ""));
  if (open_writes) log("warning: --open-writes: anyone who reaches " + host + " can change the simulation");
  if (public_url) log("public URL " + public_url->origin + "/ (its host and origin allowed)");
  std::string cidrs;
  for (const std::string& c : proxy_cidrs) cidrs += (cidrs.empty() ? "" : ", ") + c;
  if (proxies.any()) log("trusted proxies " + cidrs + ": their X-Forwarded-For / Forwarded name the client");

  server->run(threads,
              [&log](int signal) { log("signal " + std::to_string(signal) + ": closing the sockets and stopping"); });
  const std::uint64_t failed_before = writer.failures(), written_before = keeper->written();
  const std::size_t started = keeper->checkpoint_all();
  const std::uint64_t written = keeper->written() - written_before;
  const bool final_failed = writer.failures() > failed_before || written < started;
  if (final_failed)
    log("final checkpoint failed: " + std::to_string(started - std::min<std::uint64_t>(written, started)) + " of " +
        std::to_string(started) + " sessions not written to " + store->file().string() +
        " (the store's last error is logged above); a restart comes back from the last checkpoint that was kept");
  else
    log("final checkpoint of " + std::to_string(written) + " sessions written to " + store->file().string());
  keeper.reset();
  session.stop();
  log("stopped after " + std::to_string(session.state().step) + " steps");
  return final_failed ? exit_code::not_kept : exit_code::ok;
}

}  // namespace psplab
