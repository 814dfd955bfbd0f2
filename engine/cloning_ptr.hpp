#pragma once
// An owning pointer to a polymorphic object that copies by cloning (T::clone() returns a
// std::unique_ptr<T>), so that a class holding one gets a correct defaulted copy constructor.
#include <memory>
#include <utility>

namespace psplab {

template <class T>
class CloningPtr {
 public:
  CloningPtr() = default;
  CloningPtr(std::unique_ptr<T> p) : p_(std::move(p)) {}  // NOLINT: implicit, like unique_ptr's moves
  CloningPtr(const CloningPtr& other) : p_(other.p_ ? other.p_->clone() : nullptr) {}
  CloningPtr& operator=(const CloningPtr& other) {
    if (this != &other) p_ = other.p_ ? other.p_->clone() : nullptr;
    return *this;
  }
  CloningPtr(CloningPtr&&) noexcept = default;
  CloningPtr& operator=(CloningPtr&&) noexcept = default;
  CloningPtr& operator=(std::unique_ptr<T> p) {
    p_ = std::move(p);
    return *this;
  }

  T* operator->() const { return p_.get(); }
  T& operator*() const { return *p_; }
  T* get() const { return p_.get(); }

 private:
  std::unique_ptr<T> p_;
};

}  // namespace psplab
