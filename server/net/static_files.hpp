#pragma once
// Static files of the web app (--web DIR): MIME type by extension, ETag + Last-Modified with
// If-None-Match revalidation (Cache-Control: no-cache, so a changed dashboard is seen at once),
// and no way out of the folder: ".." segments are refused after percent-decoding, and the
// resolved file (symlinks followed) must lie inside the folder.
#include <filesystem>
#include <optional>
#include <string_view>

#include "server/net/http_message.hpp"

namespace psplab::net {

/// The MIME type of a file name by its extension ("application/octet-stream" when unknown).
std::string_view mime_type(std::string_view filename);

/// Serves files below one folder.
class StaticFiles {
 public:
  /// `root` need not exist (then nothing is served).
  explicit StaticFiles(std::filesystem::path root);
  /// The response for a GET/HEAD of `request.path`: 200 with the file, 304 when the ETag
  /// matches, 400 for a path with ".." or a backslash. nullopt when there is no such file.
  std::optional<HttpResponse> serve(const HttpRequest& request) const;
  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;  ///< canonical, or empty when the folder does not exist
};

/// The default web folder: the repository's web/ next to the build tree of `executable`
/// (…/build/<preset>/server/psplab), else `source_dir`/web.
std::filesystem::path default_web_dir(const std::filesystem::path& executable, const std::filesystem::path& source_dir);

}  // namespace psplab::net
