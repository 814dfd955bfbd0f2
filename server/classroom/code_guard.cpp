#include "server/classroom/code_guard.hpp"

#include <algorithm>
#include <cctype>
#include <random>

#include "server/classroom/access.hpp"

namespace psplab::classroom {

std::string generate_class_code() {
  std::random_device device;  // /dev/urandom on Linux
  std::string code;
  while (code.size() < kClassCodeLength) {
    const std::uint32_t word = device();
    for (int k = 0; k < 6 && code.size() < kClassCodeLength; ++k) code += kClassCodeAlphabet[(word >> (5 * k)) & 31];
  }
  return code;
}

std::string normalise_class_code(std::string_view typed) {
  std::string out;
  for (char c : typed) {
    if (c == ' ' || c == '-') continue;
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (c == 'I' || c == 'L') c = '1';
    if (c == 'O') c = '0';
    out += c;
  }
  return out;
}

CodeGuard::Verdict CodeGuard::check(std::string_view address, std::string_view typed, std::string_view code,
                                    Clock::time_point now) {
  const std::lock_guard lock(mutex_);
  std::erase_if(records_, [&](const auto& r) { return now - r.second.last > kForgetAfter; });
  auto it = records_.find(address);
  if (it != records_.end() && now < it->second.locked_until) {
    ++figures_.backed_off;
    return {false, it->second.locked_until - now};
  }
  // the stored code is compared in its own spelling too (a class restored from an older store)
  if (constant_time_equal(normalise_class_code(typed), normalise_class_code(code))) {
    if (it != records_.end()) records_.erase(it);
    return {true, {}};
  }
  ++figures_.wrong;
  if (it == records_.end()) {
    if (records_.size() >= kMaxGuardedAddresses)  // a flood of addresses: forget the quietest
      records_.erase(std::min_element(records_.begin(), records_.end(),
                                      [](const auto& a, const auto& b) { return a.second.last < b.second.last; }));
    it = records_.emplace(std::string(address), Record{}).first;
  }
  Record& r = it->second;
  r.last = now;
  if (++r.wrong > kFreeWrongCodes) {
    r.backoff = r.backoff == Clock::duration{} ? Clock::duration(std::chrono::seconds(1))
                                               : std::min<Clock::duration>(2 * r.backoff, kMaxCodeBackoff);
    r.locked_until = now + r.backoff;
    return {false, r.backoff};
  }
  return {false, {}};
}

CodeFigures CodeGuard::figures() const {
  const std::lock_guard lock(mutex_);
  return figures_;
}

}  // namespace psplab::classroom
