#include "server/net/origin_policy.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace psplab::net {
namespace {

/// A request as the transport hands it over.
HttpRequest request(const std::string& method, const std::string& host, const std::string& origin = "",
                    const std::string& content_type = "application/json") {
  HttpRequest r;
  r.method = method;
  r.path = "/api/v1/sim/pause";
  r.host = host;
  r.origin = origin;
  r.content_type = content_type;
  return r;
}

/// The error code of a refusal, "" when the request may go on.
std::string refusal(const OriginPolicy& p, const HttpRequest& r, bool upgrade = false) {
  const auto refused = p.check(r, upgrade);
  return refused ? nlohmann::json::parse(refused->body)["error"]["code"].get<std::string>() : "";
}

std::string header(const HttpResponse& r, const std::string& name) {
  for (const auto& [n, v] : r.headers)
    if (n == name) return v;
  return {};
}

const OriginPolicy kLoopback({"localhost", "127.0.0.1", "::1"}, {});

TEST(HostName, DropsThePortAndTheBracketsAndLowersTheCase) {
  EXPECT_EQ(host_name_of("Example.ORG:8080"), "example.org");
  EXPECT_EQ(host_name_of("localhost"), "localhost");
  EXPECT_EQ(host_name_of("[::1]:8080"), "::1");
  EXPECT_EQ(host_name_of("fe80::1"), "fe80::1");
}

TEST(OriginPolicy, AForeignHostIsRefusedForReadsAndWrites) {
  EXPECT_EQ(refusal(kLoopback, request("GET", "127.0.0.1:8080")), "");
  EXPECT_EQ(refusal(kLoopback, request("GET", "localhost:8080")), "");
  EXPECT_EQ(refusal(kLoopback, request("GET", "[::1]:8080")), "");
  EXPECT_EQ(refusal(kLoopback, request("GET", "127.0.0.2:8080")), "") << "all of 127/8 is loopback";
  EXPECT_EQ(refusal(kLoopback, request("GET", "evil.example:8080")), "forbidden_host");
  EXPECT_EQ(refusal(kLoopback, request("POST", "evil.example:8080")), "forbidden_host");
  EXPECT_EQ(refusal(kLoopback, request("GET", "")), "") << "no Host header: not a browser";
  const auto refused = kLoopback.check(request("GET", "evil.example"));
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403);
  EXPECT_EQ(nlohmann::json::parse(refused->body)["error"]["field"], "host");
}

TEST(OriginPolicy, AllowHostAddsNamesOrAllowsAny) {
  const OriginPolicy named(OriginPolicyConfig{"127.0.0.1", {"lab.example"}, {}});
  EXPECT_EQ(refusal(named, request("GET", "lab.example:8080")), "");
  EXPECT_EQ(refusal(named, request("GET", "other.example:8080")), "forbidden_host");
  const OriginPolicy any(OriginPolicyConfig{"127.0.0.1", {"*"}, {}});
  EXPECT_EQ(refusal(any, request("GET", "other.example:8080")), "");
}

TEST(OriginPolicy, ListeningOnEveryAddressAnswersToTheMachinesNamesAndAddresses) {
  const OriginPolicy all(OriginPolicyConfig{"0.0.0.0", {}, {}});
  EXPECT_TRUE(all.host_names().count("127.0.0.1"));
  EXPECT_TRUE(all.host_names().count("0.0.0.0"));
  EXPECT_GT(all.host_names().size(), 4u) << "the machine's own host name and addresses";
  EXPECT_EQ(refusal(all, request("GET", "evil.example")), "forbidden_host");
  const OriginPolicy one(OriginPolicyConfig{"10.1.2.3", {}, {}});
  EXPECT_TRUE(one.host_names().count("10.1.2.3"));
  EXPECT_TRUE(one.host_names().count("localhost"));
}

TEST(OriginPolicy, WritesFromAnotherPageAreRefusedWritesFromTheServersOwnPagesAndScriptsPass) {
  EXPECT_EQ(refusal(kLoopback, request("POST", "127.0.0.1:8080", "http://127.0.0.1:8080")), "");
  EXPECT_EQ(refusal(kLoopback, request("POST", "127.0.0.1:8080")), "") << "curl sends no Origin";
  EXPECT_EQ(refusal(kLoopback, request("POST", "127.0.0.1:8080", "http://evil.example")), "forbidden_origin");
  EXPECT_EQ(refusal(kLoopback, request("POST", "127.0.0.1:8080", "http://127.0.0.1:9999")), "forbidden_origin")
      << "another port is another origin";
  EXPECT_EQ(refusal(kLoopback, request("POST", "127.0.0.1:8080", "null")), "forbidden_origin");
  EXPECT_EQ(refusal(kLoopback, request("GET", "127.0.0.1:8080", "http://evil.example")), "")
      << "reads stay open to every page";
  EXPECT_EQ(refusal(kLoopback, request("GET", "127.0.0.1:8080", "http://evil.example"), true), "forbidden_origin")
      << "the socket upgrade is checked like a write";
  const OriginPolicy allowed({"127.0.0.1"}, {"http://lab.example:8000"});
  EXPECT_EQ(refusal(allowed, request("POST", "127.0.0.1:8080", "http://lab.example:8000")), "");
  EXPECT_EQ(refusal(allowed, request("POST", "127.0.0.1:8080", "http://evil.example")), "forbidden_origin");
}

TEST(OriginPolicy, WritesMustSayJsonEvenWithoutABody) {
  EXPECT_EQ(refusal(kLoopback, request("POST", "127.0.0.1", "", "")), "unsupported_media_type");
  EXPECT_EQ(refusal(kLoopback, request("POST", "127.0.0.1", "", "text/plain")), "unsupported_media_type");
  EXPECT_EQ(refusal(kLoopback, request("PUT", "127.0.0.1", "", "application/x-www-form-urlencoded")),
            "unsupported_media_type");
  EXPECT_EQ(refusal(kLoopback, request("PATCH", "127.0.0.1", "", "multipart/form-data; boundary=x")),
            "unsupported_media_type");
  EXPECT_EQ(refusal(kLoopback, request("POST", "127.0.0.1", "", "Application/JSON; charset=utf-8")), "");
  EXPECT_EQ(refusal(kLoopback, request("POST", "127.0.0.1", "", "application/merge-patch+json")), "");
  EXPECT_EQ(refusal(kLoopback, request("DELETE", "127.0.0.1", "", "")), "") << "no body, no preflight-free form";
  HttpRequest with_body = request("DELETE", "127.0.0.1", "", "text/plain");
  with_body.body = "x";
  EXPECT_EQ(refusal(kLoopback, with_body), "unsupported_media_type");
  EXPECT_EQ(refusal(kLoopback, request("GET", "127.0.0.1", "", "")), "");
}

TEST(OriginPolicy, OptionsAnswersWithTheMethodsAndPreflightsOnlyForAllowedOrigins) {
  const OriginPolicy allowed({"127.0.0.1"}, {"http://lab.example:8000"});
  const HttpResponse plain = allowed.options(request("OPTIONS", "127.0.0.1"), "POST");
  EXPECT_EQ(plain.status, 204);
  EXPECT_EQ(header(plain, "Allow"), "POST, OPTIONS");
  HttpRequest preflight = request("OPTIONS", "127.0.0.1", "http://lab.example:8000");
  preflight.access_control_request_method = "POST";
  const HttpResponse ok = allowed.options(preflight, "POST");
  EXPECT_EQ(ok.status, 204);
  EXPECT_EQ(header(ok, "Access-Control-Allow-Origin"), "http://lab.example:8000");
  EXPECT_EQ(header(ok, "Access-Control-Allow-Methods"), "POST, OPTIONS");
  EXPECT_EQ(header(ok, "Access-Control-Allow-Headers"), "Authorization, Content-Type");
  preflight.origin = "http://evil.example";
  EXPECT_EQ(allowed.options(preflight, "POST").status, 403);
  EXPECT_TRUE(allowed.cors_headers(preflight).empty());
}

}  // namespace
}  // namespace psplab::net
