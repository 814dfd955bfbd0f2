#include "server/report/summary_cells.hpp"

#include <algorithm>
#include <limits>

#include "server/report/markdown.hpp"

namespace psplab {

using nlohmann::json;

double num(const json& v) { return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN(); }

const json* find_window(const json& summary, const std::string& name) {
  for (const json& w : summary["windows"])
    if (w["name"] == name) return &w;
  return nullptr;
}

double window_value(const json& summary, const std::string& window, const char* key) {
  const json* w = find_window(summary, window);
  return w ? num((*w)[key]) : std::numeric_limits<double>::quiet_NaN();
}

std::string per_joint(const json& a) { return a[0].dump() + "/" + a[1].dump() + "/" + a[2].dump(); }

int total(const json& a) { return a[0].get<int>() + a[1].get<int>() + a[2].get<int>(); }

double max3(const json& a) { return std::max({num(a[0]), num(a[1]), num(a[2])}); }

std::string fault_cell(const json& summary) {
  if (summary["fault"].is_null()) return "–";
  return summary["fault"].get<std::string>() + " at " + fixed(summary["steps"].get<double>() * 1e-3, 2) + " s";
}

}  // namespace psplab
