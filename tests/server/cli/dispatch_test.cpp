// The CLI in-process (JSON shape, errors) and as a real process (exit codes).
#include "server/cli/dispatch.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace psplab {
namespace {

using nlohmann::json;

struct CliRun {
  int code;
  std::string out, err;
};

CliRun cli(std::initializer_list<std::string> args) {
  const std::vector<std::string> v(args);
  std::ostringstream out, err;
  const int code = run_cli(v, out, err);
  return {code, out.str(), err.str()};
}

TEST(Cli, EverySubcommandAnswersHelpWithItsOwnUsage) {
  for (const std::string command :
       {"fk", "ik", "dynamics", "run", "sweep", "sweep-merge", "report", "params", "bench-ws", "serve"}) {
    for (const std::string flag : {"--help", "-h"}) {
      const CliRun r = cli({command, flag});
      EXPECT_EQ(r.code, 0) << command << " " << flag << ": " << r.err;
      EXPECT_EQ(
          r.out.rfind("usage: psplab\n  " + command + " ", 0) == 0 || r.out == "usage: psplab\n  " + command + "\n",
          true)
          << command << ": " << r.out;
      EXPECT_EQ(r.out.find("\n  fk ") != std::string::npos, command == "fk") << command << " prints only its own entry";
    }
  }
  EXPECT_NE(cli({"serve", "--help"}).out.find("--auto-reset"), std::string::npos);
  EXPECT_NE(cli({"sweep", "--help"}).out.find("--scenario K"), std::string::npos) << "both sweep entries";
  EXPECT_NE(cli({"fk", "--help"}).out.find("--robot"), std::string::npos);
  EXPECT_EQ(cli({"run", "a.json", "--out", "x", "--help"}).code, 0) << "help wins wherever it stands";
  EXPECT_EQ(cli({"frobnicate", "--help"}).code, 2);
}

TEST(Cli, ForwardKinematicsPrintsThePose) {
  const CliRun r = cli({"fk", "--d", "0.25,0.25,0.25"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_NEAR(j["tool"][2].get<double>(), 0.40, 1e-12);
  EXPECT_NEAR(j["platform"]["tilt"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["platform"]["rotation"].size(), 3u);
  EXPECT_EQ(j["workspace"], "ok");
  EXPECT_NEAR(j["motor_angle"][0].get<double>(), 2 * 3.14159265358979 * 25, 1e-9);
}

TEST(Cli, InverseKinematicsSolvesAndReportsUnreachable) {
  const CliRun ok = cli({"ik", "--tool", "0.01,-0.02,0.40", "--from", "0.25,0.25,0.25"});
  ASSERT_EQ(ok.code, 0) << ok.err;
  const json j = json::parse(ok.out);
  const json back =
      json::parse(cli({"fk", "--d",
                       std::to_string(j["d"][0].get<double>()) + "," + std::to_string(j["d"][1].get<double>()) + "," +
                           std::to_string(j["d"][2].get<double>())})
                      .out);
  EXPECT_NEAR(back["tool"][0].get<double>(), 0.01, 1e-6);
  const CliRun far = cli({"ik", "--tool", "0,0,0.9"});
  EXPECT_EQ(far.code, 3);
  EXPECT_EQ(json::parse(far.out)["error"], "unreachable");
  EXPECT_NE(far.err.find("unreachable"), std::string::npos);
}

TEST(Cli, DynamicsReportsMassMatrixAndHoldTorque) {
  const CliRun r =
      cli({"dynamics", "--d", "0.25,0.25,0.25", "--dd", "0,0,0", "--tau", "0.0167,0.0167,0.0167", "--payload", "0.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_NEAR(j["mass_matrix"][0][0].get<double>(), 12.8, 0.1);
  EXPECT_NEAR(j["hold_torque"][1].get<double>(), 0.017, 0.0005);
  EXPECT_LT(std::abs(j["ddd"][2].get<double>()), 0.01);
  EXPECT_GT(j["energy"]["total"].get<double>(), 0.0);
  const json heavy = json::parse(cli({"dynamics", "--d", "0.25,0.25,0.25", "--payload", "1.5"}).out);
  EXPECT_GT(heavy["hold_torque"][0].get<double>(), j["hold_torque"][0].get<double>());
}

TEST(Cli, ParamsDescribeEveryControllerAndTheRobot) {
  const CliRun r = cli({"params"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* kind : {"dgfnc", "pid", "smc", "sofnn"}) EXPECT_TRUE(j["controllers"].contains(kind)) << kind;
  bool found_k1 = false;
  for (const json& spec : j["controllers"]["dgfnc"]) {
    EXPECT_FALSE(spec["meaning"].get<std::string>().empty());
    EXPECT_LE(spec["min"].get<double>(), spec["default"].get<double>());
    EXPECT_LE(spec["default"].get<double>(), spec["max"].get<double>());
    if (spec["name"] == "k1") found_k1 = spec["default"] == 40.0 && spec["unit"] == "1/s";
  }
  EXPECT_TRUE(found_k1);
  EXPECT_EQ(j["robot"]["screw_lead"], 0.01);
  EXPECT_EQ(j["trajectories"].size(), 5u);
}

TEST(Cli, BadInputGivesOneLineAndExitTwo) {
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"fk", "--d", "0.25,nan,0.2"},
                                             {"fk"},
                                             {"fk", "--d", "1,2"},
                                             {"fk", "--q", "1,2,3"},
                                             {"dynamics", "--d", "0.25,0.25,0.25", "--payload", "-1"},
                                             {"warp"},
                                             {"run", "/no/such.json"},
                                             {"run", std::string(PSPLAB_SOURCE_DIR) + "/assets/scenarios/push.json",
                                              "--out", "/proc/psplab-cannot-write"}}) {
    std::ostringstream out, err;
    EXPECT_EQ(run_cli(args, out, err), 2) << args[0];
    const std::string e = err.str();
    EXPECT_FALSE(e.empty());
    if (args[0] != "warp") {
      EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
    }
  }
}

TEST(Cli, TheBinaryExitsWithTheDocumentedCodes) {
  auto exit_code = [](const std::string& args) {
    const std::string cmd = std::string(PSPLAB_BINARY) + " " + args + " >/dev/null 2>&1";
    const int status = std::system(cmd.c_str());
    return WEXITSTATUS(status);
  };
  EXPECT_EQ(exit_code("fk --d 0.25,0.27,0.22"), 0);
  EXPECT_EQ(exit_code("fk --d 0.25"), 2);
  EXPECT_EQ(exit_code("ik --tool 0,0,0.9"), 3);
  EXPECT_EQ(exit_code(""), 2);
}

TEST(Cli, ServeChecksAutoResetAndDemosBeforeItListens) {
  CliRun r = cli({"serve", "--port", "0", "--auto-reset", "0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--auto-reset: must be a number in [0.1, 3600], got '0'"), std::string::npos) << r.err;
  r = cli({"serve", "--port", "0", "--auto-reset", "soon"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--auto-reset: must be a number in [0.1, 3600], got 'soon'"), std::string::npos) << r.err;
  r = cli({"serve", "--port", "0", "--demos", "/nonexistent/demos"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--demos: '/nonexistent/demos' is not a folder"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << "no URL: it never listened";
}

}  // namespace
}  // namespace psplab
