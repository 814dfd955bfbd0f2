#include "server/live/compact_ticks.hpp"

#include <algorithm>

namespace psplab::live {

void CompactTicks::push_back(std::uint32_t ticks) {
  if (ticks >= kEscape) {
    large_.emplace_back(front_ + small_.size(), ticks);
    small_.push_back(kEscape);
  } else {
    small_.push_back(static_cast<std::uint16_t>(ticks));
  }
}

void CompactTicks::pop_front() {
  if (small_.front() == kEscape) large_.pop_front();
  small_.pop_front();
  ++front_;
}

void CompactTicks::clear() {
  front_ += small_.size();
  small_.clear();
  large_.clear();
}

std::vector<std::uint32_t> CompactTicks::copy(std::size_t from, std::size_t to) const {
  std::vector<std::uint32_t> out(small_.begin() + static_cast<std::ptrdiff_t>(from),
                                 small_.begin() + static_cast<std::ptrdiff_t>(to));
  auto large =
      std::lower_bound(large_.begin(), large_.end(), std::pair<std::uint64_t, std::uint32_t>{front_ + from, 0});
  for (std::size_t k = 0; k < out.size(); ++k)
    if (out[k] == kEscape) out[k] = (large++)->second;
  return out;
}

}  // namespace psplab::live
