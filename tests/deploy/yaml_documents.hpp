#pragma once
// The deploy tests' reading of a manifest: every YAML document of a file as JSON (python3-yaml's
// safe loader), and the first document of a kind.
#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace psplab {

inline const std::filesystem::path kSource = PSPLAB_SOURCE_DIR;

/// Every YAML document of the file, as JSON. Throws when it is not valid YAML.
inline nlohmann::json load_yaml(const std::filesystem::path& file) {
  const std::string command =
      "python3 -c 'import json, sys, yaml; json.dump(list(yaml.safe_load_all(open(sys.argv[1]))), sys.stdout)' '" +
      file.string() + "'";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run python3");
  std::string text;
  std::array<char, 4096> buffer;
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) text.append(buffer.data(), n);
  if (::pclose(pipe) != 0) throw std::runtime_error(file.string() + " is not valid YAML");
  return nlohmann::json::parse(text);
}

/// The first document of `kind`. Throws when there is none.
inline const nlohmann::json& find_kind(const nlohmann::json& documents, const std::string& kind) {
  for (const nlohmann::json& d : documents)
    if (d.value("kind", "") == kind) return d;
  throw std::runtime_error("no " + kind);
}

}  // namespace psplab
