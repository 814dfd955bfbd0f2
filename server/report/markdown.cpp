#include "server/report/markdown.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace psplab {

std::string sig(double x, int digits) {
  if (std::isnan(x)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

std::string fixed(double x, int decimals) {
  if (std::isnan(x)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
  return buffer;
}

void MarkdownTable::add(std::vector<std::string> row) {
  if (row.size() != header_.size()) throw std::logic_error("table row width differs from the header");
  rows_.push_back(std::move(row));
}

std::string MarkdownTable::str() const {
  auto line = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const std::string& c : cells) s += " " + c + " |";
    return s + "\n";
  };
  std::string s = line(header_) + "|";
  for (std::size_t i = 0; i < header_.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& r : rows_) s += line(r);
  return s;
}

}  // namespace psplab
