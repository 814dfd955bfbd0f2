#include "server/net/static_files.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>

#include "server/net/api_error.hpp"

namespace psplab::net {
namespace fs = std::filesystem;
namespace {

constexpr std::uintmax_t kMaxFileSize = 64u << 20;  // [bytes] a bigger file is not a web asset

std::string http_date(fs::file_time_type when) {
  const auto system =
      std::chrono::time_point_cast<std::chrono::system_clock::duration>(fs::file_time_type::clock::to_sys(when));
  const std::time_t t = std::chrono::system_clock::to_time_t(system);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::array<char, 64> text{};
  std::strftime(text.data(), text.size(), "%a, %d %b %Y %H:%M:%S GMT", &tm);
  return text.data();
}

bool inside(const fs::path& root, const fs::path& file) {
  const auto [r, f] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
  return r == root.end();
}

}  // namespace

std::string_view mime_type(std::string_view filename) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 14> kTypes{{
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".png", "image/png"},
      {".svg", "image/svg+xml"},
      {".wasm", "application/wasm"},
      {".txt", "text/plain; charset=utf-8"},
      {".ico", "image/x-icon"},
      {".jpg", "image/jpeg"},
      {".woff2", "font/woff2"},
  }};
  const std::size_t dot = filename.rfind('.');
  if (dot != std::string_view::npos) {
    const std::string_view ext = filename.substr(dot);
    for (const auto& [e, type] : kTypes)
      if (e == ext) return type;
  }
  return "application/octet-stream";
}

StaticFiles::StaticFiles(fs::path root) {
  std::error_code ec;
  root_ = fs::canonical(root, ec);
  if (ec || !fs::is_directory(root_, ec)) root_.clear();
}

std::optional<HttpResponse> StaticFiles::serve(const HttpRequest& request) const {
  fs::path relative;
  std::string_view rest = request.path;
  while (!rest.empty()) {
    const std::size_t slash = rest.find('/');
    const std::string_view segment = rest.substr(0, slash);
    rest = slash == std::string_view::npos ? std::string_view{} : rest.substr(slash + 1);
    if (segment.empty() || segment == ".") continue;
    if (segment == ".." || segment.find('\\') != std::string_view::npos)
      return error_response(400, "invalid_path", "path segments '..' and backslashes are not allowed", "path");
    relative /= std::string(segment);
  }
  if (root_.empty()) return std::nullopt;
  std::error_code ec;
  fs::path file = root_ / relative;
  if (fs::is_directory(file, ec)) file /= "index.html";
  file = fs::canonical(file, ec);
  if (ec || !inside(root_, file) || !fs::is_regular_file(file, ec)) return std::nullopt;
  const std::uintmax_t size = fs::file_size(file, ec);
  const fs::file_time_type modified = fs::last_write_time(file, ec);
  if (ec || size > kMaxFileSize) return std::nullopt;

  HttpResponse r;
  std::ostringstream etag;
  etag << "W/\"" << std::hex << size << '-' << modified.time_since_epoch().count() << '"';
  r.headers = {{"ETag", etag.str()}, {"Last-Modified", http_date(modified)}, {"Cache-Control", "no-cache"}};
  r.content_type = std::string(mime_type(file.filename().string()));
  if (!request.if_none_match.empty() && request.if_none_match == etag.str()) {
    r.status = 304;
    return r;
  }
  std::ifstream in(file, std::ios::binary);
  r.body.resize(static_cast<std::size_t>(size));
  if (!in.read(r.body.data(), static_cast<std::streamsize>(size))) return std::nullopt;
  r.head_only = request.method == "HEAD";
  return r;
}

fs::path default_web_dir(const fs::path& executable, const fs::path& source_dir) {
  std::error_code ec;
  const fs::path exe = fs::weakly_canonical(executable, ec);
  const fs::path beside_build = exe.parent_path().parent_path().parent_path().parent_path() / "web";
  if (!ec && fs::is_directory(beside_build, ec)) return beside_build;
  return source_dir / "web";
}

}  // namespace psplab::net
