#pragma once
// The HTTP side of the server as one handler: /api/v1/… to the REST routes (the class's sessions
// and the library to theirs), everything else to
// the static files of --web (GET/HEAD only), with a built-in page at / while the folder has no
// index.html. Logs every refusal (status ≥ 400) with who asked.
#include <functional>
#include <string>

#include "server/net/api_routes.hpp"
#include "server/net/library_routes.hpp"
#include "server/net/origin_policy.hpp"
#include "server/net/session_directory.hpp"
#include "server/net/static_files.hpp"

namespace psplab::net {

class Site final : public HttpHandler {
 public:
  /// `origins` decides which names and pages may reach the server (checked first, for every request).
  Site(ApiRoutes& api, StaticFiles files, const OriginPolicy& origins, std::function<void(const std::string&)> log)
      : api_(api), files_(std::move(files)), origins_(origins), log_(std::move(log)) {}
  /// From now on /api/v1/sessions… goes to `sessions` (the class's sessions); call before serving.
  void attach(SessionDirectory& sessions) { sessions_ = &sessions; }
  /// From now on /api/v1/library… goes to `library` (the store's saved entries); call before serving.
  void attach(LibraryRoutes& library) { library_ = &library; }
  void handle(HttpRequest request, std::function<void(HttpResponse)> done) override;

 private:
  HttpResponse serve_file(const HttpRequest& request) const;
  ApiRoutes& api_;
  StaticFiles files_;
  const OriginPolicy& origins_;
  std::function<void(const std::string&)> log_;
  SessionDirectory* sessions_ = nullptr;
  LibraryRoutes* library_ = nullptr;
};

/// The page / shows while the web folder has no index.html: links and the live state.
std::string_view fallback_index_page();

}  // namespace psplab::net
