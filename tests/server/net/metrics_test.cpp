#include "server/net/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace psplab::net {
namespace {

TEST(Metrics, HistogramIsCumulativeWithInf) {
  PrometheusText out;
  const std::array<double, 2> upper{0.001, 0.01};
  const std::array<std::uint64_t, 3> counts{5, 3, 1};
  out.histogram("x_seconds", "help text", upper, counts, 0.5);
  EXPECT_EQ(out.text(),
            "# HELP x_seconds help text\n# TYPE x_seconds histogram\n"
            "x_seconds_bucket{le=\"0.001\"} 5\nx_seconds_bucket{le=\"0.01\"} 8\nx_seconds_bucket{le=\"+Inf\"} 9\n"
            "x_seconds_sum 0.5\nx_seconds_count 9\n");
}

TEST(Metrics, RequestsByStatus) {
  NetMetrics m;
  m.count_response(200);
  m.count_response(200);
  m.count_response(429);
  m.count_response(9999);  // counted as 500
  PrometheusText out;
  write_net_metrics(m, out);
  EXPECT_NE(out.text().find("psplab_http_requests_total{status=\"200\"} 2\n"), std::string::npos);
  EXPECT_NE(out.text().find("psplab_http_requests_total{status=\"429\"} 1\n"), std::string::npos);
  EXPECT_NE(out.text().find("psplab_http_requests_total{status=\"500\"} 1\n"), std::string::npos);
}

TEST(Metrics, NumbersSpelledAsPrometheusReadsThem) {
  EXPECT_EQ(prometheus_number(INFINITY), "+Inf");
  EXPECT_EQ(prometheus_number(-INFINITY), "-Inf");
  EXPECT_EQ(prometheus_number(NAN), "NaN");
  EXPECT_EQ(prometheus_number(0.1), "0.1");
}

}  // namespace
}  // namespace psplab::net
