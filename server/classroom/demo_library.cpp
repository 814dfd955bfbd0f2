#include "server/classroom/demo_library.hpp"

#include <algorithm>
#include <fstream>

#include "server/io/json_input.hpp"

namespace psplab::classroom {

namespace fs = std::filesystem;
using nlohmann::json;

DemoLibrary::DemoLibrary(const fs::path& dir, const Check& check, const Skip& skip) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.path().extension() == ".json" && entry.is_regular_file(ec)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    json j;
    try {
      j = read_json_file(file, file.string());
    } catch (const InputError& e) {
      skip(file, e.reason());
      continue;
    }
    if (!j.is_object()) {
      skip(file, "not a JSON object");
      continue;
    }
    if (!j.contains("title")) continue;  // a scenario, not a demo
    std::string title, description;
    try {
      title = read_string(j["title"], "title");
      if (j.contains("description")) description = read_string(j["description"], "description");
      check(j);
    } catch (const InputError& e) {
      skip(file, e.what());
      continue;
    }
    demos_.push_back({file.stem().string(), title, first_sentence(description), description, j});
  }
}

const Demo* DemoLibrary::find(std::string_view name) const {
  for (const Demo& d : demos_)
    if (d.name == name) return &d;
  return nullptr;
}

json DemoLibrary::list_json() const {
  json list = json::array();
  for (const Demo& d : demos_)
    list.push_back({{"name", d.name}, {"title", d.title}, {"summary", d.summary}, {"description", d.description}});
  return {{"demos", list}};
}

std::string first_sentence(const std::string& text) {
  const std::size_t end = text.find(". ");
  return end == std::string::npos ? text : text.substr(0, end + 1);
}

fs::path default_demos_dir(const fs::path& executable, const fs::path& source_dir) {
  std::error_code ec;
  const fs::path exe = fs::weakly_canonical(executable, ec);
  const fs::path beside_build = exe.parent_path().parent_path().parent_path().parent_path() / "assets" / "scenarios";
  if (!ec && fs::is_directory(beside_build, ec)) return beside_build;
  return source_dir / "assets" / "scenarios";
}

}  // namespace psplab::classroom
