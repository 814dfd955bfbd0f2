#pragma once
// The demos of `psplab serve --demos DIR` (GET /api/v1/demos, GET /api/v1/demos/{name}): the
// scenario files of DIR (default: the repository's assets/scenarios) that have a "title", served
// as written for the dashboard's Demos menu to post to POST /api/v1/session/scenario.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace psplab::classroom {

/// One demo: a scenario file with a title.
struct Demo {
  std::string name;         ///< the file name without .json (the scenario's "name")
  std::string title;        ///< the scenario's "title"
  std::string summary;      ///< the first sentence of its "description"
  std::string description;  ///< its "description"
  nlohmann::json scenario;  ///< the file's JSON as written
};

/// The demos of one folder, read once at start-up.
class DemoLibrary {
 public:
  /// Throws InputError when the scenario cannot run in this session (names the field).
  using Check = std::function<void(const nlohmann::json& scenario)>;
  /// Called for each file left out, with the reason.
  using Skip = std::function<void(const std::filesystem::path& file, const std::string& reason)>;

  /// No demos.
  DemoLibrary() = default;
  /// Reads every *.json of `dir` with a "title", in name order; a file that is not JSON or that
  /// `check` refuses is left out and reported to `skip`. A missing folder gives no demos.
  DemoLibrary(const std::filesystem::path& dir, const Check& check, const Skip& skip);

  const std::vector<Demo>& demos() const { return demos_; }
  /// The demo called `name`, or null.
  const Demo* find(std::string_view name) const;
  /// {"demos": [{"name", "title", "summary", "description"}]}.
  nlohmann::json list_json() const;

 private:
  std::vector<Demo> demos_;
};

/// The first sentence of `text`: up to the first ". " (or the end), the full stop kept.
std::string first_sentence(const std::string& text);

/// The default demos folder: the repository's assets/scenarios next to the build tree of
/// `executable` (…/build/<preset>/server/psplab), else `source_dir`/assets/scenarios.
std::filesystem::path default_demos_dir(const std::filesystem::path& executable,
                                        const std::filesystem::path& source_dir);

}  // namespace psplab::classroom
