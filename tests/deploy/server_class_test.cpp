// deploy/server/class.yaml: one class as a one-replica StatefulSet on the project's image, its store
// on a volumeClaimTemplate at --data /data, the token from the Secret, the public URL and the
// trusted pod range accepted by psplab serve's own parsers, probes on /healthz, whole CPUs and
// SYS_NICE for SCHED_FIFO; and the Service that selects it.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "server/cli/serve.hpp"
#include "server/cli/serve_links.hpp"
#include "server/net/proxy_trust.hpp"
#include "tests/deploy/yaml_documents.hpp"

namespace psplab {
namespace {

using nlohmann::json;

class ServerClass : public ::testing::Test {
 protected:
  const json docs = load_yaml(kSource / "deploy" / "server" / "class.yaml");
  const json& set = find_kind(docs, "StatefulSet");
  const json& pod = set["spec"]["template"]["spec"];
  const json& container = pod["containers"][0];
  const std::vector<std::string> args = container["args"].get<std::vector<std::string>>();

  /// The value after `flag` in args ("" when absent).
  std::string arg(const std::string& flag) const {
    const auto it = std::find(args.begin(), args.end(), flag);
    return it == args.end() || it + 1 == args.end() ? "" : *(it + 1);
  }
};

TEST_F(ServerClass, OneReplicaServesOnTheImageWithItsStoreOnAClaim) {
  EXPECT_EQ(set["apiVersion"], "apps/v1");
  EXPECT_EQ(set["spec"]["replicas"], 1) << "one process is one class";
  EXPECT_EQ(container["image"], "psplab:latest");
  ASSERT_FALSE(args.empty());
  EXPECT_EQ(args[0], "serve");
  EXPECT_EQ(arg("--data"), "/data");
  const std::string claim = set["spec"]["volumeClaimTemplates"][0]["metadata"]["name"];
  EXPECT_EQ(container["volumeMounts"][0]["name"], claim);
  EXPECT_EQ(container["volumeMounts"][0]["mountPath"], "/data");
  EXPECT_EQ(arg("--host"), "0.0.0.0");
  EXPECT_EQ(container["ports"][0]["containerPort"], std::stoi(arg("--port")));
}

TEST_F(ServerClass, EveryFlagIsOneServeKnowsAndTheValuesParse) {
  for (const std::string& a : args) {
    if (a.starts_with("--")) {
      EXPECT_NE(std::string(kServeUsage).find("[" + a), std::string::npos) << a;
    }
  }
  const PublicUrl url = parse_public_url(arg("--public-url"));
  EXPECT_TRUE(url.origin.starts_with("https://"));
  const net::ProxyTrust proxies({arg("--trusted-proxy")});
  EXPECT_TRUE(proxies.trusted("10.244.1.17")) << "a pod of the cluster's range";
  EXPECT_FALSE(proxies.trusted("203.0.113.5"));
}

TEST_F(ServerClass, TheTokenComesFromTheSecret) {
  EXPECT_EQ(arg("--token"), "$(PSPLAB_TOKEN)");
  const json& env = container["env"][0];
  EXPECT_EQ(env["name"], "PSPLAB_TOKEN");
  const json& secret = find_kind(docs, "Secret");
  EXPECT_EQ(env["valueFrom"]["secretKeyRef"]["name"], secret["metadata"]["name"]);
  EXPECT_TRUE(secret["stringData"].contains(env["valueFrom"]["secretKeyRef"]["key"].get<std::string>()));
}

TEST_F(ServerClass, ProbesResourcesAndRealTime) {
  for (const char* probe : {"readinessProbe", "livenessProbe"}) {
    EXPECT_EQ(container[probe]["httpGet"]["path"], "/healthz") << probe;
    EXPECT_EQ(container[probe]["httpGet"]["port"], container["ports"][0]["name"]) << probe;
  }
  const json& resources = container["resources"];
  EXPECT_EQ(resources["requests"]["cpu"], resources["limits"]["cpu"]) << "whole CPUs, Guaranteed";
  EXPECT_GE(std::stoi(resources["requests"]["cpu"].get<std::string>()), 2) << "the loop's CPU and the I/O thread's";
  const json& caps = container["securityContext"]["capabilities"]["add"];
  EXPECT_NE(std::find(caps.begin(), caps.end(), "SYS_NICE"), caps.end()) << "SCHED_FIFO (README)";
}

TEST_F(ServerClass, TheServiceSelectsThePod) {
  const json& service = find_kind(docs, "Service");
  EXPECT_EQ(set["spec"]["serviceName"], service["metadata"]["name"]);
  for (const auto& [key, value] : service["spec"]["selector"].items())
    EXPECT_EQ(set["spec"]["template"]["metadata"]["labels"][key], value) << key;
  EXPECT_EQ(service["spec"]["ports"][0]["targetPort"], container["ports"][0]["name"]);
}

}  // namespace
}  // namespace psplab
