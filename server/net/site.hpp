#pragma once
// The HTTP side of the server as one handler: the Host and Origin checks first, then /api/v1/… to
// the REST router (every route of the sessions, the class and the library), everything else to the
// static files of --web (GET/HEAD only), with a built-in page at / while the folder has no
// index.html. Socket commands come in here too. Logs every refusal (status ≥ 400) with who asked.
#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "server/net/origin_policy.hpp"
#include "server/net/router.hpp"
#include "server/net/services.hpp"
#include "server/net/static_files.hpp"

namespace psplab::net {

class Site final : public HttpHandler {
 public:
  /// `origins` decides which names and pages may reach the server (checked first, for every request).
  Site(const Router& api, StaticFiles files, const OriginPolicy& origins, std::function<void(const std::string&)> log)
      : api_(api), files_(std::move(files)), origins_(origins), log_(std::move(log)) {}
  void handle(HttpRequest request, std::function<void(HttpResponse)> done) override;

 private:
  HttpResponse serve_file(const HttpRequest& request) const;
  /// Logs a refusal, at most one line a second for each (status, method, path): a flood of wrong
  /// class codes or bad requests writes one line a second, naming how many it left out.
  void log_refusal(const std::string& what, const std::string& client, const HttpResponse& r);
  const Router& api_;
  StaticFiles files_;
  const OriginPolicy& origins_;
  std::function<void(const std::string&)> log_;
  struct Logged {
    std::chrono::steady_clock::time_point last{};
    std::size_t left_out = 0;
  };
  std::mutex log_mutex_;
  std::map<std::string, Logged> logged_;  ///< by status, method and path
};

/// The page / shows while the web folder has no index.html: links and the live state.
std::string_view fallback_index_page();

}  // namespace psplab::net
