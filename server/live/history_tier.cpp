#include "server/live/history_tier.hpp"

#include <algorithm>
#include <stdexcept>

namespace psplab::live {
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
  for_each(from, to, [&out](std::int64_t step, const HistoryRow& row) { out.push_back({step, row}); });
}

}  // namespace psplab::live
