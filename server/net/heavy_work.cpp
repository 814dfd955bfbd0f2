#include "server/net/heavy_work.hpp"

namespace psplab::net {

HeavyWork::HeavyWork(std::size_t threads, std::size_t capacity) : capacity_(capacity) {
  for (std::size_t k = 0; k < threads; ++k) threads_.emplace_back([this] { run(); });
}

HeavyWork::~HeavyWork() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
    jobs_.clear();
  }
  changed_.notify_all();
  for (std::thread& t : threads_) t.join();
}

bool HeavyWork::try_post(std::function<void()> job) {
  {
    const std::lock_guard lock(mutex_);
    if (stopping_ || jobs_.size() + running_ >= capacity_) {
      ++refused_;
      return false;
    }
    jobs_.push_back(std::move(job));
  }
  changed_.notify_one();
  return true;
}

std::uint64_t HeavyWork::refused() const {
  const std::lock_guard lock(mutex_);
  return refused_;
}

std::size_t HeavyWork::under_way() const {
  const std::lock_guard lock(mutex_);
  return jobs_.size() + running_;
}

void HeavyWork::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
    if (stopping_) return;
    std::function<void()> job = std::move(jobs_.front());
    jobs_.pop_front();
    ++running_;
    lock.unlock();
    job();  // the router's job answers its request and catches what the route throws
    job = nullptr;
    lock.lock();
    --running_;
  }
}

}  // namespace psplab::net
