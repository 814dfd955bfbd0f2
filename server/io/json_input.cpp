#include "server/io/json_input.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

namespace psplab {

std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

const nlohmann::json& required_field(const nlohmann::json& object, const std::string& key, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(join_path(path, key), "is required");
  return *it;
}

bool nests_deeper_than(std::string_view text, std::size_t limit) {
  std::size_t depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return true;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return false;
}

nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& field) {
  std::ifstream in(file);
  if (!in) throw InputError(field, "cannot open '" + file.string() + "'");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (nests_deeper_than(text, kMaxJsonDepth))
    throw InputError(field, "'" + file.string() + "' nests arrays and objects deeper than " +
                                std::to_string(kMaxJsonDepth) + " levels");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(field, "'" + file.string() + "' is not valid JSON: " + e.what());
  }
}

double read_number(const nlohmann::json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "must be a number, got " + value.dump());
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw InputError(path, "must be finite");
  return x;
}

double read_number(const nlohmann::json& value, const std::string& path, double lo, double hi) {
  const double x = read_number(value, path);
  if (x < lo || x > hi) {
    std::ostringstream os;
    os << "must be in [" << lo << ", " << hi << "], got " << x;
    throw InputError(path, os.str());
  }
  return x;
}

std::int64_t read_integer(const nlohmann::json& value, const std::string& path, std::int64_t lo, std::int64_t hi) {
  const auto whole = [&] {
    return InputError(path, "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                                value.dump());
  };
  if (!value.is_number()) throw whole();
  const double x = value.get<double>();
  if (!std::isfinite(x) || std::trunc(x) != x || x < static_cast<double>(lo) || x > static_cast<double>(hi))
    throw whole();
  return static_cast<std::int64_t>(x);
}

Vec3 read_vec3(const nlohmann::json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 3)
    throw InputError(path, "must be an array of 3 numbers, got " + value.dump());
  return Vec3(read_number(value[0], path + "[0]"), read_number(value[1], path + "[1]"),
              read_number(value[2], path + "[2]"));
}

std::string read_string(const nlohmann::json& value, const std::string& path) {
  if (!value.is_string()) throw InputError(path, "must be a string, got " + value.dump());
  return value.get<std::string>();
}

bool read_bool(const nlohmann::json& value, const std::string& path) {
  if (!value.is_boolean()) throw InputError(path, "must be true or false, got " + value.dump());
  return value.get<bool>();
}

void require_keys(const nlohmann::json& object, const std::string& path,
                  std::initializer_list<std::string_view> allowed) {
  if (!object.is_object()) throw InputError(path, "must be an object, got " + object.dump());
  for (const auto& [key, _] : object.items()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(join_path(path, key), "unknown field (allowed: " + list + ")");
    }
  }
}

Vec3 parse_vec3_argument(const std::string& text, const std::string& option, double limit) {
  Vec3 v;
  const char* p = text.data();
  const char* end = text.data() + text.size();
  for (int i = 0; i < 3; ++i) {
    double x = 0;
    const auto [next, ec] = std::from_chars(p, end, x);
    if (ec != std::errc() || !std::isfinite(x))
      throw InputError(option, "expects three finite numbers a,b,c, got '" + text + "'");
    v[i] = x;
    p = next;
    if (i < 2) {
      if (p == end || *p != ',') throw InputError(option, "expects three comma-separated numbers, got '" + text + "'");
      ++p;
    }
  }
  if (p != end) throw InputError(option, "expects exactly three numbers, got '" + text + "'");
  if (v.cwiseAbs().maxCoeff() > limit) {
    std::ostringstream os;
    os << "each component must be within ±" << limit << ", got '" << text << "'";
    throw InputError(option, os.str());
  }
  return v;
}

std::int64_t parse_integer_argument(std::string_view text, const std::string& field, std::int64_t lo, std::int64_t hi) {
  std::int64_t x = 0;
  const auto [next, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || next != text.data() + text.size() || x < lo || x > hi)
    throw InputError(field, "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                "], got '" + std::string(text) + "'");
  return x;
}

double parse_number_argument(std::string_view text, const std::string& field, double lo, double hi) {
  double x = 0;
  const auto [next, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || next != text.data() + text.size() || !(x >= lo && x <= hi)) {
    std::ostringstream os;
    os << "must be a number in [" << lo << ", " << hi << "], got '" << text << "'";
    throw InputError(field, os.str());
  }
  return x;
}

nlohmann::json to_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace psplab
