#pragma once
// The one shape of a refused input: which field, and why. Each layer derives its own type so
// callers can tell model, trajectory, simulation and API errors apart.
#include <stdexcept>
#include <string>

namespace psplab {

/// An input refused at a boundary: what() is "<field>: <reason>", field() names the culprit.
class FieldError : public std::invalid_argument {
 public:
  FieldError(std::string field, const std::string& reason)
      : std::invalid_argument(field.empty() ? reason : field + ": " + reason),
        field_(std::move(field)),
        reason_(reason) {}
  /// The offending field, as its owner spells it ("platform_mass", "circle.radius", "timeline[0].time").
  const std::string& field() const { return field_; }
  /// what() without the "field: " prefix: the limit and the value.
  const std::string& reason() const { return reason_; }
  /// what() as a std::string: whole even when the field or the reason holds a NUL (a key sent as
  /// "a\u0000b"), which the C string of what() would cut.
  std::string message() const { return field_.empty() ? reason_ : field_ + ": " + reason_; }

 private:
  std::string field_;
  std::string reason_;
};

}  // namespace psplab
