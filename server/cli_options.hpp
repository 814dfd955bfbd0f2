#pragma once
// Minimal `--name value` option parsing for the CLI subcommands.
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace psplab {

/// Options of one subcommand: `--name value` pairs and positional arguments.
class CliOptions {
 public:
  /// Parses `args`; every option must be one of `known` (throws InputError otherwise).
  CliOptions(std::span<const std::string> args, std::initializer_list<std::string_view> known);

  std::optional<std::string> get(const std::string& name) const;
  /// The value of a required option; throws InputError naming it when absent.
  const std::string& require(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

}  // namespace psplab
