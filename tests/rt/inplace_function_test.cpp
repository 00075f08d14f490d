// InplaceFunction: inline storage of small, trivially copyable callables, no allocation.
#include <gtest/gtest.h>

#include "iad/rt/inplace_function.hpp"
#include "no_alloc.hpp"

using iad::rt::InplaceFunction;

namespace {
int twice(int v) {
  return 2 * v;
}
}  // namespace

TEST(InplaceFunction, EmptyIsNotSet) {
  InplaceFunction<void()> f;
  EXPECT_FALSE(f);
}

TEST(InplaceFunction, CallsLambdasWithReferenceCapturesAndFunctionPointers) {
  int calls = 0;
  long sum = 0;
  InplaceFunction<void(int)> f = [&calls, &sum](int missed) {
    ++calls;
    sum += missed;
  };
  ASSERT_TRUE(f);
  f(2);
  f(3);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(sum, 5);

  InplaceFunction<int(int)> g = twice;
  EXPECT_EQ(g(21), 42);
  InplaceFunction<std::size_t()> h = [] { return std::size_t{7}; };
  EXPECT_EQ(h(), 7u);
}

TEST(InplaceFunction, CopiesCallTheSameTarget) {
  int calls = 0;
  InplaceFunction<void()> f = [&calls] { ++calls; };
  const InplaceFunction<void()> copy = f;
  f();
  copy();
  EXPECT_EQ(calls, 2);
}

TEST(InplaceFunction, ConstructionAndCallDoNotAllocate) {
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;
  iad::test::AllocationCounter counter;
  // five references: more than std::function keeps inline
  InplaceFunction<void()> f = [&a, &b, &c, &counter, p = &a] {
    a += 1.0;
    b += 2.0;
    c += 3.0;
    *p += static_cast<double>(counter.count());
  };
  for (int i = 0; i < 1000; ++i)
    f();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_DOUBLE_EQ(b, 2000.0);
}
