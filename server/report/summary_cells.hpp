#pragma once
// Reading a run summary (`psplab run`'s summary.json, a sweep row's "summary") into the cells of
// the report's tables. A missing or null number reads as NaN, which the tables print as "–".
#include <nlohmann/json.hpp>
#include <string>

namespace psplab {

/// `v` as a double, NaN when it is not a number (null: not measured).
double num(const nlohmann::json& v);

/// The window called `name` of `summary["windows"]`, or nullptr.
const nlohmann::json* find_window(const nlohmann::json& summary, const std::string& name);

/// `key` of the window `window` of `summary`, NaN when there is no such window or number.
double window_value(const nlohmann::json& summary, const std::string& window, const char* key);

/// A per-joint triple as "a/b/c".
std::string per_joint(const nlohmann::json& a);

/// The sum of a per-joint triple of integers.
int total(const nlohmann::json& a);

/// The largest of a per-joint triple (NaN if any is not a number).
double max3(const nlohmann::json& a);

/// "–" when the run did not fault, else "KIND at T s".
std::string fault_cell(const nlohmann::json& summary);

}  // namespace psplab
