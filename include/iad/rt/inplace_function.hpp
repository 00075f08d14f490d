#pragma once
/// InplaceFunction<R(Args...)>: a callable stored inline, never on the heap, for hooks that run
/// on the real-time thread (nothing allocates in the loop: docs/control_law.md#real-time-rules).
///
/// It holds any trivially copyable, trivially destructible callable up to kStorage bytes: in
/// practice a lambda that captures references or pointers, e.g. `[&device] { device.advance(); }`.
/// An empty InplaceFunction is "not set" (operator bool is false); calling it is a bug.
/// RT-safe: construction, copy and call never allocate; call is as noexcept as the callable.

#include <cstddef>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

namespace iad::rt {

template <class Signature>
class InplaceFunction;

template <class R, class... Args>
class InplaceFunction<R(Args...)> {
 public:
  static constexpr std::size_t kStorage = 6 * sizeof(void*);

  InplaceFunction() noexcept = default;

  template <class F, class D = std::decay_t<F>,
            class = std::enable_if_t<!std::is_same_v<D, InplaceFunction> &&
                                     std::is_invocable_r_v<R, D&, Args...>>>
  InplaceFunction(F&& f) noexcept {  // NOLINT: implicit, like std::function
    static_assert(sizeof(D) <= kStorage, "callable too large: capture by reference instead");
    static_assert(alignof(D) <= alignof(std::max_align_t), "callable over-aligned");
    static_assert(std::is_trivially_copyable_v<D> && std::is_trivially_destructible_v<D>,
                  "InplaceFunction holds trivially copyable callables only: capture references "
                  "or pointers, not owning objects");
    ::new (static_cast<void*>(storage_)) D(std::forward<F>(f));
    call_ = [](void* s, Args... args) -> R {
      return (*std::launder(static_cast<D*>(s)))(std::forward<Args>(args)...);
    };
  }

  explicit operator bool() const noexcept { return call_ != nullptr; }

  R operator()(Args... args) const { return call_(storage_, std::forward<Args>(args)...); }

 private:
  using Call = R (*)(void*, Args...);
  alignas(std::max_align_t) mutable unsigned char storage_[kStorage]{};
  Call call_{nullptr};
};

}  // namespace iad::rt
