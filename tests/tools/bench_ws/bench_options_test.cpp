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
  EXPECT_EQ(parse({"--sessions", "200"}).clients, 201);
  EXPECT_EQ(refusal({"--sessions", "1001"}), "--sessions: must be a whole number in [0, 1000], got '1001'");
  EXPECT_EQ(refusal({"--mode", "state", "--sessions", "2"}), "--sessions: needs --mode ws");
}

TEST(BenchOptions, BindFromGivesEachClientAnAddressOfTheBlock) {
  EXPECT_FALSE(parse({}).bind_from);
  const BenchOptions b = parse({"--bind-from", "127.0.3.9/16", "--clients", "300"});
  ASSERT_TRUE(b.bind_from);
  EXPECT_EQ(b.bind_from->first, 0x7f000000u) << "host bits are dropped";
  EXPECT_EQ(b.bind_from->size, 65536u);
  EXPECT_EQ(parse_address_block("10.1.2.3/30", "--x").size, 4u);
  EXPECT_EQ(refusal({"--bind-from", "127.0.0.0/30", "--clients", "4"}),
            "--bind-from: holds 3 client addresses, fewer than --clients 4");
  for (const char* bad : {"127.0.0.1", "127.0.0.0/31", "127.0.0.0/7", "::1/64", "127.0.0.0/x", "127.0.0.0/016"})
    EXPECT_EQ(refusal({"--bind-from", bad}), std::string("--bind-from: must be an IPv4 block A.B.C.D/N with N in "
                                                         "[8, 30], got '") +
                                                 bad + "'");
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
