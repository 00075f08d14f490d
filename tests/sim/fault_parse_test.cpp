// The --fault spec KIND@S[:D][/AXIS][=VALUE]: every form, every error, the defaults, and the
// table of kinds they come from.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "fixtures.hpp"
#include "iad/sim/faults.hpp"
#include "iad/sim/simulated_device.hpp"

namespace iad::sim {
namespace {

FaultEvent parsed(const std::string& spec) {
  auto e = parse_fault(spec);
  EXPECT_TRUE(e) << spec << ": " << (e ? "" : e.error().message);
  return e ? *e : FaultEvent{};
}

// the spec is refused, and the message names it and contains `expected`
void refused(const std::string& spec, const std::string& expected) {
  const auto e = parse_fault(spec);
  ASSERT_FALSE(e) << spec << " was accepted";
  EXPECT_EQ(e.error().code, ErrorCode::InvalidArgument) << spec;
  EXPECT_NE(e.error().message.find("--fault '" + spec + "'"), std::string::npos)
      << e.error().message;
  EXPECT_NE(e.error().message.find(expected), std::string::npos)
      << spec << ": " << e.error().message;
}

}  // namespace

TEST(FaultKinds, TheTableHasEveryKindOnceInOrder) {
  const auto kinds = list_fault_kinds();
  std::set<std::string_view> names;
  for (std::size_t j = 0; j < kinds.size(); ++j) {
    const FaultKindInfo& i = kinds[j];
    EXPECT_EQ(static_cast<std::size_t>(i.kind), j) << i.name;
    EXPECT_EQ(&fault_kind_info(i.kind), &i);
    EXPECT_EQ(to_string(i.kind), i.name);
    EXPECT_TRUE(names.insert(i.name).second) << "twice: " << i.name;
    EXPECT_FALSE(i.description.empty()) << i.name;
    EXPECT_EQ(i.takes_value, !i.unit.empty()) << i.name;
    if (i.takes_axis) {
      EXPECT_TRUE((i.default_axis >= 0 && i.default_axis < 4) ||
                  i.default_axis == FaultEvent::kEveryAxis)
          << i.name;
    }
    if (i.takes_value) {
      EXPECT_TRUE(std::isfinite(i.default_value)) << i.name;
      if (i.value_positive) {
        EXPECT_GT(i.default_value, 0.0) << i.name;
      }
    }
  }
  EXPECT_EQ(all_fault_kinds().size(), kinds.size());
}

TEST(FaultKinds, TheDocsListIsTheTable) {
  const std::string doc = iad::test::read_file(std::string(IAD_SOURCE_DIR) + "/docs/simulator.md");
  EXPECT_NE(doc.find(format_fault_kinds()), std::string::npos)
      << "docs/simulator.md must contain, verbatim:\n"
      << format_fault_kinds();
}

TEST(FaultSpec, KindAloneGivesTheTableDefaults) {
  for (const FaultKindInfo& i : list_fault_kinds()) {
    const FaultEvent e = parsed(std::string(i.name) + "@2.5");
    EXPECT_EQ(e.kind, i.kind);
    EXPECT_EQ(e.start, 2.5);
    EXPECT_EQ(e.duration, i.default_duration) << i.name;
    EXPECT_EQ(e.axis, i.takes_axis ? i.default_axis : FaultEvent::kDefaultAxis) << i.name;
    if (i.takes_value) {
      EXPECT_EQ(e.value, i.default_value) << i.name;
    } else {
      EXPECT_TRUE(std::isnan(e.value)) << i.name;
    }
  }
}

TEST(FaultSpec, DefaultsKeepTheBehaviourOfTheKindsWithoutOptions) {
  FaultEvent e = parsed("encoder-glitch@1");
  EXPECT_EQ(e.axis, 0);
  EXPECT_EQ(e.value, 0.1);
  EXPECT_LT(e.duration, 0.0);
  e = parsed("spike@1");
  EXPECT_EQ(e.axis, 0);
  EXPECT_EQ(e.value, 1e4);
  EXPECT_EQ(e.duration, 0.01);
  e = parsed("stuck-force@1");
  EXPECT_EQ(e.axis, FaultEvent::kEveryAxis);
  e = parsed("payload-add@1");
  EXPECT_EQ(e.value, PlantParams::kPayloadMax);
  e = parsed("current-limit@1");  // every drive at 30 %, as before AXIS and VALUE existed
  EXPECT_EQ(e.axis, FaultEvent::kEveryAxis);
  EXPECT_EQ(e.value, 0.3);
  EXPECT_LT(e.duration, 0.0);
  EXPECT_EQ(parsed("dropout@1").duration, 0.1);
  EXPECT_EQ(parsed("nan@1").duration, 0.02);
  EXPECT_EQ(parsed("overrun@1").duration, 0.05);
  EXPECT_LT(parsed("release@1").duration, 0.0);
  // an aggregate {kind, start, duration} gets the same defaults
  const FaultEvent a = with_defaults({FaultKind::EncoderGlitch, 1.0, -1.0});
  EXPECT_EQ(a.axis, 0);
  EXPECT_EQ(a.value, 0.1);
  EXPECT_EQ(with_defaults({FaultKind::StuckForce, 1.0, -1.0}).axis, FaultEvent::kEveryAxis);
  EXPECT_EQ(with_defaults({FaultKind::Nan, 1.0, 0.02}).axis, FaultEvent::kDefaultAxis);
}

TEST(FaultSpec, EveryForm) {
  FaultEvent e = parsed("spike@1:0.2");
  EXPECT_EQ(e.duration, 0.2);
  EXPECT_EQ(e.axis, 0);
  EXPECT_EQ(e.value, 1e4);
  e = parsed("spike@1/z");
  EXPECT_EQ(e.axis, 2);
  EXPECT_EQ(e.value, 1e4);
  EXPECT_EQ(e.duration, 0.01);
  e = parsed("spike@1=800");
  EXPECT_EQ(e.axis, 0);
  EXPECT_EQ(e.value, 800.0);
  e = parsed("current-limit@1/y");
  EXPECT_EQ(e.axis, 1);
  e = parsed("current-limit@1");
  EXPECT_EQ(e.axis, FaultEvent::kEveryAxis);
  e = parsed("spike@1/z=800");
  EXPECT_EQ(e.axis, 2);
  EXPECT_EQ(e.value, 800.0);
  e = parsed("spike@1:0.2=-800");
  EXPECT_EQ(e.duration, 0.2);
  EXPECT_EQ(e.value, -800.0);
  e = parsed("spike@1.5:0.25/theta=-3.5e1");
  EXPECT_EQ(e.kind, FaultKind::Spike);
  EXPECT_EQ(e.start, 1.5);
  EXPECT_EQ(e.duration, 0.25);
  EXPECT_EQ(e.axis, 3);
  EXPECT_EQ(e.value, -35.0);
  e = parsed("encoder-glitch@1/y=0.05");
  EXPECT_EQ(e.kind, FaultKind::EncoderGlitch);
  EXPECT_EQ(e.axis, 1);
  EXPECT_EQ(e.value, 0.05);
  EXPECT_LT(e.duration, 0.0);
  e = parsed("stuck-force@0:3/x");
  EXPECT_EQ(e.start, 0.0);
  EXPECT_EQ(e.duration, 3.0);
  EXPECT_EQ(e.axis, 0);
  EXPECT_TRUE(std::isnan(e.value));
  e = parsed("current-limit@5.9:0.5/z=0.25");
  EXPECT_EQ(e.kind, FaultKind::CurrentLimit);
  EXPECT_EQ(e.duration, 0.5);
  EXPECT_EQ(e.axis, 2);
  EXPECT_EQ(e.value, 0.25);
  e = parsed("payload-add@1=20");
  EXPECT_EQ(e.value, 20.0);
  EXPECT_EQ(e.axis, FaultEvent::kDefaultAxis);
  e = parsed("time-jump@1");
  EXPECT_EQ(e.duration, 0.0);  // one period
  EXPECT_EQ(e.value, 1.0);
  e = parsed("time-jump@1:0.5=0.25");
  EXPECT_EQ(e.duration, 0.5);
  EXPECT_EQ(e.value, 0.25);
  e = parsed("time-reverse@2");
  EXPECT_EQ(e.kind, FaultKind::TimeReverse);
  EXPECT_EQ(e.duration, 0.0);
  EXPECT_TRUE(std::isnan(e.value));
  EXPECT_EQ(parsed("time-reverse@2:0.02").duration, 0.02);
  EXPECT_EQ(parsed("nan@1e-3").start, 1e-3);
  EXPECT_EQ(parsed("nan@2.5:0.1").duration, 0.1);
}

TEST(FaultSpec, EveryErrorNamesTheSpecAndWhatWasExpected) {
  // the shape, the kind
  refused("spike", "expected KIND@S[:D][/AXIS][=VALUE]");
  refused("", "expected KIND@S");
  refused("bogus@1", "unknown fault 'bogus'");
  refused("bogus@1", "stuck-force");  // the list of kinds
  refused("@1", "unknown fault ''");
  // S
  for (const char* s : {"spike@", "spike@-1", "spike@x", "spike@nan", "spike@inf", "spike@1 ",
                        "spike@+1", "spike@1e999"}) {
    refused(s, "the start S must be a number of seconds >= 0");
  }
  // D
  for (const char* s : {"spike@1:", "spike@1:0", "spike@1:-0.1", "spike@1:abc", "spike@1:nan",
                        "spike@1:inf", "spike@1:-inf"}) {
    refused(s, "the duration D must be a number of seconds > 0");
  }
  refused("payload-add@1:2", "payload-add takes no duration");
  refused("payload-drop@1:0.5", "payload-drop takes no duration");
  // AXIS
  for (const char* s : {"spike@1/w", "spike@1/X", "spike@1/", "spike@1/0", "spike@1/x:0.1",
                        "encoder-glitch@1/thetas", "stuck-force@1/all"}) {
    refused(s, "the axis must be x, y, z or theta");
  }
  for (const char* s : {"dropout@1/x", "nan@1/y", "payload-add@1/z", "payload-drop@1/x",
                        "overrun@1/x", "release@1/theta", "time-jump@1/x", "time-reverse@1/x"}) {
    refused(s, "takes no /AXIS (only spike, stuck-force, encoder-glitch and current-limit do)");
  }
  // VALUE
  for (const char* s : {"spike@1=", "spike@1=abc", "spike@1=nan", "spike@1=inf", "spike@1=-inf",
                        "spike@1=1e999", "spike@1=5/x", "spike@1=1N", "encoder-glitch@1/y=0,05"}) {
    refused(s, "the value must be a finite number");
  }
  refused("payload-add@1=0", "the value must be > 0 kg");
  refused("payload-add@1=-5", "the value must be > 0 kg");
  refused("time-jump@1=0", "the value must be > 0 s");
  refused("time-jump@1=-0.5", "the value must be > 0 s");
  refused("time-jump@1:0.1=inf", "the value must be a finite number [s]");
  refused("current-limit@1/z=0", "the value must be > 0");
  for (const char* s :
       {"dropout@1=3", "nan@1=1", "stuck-force@1/x=3", "payload-drop@1=3", "overrun@1:0.1=2",
        "release@1=1", "time-reverse@1=1", "time-reverse@1:0.1=-0.002"}) {
    refused(s,
            "takes no =VALUE (only spike, encoder-glitch, current-limit, payload-add and "
            "time-jump do)");
  }
}

}  // namespace iad::sim
