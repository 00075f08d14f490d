// The names of the enums, spelled once (enum_names.hpp): to_string and from_string read the
// same table, every value has a distinct name, and unknown names are refused.
#include "iad/core/enum_names.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "iad/core/acceleration_limits.hpp"
#include "iad/core/safety_monitor.hpp"
#include "iad/core/velocity_controllers.hpp"
#include "iad/core/velocity_saturation.hpp"

namespace {

template <class E>
void round_trips(std::size_t count) {
  const auto names = iad::enum_names(E{});
  EXPECT_EQ(names.size(), count);
  std::set<std::string> seen;
  for (const auto& n : names) {
    EXPECT_STREQ(to_string(n.value), n.name);
    EXPECT_EQ(iad::from_string<E>(n.name), n.value) << n.name;
    EXPECT_TRUE(seen.insert(n.name).second) << n.name;
  }
  EXPECT_FALSE(iad::from_string<E>("bogus"));
  EXPECT_FALSE(iad::from_string<E>(""));
}

TEST(EnumNames, ToStringAndFromStringReadOneTable) {
  round_trips<iad::ControllerType>(3);
  round_trips<iad::SaturationShape>(4);
  round_trips<iad::AccelerationLimitMode>(4);
  round_trips<iad::StopFunction>(4);
}

TEST(EnumNames, TheConfigsSpelling) {
  // what configs/iad4.yaml and docs/config_reference.md use
  EXPECT_STREQ(to_string(iad::SaturationShape::Clamp), "clamp");
  EXPECT_STREQ(to_string(iad::ControllerType::ComputedTorque), "ct");
  EXPECT_EQ(iad::from_string<iad::AccelerationLimitMode>("smooth"),
            iad::AccelerationLimitMode::Smooth);
  EXPECT_EQ(iad::enum_choices<iad::ControllerType>(), "openloop, pid or ct");
  EXPECT_EQ(iad::enum_choices<iad::SaturationShape>(", "), "none, clamp, cubic, quintic");
  static_assert(iad::from_string<iad::StopFunction>("ss1") == iad::StopFunction::SS1);
}

}  // namespace
