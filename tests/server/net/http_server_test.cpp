#include "server/net/http_server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "server/net/metrics.hpp"

namespace psplab::net {
namespace {

/// Answers 200 "ok", except GET /boom, whose handler throws what no code path expects.
class ThrowingSite final : public HttpHandler {
 public:
  void handle(HttpRequest request, std::function<void(HttpResponse)> done) override {
    if (request.path == "/boom") throw std::logic_error("a defect in a handler");
    HttpResponse r;
    r.body = "ok";
    done(std::move(r));
  }
};

/// No WebSocket side: every upgrade is refused.
class NoStreams final : public StreamService {
 public:
  std::optional<HttpResponse> check_upgrade(const HttpRequest&) override {
    HttpResponse r;
    r.status = 404;
    return r;
  }
  std::uint64_t join(std::shared_ptr<StreamSink>, const HttpRequest&) override { return 0; }
  void receive(std::uint64_t, std::string) override {}
  void leave(std::uint64_t) override {}
  std::chrono::steady_clock::duration tick() override { return std::chrono::milliseconds(100); }
};

/// One request on a fresh loopback connection; everything the server sent until it closed (or 5 s).
std::string exchange(unsigned short port, const std::string& path) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  timeval timeout{5, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string reply;
  if (connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0) {
    const std::string request = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
    if (send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
      char buffer[4096];
      ssize_t n = 0;
      while ((n = recv(fd, buffer, sizeof buffer, 0)) > 0) reply.append(buffer, static_cast<std::size_t>(n));
    }
  }
  close(fd);
  return reply;
}

TEST(HttpServer, AHandlerThatThrowsIsLoggedAndTheServerKeepsAnswering) {
  ThrowingSite site;
  NoStreams streams;
  NetMetrics metrics;
  std::mutex log_mutex;
  std::vector<std::string> log;
  ServerServices services{site,
                          streams,
                          metrics,
                          {},
                          [&](const std::string& line) {
                            const std::lock_guard lock(log_mutex);
                            log.push_back(line);
                          },
                          ProxyTrust{}};
  HttpServer server("127.0.0.1", 0, services);
  std::thread serving([&] { server.run(1, {}); });
  EXPECT_EQ(exchange(server.port(), "/boom"), "") << "that connection is lost, without an answer";
  const std::string next = exchange(server.port(), "/ok");
  EXPECT_EQ(next.rfind("HTTP/1.1 200", 0), 0u) << next;
  server.stop();
  serving.join();
  const std::lock_guard lock(log_mutex);
  EXPECT_TRUE(std::any_of(log.begin(), log.end(), [](const std::string& line) {
    return line.find("internal error in a connection handler") != std::string::npos &&
           line.find("a defect in a handler") != std::string::npos;
  }));
}

}  // namespace
}  // namespace psplab::net
