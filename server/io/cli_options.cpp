#include "server/io/cli_options.hpp"

#include <algorithm>

#include "server/io/json_input.hpp"

namespace psplab {

CliOptions::CliOptions(std::span<const std::string> args, std::initializer_list<std::string_view> known,
                       std::initializer_list<std::string_view> flags) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    const std::string name = a.substr(2);
    if (std::find(flags.begin(), flags.end(), name) != flags.end()) {
      flags_.insert(name);
      continue;
    }
    if (std::find(known.begin(), known.end(), name) == known.end()) throw InputError(a, "unknown option");
    if (i + 1 >= args.size()) throw InputError(a, "needs a value");
    values_[name] = args[++i];
  }
}

std::optional<std::string> CliOptions::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

const std::string& CliOptions::require(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw InputError("--" + name, "is required");
  return it->second;
}

double CliOptions::number(const std::string& name, double fallback, double lo, double hi) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : parse_number_argument(it->second, "--" + name, lo, hi);
}

std::int64_t CliOptions::integer(const std::string& name, std::int64_t fallback, std::int64_t lo,
                                 std::int64_t hi) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : parse_integer_argument(it->second, "--" + name, lo, hi);
}

}  // namespace psplab
