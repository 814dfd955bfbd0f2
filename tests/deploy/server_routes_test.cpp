// deploy/server/routes.yaml: the HTTPRoute and the Ingress alternative send the class's public
// name (class.yaml's --public-url) to its Service, with timeouts that keep a /ws socket open.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "server/cli/serve_links.hpp"
#include "tests/deploy/yaml_documents.hpp"

namespace psplab {
namespace {

using nlohmann::json;

class ServerRoutes : public ::testing::Test {
 protected:
  const json routes = load_yaml(kSource / "deploy" / "server" / "routes.yaml");
  const json klass = load_yaml(kSource / "deploy" / "server" / "class.yaml");
  const json& service = find_kind(klass, "Service");

  /// The host of class.yaml's --public-url.
  std::string public_host() const {
    const json& args = find_kind(klass, "StatefulSet")["spec"]["template"]["spec"]["containers"][0]["args"];
    const auto it = std::find(args.begin(), args.end(), "--public-url");
    return parse_public_url((it + 1)->get<std::string>()).host;
  }
};

TEST_F(ServerRoutes, TheHttpRouteSendsThePublicNameToTheServiceWithoutATimeout) {
  const json& route = find_kind(routes, "HTTPRoute");
  EXPECT_EQ(route["apiVersion"], "gateway.networking.k8s.io/v1");
  EXPECT_EQ(route["spec"]["hostnames"][0], public_host());
  const json& rule = route["spec"]["rules"][0];
  EXPECT_EQ(rule["backendRefs"][0]["name"], service["metadata"]["name"]);
  EXPECT_EQ(rule["backendRefs"][0]["port"], service["spec"]["ports"][0]["port"]);
  EXPECT_EQ(rule["timeouts"]["request"], "0s") << "a socket lives for the lesson";
}

TEST_F(ServerRoutes, TheIngressDoesTheSameWithTlsAndLongProxyTimeouts) {
  const json& ingress = find_kind(routes, "Ingress");
  EXPECT_EQ(ingress["spec"]["tls"][0]["hosts"][0], public_host());
  EXPECT_EQ(ingress["spec"]["rules"][0]["host"], public_host());
  const json& backend = ingress["spec"]["rules"][0]["http"]["paths"][0]["backend"]["service"];
  EXPECT_EQ(backend["name"], service["metadata"]["name"]);
  EXPECT_EQ(backend["port"]["name"], service["spec"]["ports"][0]["name"]);
  const json& annotations = ingress["metadata"]["annotations"];
  EXPECT_GE(std::stoi(annotations["nginx.ingress.kubernetes.io/proxy-read-timeout"].get<std::string>()), 3600);
}

}  // namespace
}  // namespace psplab
