#include "tools/bench_ws/bench_options.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "server/io/json_input.hpp"

namespace psplab {
namespace {

/// The options of a command line.
BenchOptions parse(const std::vector<std::string>& args) { return parse_bench_options(args); }

/// The message of the InputError that parsing `args` throws, or "" when it parses.
std::string refusal(const std::vector<std::string>& args) {
  try {
    parse_bench_options(args);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

TEST(BenchOptions, DefaultsDependOnTheMode) {
  const BenchOptions ws = parse({});
  EXPECT_EQ(ws.mode, "ws");
  EXPECT_EQ(ws.clients, 100);
  EXPECT_EQ(ws.port, "8080");
  EXPECT_EQ(ws.format, "binary");
  const BenchOptions state = parse({"--mode", "state"});
  EXPECT_EQ(state.clients, 32);
}

TEST(BenchOptions, ReadsEveryOption) {
  const BenchOptions b = parse({"--port", "9001", "--clients", "7", "--rate", "30.5", "--duration", "2", "--warmup",
                                "0", "--format", "json", "--server-pid", "42"});
  EXPECT_EQ(b.port, "9001");
  EXPECT_EQ(b.clients, 7);
  EXPECT_DOUBLE_EQ(b.rate, 30.5);
  EXPECT_DOUBLE_EQ(b.duration, 2.0);
  EXPECT_DOUBLE_EQ(b.warmup, 0.0);
  EXPECT_EQ(b.format, "json");
  EXPECT_EQ(b.server_pid, 42);
}

TEST(BenchOptions, SessionsGiveOneClientEachUnlessTold) {
  const BenchOptions b = parse({"--sessions", "30", "--token", "teacher"});
  EXPECT_EQ(b.sessions, 30);
  EXPECT_EQ(b.clients, 31) << "the main session and each student's";
  EXPECT_EQ(b.token, "teacher");
  EXPECT_EQ(parse({"--sessions", "3", "--clients", "12"}).clients, 12);
  EXPECT_EQ(parse({}).sessions, 0);
  EXPECT_EQ(refusal({"--sessions", "201"}), "--sessions: must be a whole number in [0, 200], got '201'");
  EXPECT_EQ(refusal({"--mode", "state", "--sessions", "2"}), "--sessions: needs --mode ws");
}

TEST(BenchOptions, RefusalsNameTheOptionAndTheLimit) {
  EXPECT_EQ(refusal({"--mode", "udp"}), "--mode: must be ws or state, got 'udp'");
  EXPECT_EQ(refusal({"--clients", "0"}), "--clients: must be a whole number in [1, 10000], got '0'");
  EXPECT_EQ(refusal({"--clients", "2.5"}), "--clients: must be a whole number in [1, 10000], got '2.5'");
  EXPECT_EQ(refusal({"--rate", "fast"}), "--rate: must be a number in [1, 250], got 'fast'");
  EXPECT_EQ(refusal({"--format", "xml"}), "--format: must be binary or json, got 'xml'");
  EXPECT_EQ(refusal({"extra"}), "extra: unexpected argument");
  EXPECT_EQ(refusal({"--speed", "1"}), "--speed: unknown option");
}

}  // namespace
}  // namespace psplab
