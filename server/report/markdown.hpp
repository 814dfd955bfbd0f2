#pragma once
// Markdown building blocks of `psplab report`: fixed, locale-free number formatting (so the report
// is the same bytes on every rerun) and pipe tables.
#include <string>
#include <vector>

namespace psplab {

/// `x` with `digits` significant digits ("%.{digits}g"), "–" for NaN.
std::string sig(double x, int digits = 3);
/// `x` with `decimals` digits after the point ("%.{decimals}f").
std::string fixed(double x, int decimals);

/// A pipe table: a header and rows of the same width.
class MarkdownTable {
 public:
  explicit MarkdownTable(std::vector<std::string> header) : header_(std::move(header)) {}
  /// Adds a row; throws std::logic_error if its width differs from the header's.
  void add(std::vector<std::string> row);
  std::size_t rows() const { return rows_.size(); }
  /// The table, one line per row, ending with a newline.
  std::string str() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace psplab
