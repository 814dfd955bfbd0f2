#pragma once
// Validation helpers for JSON read at the boundary (CLI arguments, scenario and sweep files, REST
// bodies, socket commands). Every failure throws InputError naming the field path, the value and the limit.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include "engine/field_error.hpp"
#include "engine/types.hpp"

namespace psplab {

/// Bad user input: `field()` is the JSON path ("controller.gains.k1"), what() the full message.
class InputError : public FieldError {
 public:
  using FieldError::FieldError;
};

/// Joins a parent path and a key: "a" + "b" → "a.b".
std::string join_path(const std::string& parent, const std::string& key);

/// Deepest nesting of arrays and objects any input may have: far beyond any scenario, rule set or
/// command (they nest at most 5 deep), far below what recursion in parsing or printing can take.
inline constexpr std::size_t kMaxJsonDepth = 64;

/// Whether the JSON text nests arrays and objects deeper than `limit` (a scan, no parse: what to
/// check before parsing untrusted text).
bool nests_deeper_than(std::string_view text, std::size_t limit);

/// The JSON document in `file`; throws InputError naming `field` when it cannot be opened or parsed.
nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& field);

/// A finite number at `path`; throws InputError otherwise.
double read_number(const nlohmann::json& value, const std::string& path);
/// A finite number in [lo, hi].
double read_number(const nlohmann::json& value, const std::string& path, double lo, double hi);
/// A whole number in [lo, hi] (a JSON number without a fractional part: 3 and 3.0, not 3.5).
std::int64_t read_integer(const nlohmann::json& value, const std::string& path, std::int64_t lo, std::int64_t hi);
/// Three finite numbers ([x, y, z]).
Vec3 read_vec3(const nlohmann::json& value, const std::string& path);
/// A string at `path`.
std::string read_string(const nlohmann::json& value, const std::string& path);
/// A boolean at `path`.
bool read_bool(const nlohmann::json& value, const std::string& path);
/// Throws if `object` is not an object or holds a key not in `allowed` (typos must not pass silently).
void require_keys(const nlohmann::json& object, const std::string& path,
                  std::initializer_list<std::string_view> allowed);

/// The member `key` of `object`; throws InputError naming `path.key` when absent.
const nlohmann::json& required_field(const nlohmann::json& object, const std::string& key, const std::string& path);

/// Calls read(value, "path.key") when `object` has `key`.
template <class Read>
void optional_field(const nlohmann::json& object, const std::string& key, const std::string& path, Read read) {
  if (const auto it = object.find(key); it != object.end()) read(*it, join_path(path, key));
}

/// One of a fixed set of names, mapped to its value; throws InputError listing the allowed names.
template <class E>
E read_enum(const nlohmann::json& value, const std::string& path, std::span<const std::pair<const char*, E>> names) {
  const std::string s = read_string(value, path);
  std::string list;
  for (const auto& [name, e] : names) {
    if (s == name) return e;
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  throw InputError(path, "must be one of " + list + ", got \"" + s + "\"");
}
template <class E>
E read_enum(const nlohmann::json& value, const std::string& path,
            std::initializer_list<std::pair<const char*, E>> names) {
  return read_enum(value, path, std::span<const std::pair<const char*, E>>(names.begin(), names.size()));
}

/// The name of `value` in a table of names (the inverse of read_enum).
template <class E>
const char* enum_name(E value, std::span<const std::pair<const char*, std::type_identity_t<E>>> names) {
  for (const auto& [name, e] : names)
    if (e == value) return name;
  throw std::invalid_argument("a value without a name in its table");
}

/// Parses "a,b,c" (a command-line vector) into three finite numbers, each within ±limit.
Vec3 parse_vec3_argument(const std::string& text, const std::string& option, double limit);

/// Parses a whole number in [lo, hi] from text (a command-line argument, a query or path parameter):
/// throws InputError(field, "must be a whole number in [lo, hi], got 'text'") otherwise.
std::int64_t parse_integer_argument(std::string_view text, const std::string& field, std::int64_t lo, std::int64_t hi);

/// Parses a finite number in [lo, hi] from text: throws InputError(field, "must be a number in
/// [lo, hi], got 'text'") otherwise.
double parse_number_argument(std::string_view text, const std::string& field, double lo, double hi);

nlohmann::json to_json(const Vec3& v);

}  // namespace psplab
