#include "server/live/history_tier.hpp"

#include <algorithm>
#include <stdexcept>

namespace psplab::live {
namespace {

/// ⌈a / b⌉ for a ≥ 0, b ≥ 1, without overflow near INT64_MAX.
std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return a / b + (a % b != 0 ? 1 : 0); }

}  // namespace

HistoryTier::HistoryTier(std::int64_t stride, std::size_t capacity) : rows_(capacity), stride_(stride) {
  if (stride < 1 || capacity < 1) throw std::invalid_argument("a history tier needs stride ≥ 1 and capacity ≥ 1");
}

bool HistoryTier::push(std::int64_t step, const HistoryRow& row) {
  if (step < 0 || step % stride_ != 0) return false;
  const std::int64_t slot = step / stride_;
  if (first_ != end_ && slot < end_) return false;
  const auto capacity = static_cast<std::int64_t>(rows_.size());
  if (first_ == end_ || slot - end_ >= capacity) {
    first_ = slot;  // nothing held is left in the span
  } else {
    for (std::int64_t k = end_; k < slot; ++k) rows_[static_cast<std::size_t>(k % capacity)].flags = 0;
  }
  rows_[static_cast<std::size_t>(slot % capacity)] = row;
  end_ = slot + 1;
  first_ = std::max(first_, end_ - capacity);
  return true;
}

void HistoryTier::copy(std::int64_t from, std::int64_t to, std::vector<TierRow>& out) const {
  const auto capacity = static_cast<std::int64_t>(rows_.size());
  const std::int64_t begin = std::max(first_, ceil_div(std::max<std::int64_t>(from, 0), stride_));
  const std::int64_t end = std::min(end_, ceil_div(std::max<std::int64_t>(to, 0), stride_));
  for (std::int64_t k = begin; k < end; ++k) {
    const HistoryRow& row = rows_[static_cast<std::size_t>(k % capacity)];
    if ((row.flags & kRowHeld) != 0) out.push_back({k * stride_, row});
  }
}

}  // namespace psplab::live
