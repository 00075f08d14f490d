#pragma once
/// ClonePtr<T>: a unique_ptr that copies by cloning, for a polymorphic member of a value type
/// (the controller's dynamics model): T has `std::unique_ptr<T> clone() const`. Copying
/// allocates (off the loop, like every copy of a controller); moving and dereferencing do not.

#include <memory>
#include <utility>

namespace iad {

template <class T>
class ClonePtr {
 public:
  ClonePtr() = default;
  explicit ClonePtr(std::unique_ptr<T> p) noexcept : p_(std::move(p)) {}
  ClonePtr(const ClonePtr& o) : p_(o.p_ ? o.p_->clone() : nullptr) {}
  ClonePtr(ClonePtr&&) noexcept = default;
  ClonePtr& operator=(const ClonePtr& o) {
    if (this != &o) p_ = o.p_ ? o.p_->clone() : nullptr;
    return *this;
  }
  ClonePtr& operator=(ClonePtr&&) noexcept = default;

  T& operator*() const noexcept { return *p_; }
  T* operator->() const noexcept { return p_.get(); }
  T* get() const noexcept { return p_.get(); }
  explicit operator bool() const noexcept { return static_cast<bool>(p_); }

 private:
  std::unique_ptr<T> p_;
};

}  // namespace iad
