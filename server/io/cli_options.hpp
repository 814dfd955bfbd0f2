#pragma once
// Minimal `--name value` option parsing for the CLI subcommands.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace psplab {

/// Options of one subcommand: `--name value` pairs, `--flag` switches and positional arguments.
class CliOptions {
 public:
  /// Parses `args`; every option must be one of `known` (takes a value) or `flags` (takes none);
  /// throws InputError otherwise.
  CliOptions(std::span<const std::string> args, std::initializer_list<std::string_view> known,
             std::initializer_list<std::string_view> flags = {});

  std::optional<std::string> get(const std::string& name) const;
  /// The value of a required option; throws InputError naming it when absent.
  const std::string& require(const std::string& name) const;
  /// The number `--name` in [lo, hi], or `fallback` when absent; throws InputError naming the option.
  double number(const std::string& name, double fallback, double lo, double hi) const;
  /// The whole number `--name` in [lo, hi], or `fallback` when absent; throws InputError naming it.
  std::int64_t integer(const std::string& name, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const;
  const std::vector<std::string>& positional() const { return positional_; }
  /// Whether the switch `--name` was given.
  bool flag(const std::string& name) const { return flags_.count(name) != 0; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
  std::set<std::string> flags_;
};

}  // namespace psplab
