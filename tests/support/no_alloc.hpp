#pragma once
/// Counts heap allocations made by the current thread (malloc, calloc, realloc, operator new).
///
/// Usage (Drake's LimitMalloc pattern):
///   controller.step(frame);            // warm up
///   { iad::test::AllocationCounter c; for (...) controller.step(frame); EXPECT_EQ(c.count(), 0); }
/// Linked into every test executable by tests/support/no_alloc.cpp.

#include <cstddef>

namespace iad::test {

/// Allocations by this thread since the program started.
std::size_t allocations_so_far() noexcept;

/// True when the counting covers malloc itself (not only operator new): false under ASan.
bool counts_malloc() noexcept;

class AllocationCounter {
 public:
  AllocationCounter() noexcept : start_(allocations_so_far()) {}
  std::size_t count() const noexcept { return allocations_so_far() - start_; }

 private:
  std::size_t start_;
};

}  // namespace iad::test
