// The Net F/T link through a faulty network: a proxy on loopback (rdt_proxy.hpp) between the
// client and the RDT emulator (a process) drops, corrupts, duplicates, reorders and delays
// records, from a seeded RNG, and logs what it did to each; the client's counts must say the
// same, and no record it uses may be other than the emulator sent (RDT has no checksum: the
// status word, the sequence and the range and rate checks are what catch a corruption).
// rdt_faults_run_test.cpp runs the whole loop through it. Bounded loops only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <fstream>

#include "hardware_rig.hpp"
#include "iad/device/netft_client.hpp"
#include "rdt_proxy.hpp"
#include "realtime.hpp"

namespace {

using iad::device::NetftClient;
using iad::test::RdtEvent;
using iad::test::RdtFaults;
using iad::test::RdtProxy;
using iad::test::Tally;
using iad::test::tally;

using Wrench = std::array<double, 6>;
// the emulator's constant wrench: whole counts at 1e6 counts per N and per N·m, so that each
// component arrives exactly
const Wrench kWrench{12.5, -3.25, 40.0, 0.5, -0.25, 1.75};
// from the first record (--force-after 0): the link alone, no tare to wait for
const std::vector<std::string> kConstant{"--noise",
                                         "0",
                                         "--force-after",
                                         "0",
                                         "--force",
                                         "12.5,-3.25,40,0.5,-0.25,1.75",
                                         "--counts-per-force",
                                         "1000000",
                                         "--counts-per-torque",
                                         "1000000"};

/// The emulator, the proxy in front of it, and the client of the proxy, polled every 0.5 ms by
/// run() (more often than records come, so that each accepted one is seen) on the test's thread,
/// which plays the loop: under SCHED_FIFO meanwhile where granted (realtime.hpp), as the loop of
/// `iadctl run --realtime` is: the link is under test, not this machine's scheduler.
struct Chain {
  iad::test::FifoScope fifo{iad::test::kPollerPriority};
  Emulator sensor;
  RdtProxy proxy;
  std::optional<NetftClient> client;
  Clock::time_point t0{Clock::now()};
  double max_age{0.0};  // the oldest the newest sample was at a poll (since reset_age())

  Chain(const std::vector<std::string>& args, std::uint64_t seed)
      : sensor("netft", args), proxy(sensor.port, seed) {
    iad::device::NetftParams p;
    p.port = proxy.port();
    p.scale = {1e6, 1e6};
    auto c = NetftClient::create(p, now());
    if (c) client.emplace(std::move(*c));
  }
  bool up() const { return sensor.port > 0 && proxy.port() > 0 && client.has_value(); }
  double now() const { return seconds_since(t0); }
  void reset_age() { max_age = 0.0; }
  /// Polls for `seconds`; on_accept() after each poll that accepted a record.
  template <class F>
  void run(double seconds, F on_accept) {
    const double end = now() + seconds;
    while (now() < end) {
      const auto before = client->health().accepted;
      client->poll(now());
      if (client->health().accepted != before) on_accept();
      if (client->has_sample()) max_age = std::max(max_age, client->sample_age(now()));
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }
  void run(double seconds) {
    run(seconds, [] {});
  }
  /// Stops the records to the client (the proxy drops them all) and reads, for `drain` s, what
  /// is in flight: afterwards the proxy's log up to its last record not dropped is what the
  /// client got. max_age stays what it was before.
  void freeze(double drain = 0.02) {
    const double age = max_age;
    proxy.set_faults({.drop = 1.0});
    run(drain);
    max_age = age;
  }
  const iad::device::LinkHealth& health() const { return client->health(); }
};

void print(const char* what, const Tally& t, const Chain& c) {
  const auto& h = c.health();
  std::printf(
      "%s: proxy %llu records, %llu dropped, %llu duplicated, %llu reordered, %llu corrupted; "
      "client %llu received, %llu accepted, %llu lost, %llu stale, %llu bad status, %llu "
      "implausible, %llu malformed; newest sample at most %.1f ms old\n",
      what, (unsigned long long)t.records, (unsigned long long)t.dropped,
      (unsigned long long)t.duplicated, (unsigned long long)t.reordered,
      (unsigned long long)t.corrupted, (unsigned long long)h.received,
      (unsigned long long)h.accepted, (unsigned long long)h.lost, (unsigned long long)h.stale,
      (unsigned long long)h.bad_status, (unsigned long long)h.implausible,
      (unsigned long long)h.malformed, 1e3 * c.max_age);
}

/// Counts every accepted wrench that is not the emulator's.
struct ExactWrench {
  const Chain& c;
  std::uint64_t checked{0}, wrong{0};
  double worst{0.0};  // the largest error of a component [N, N·m]
  void operator()() {
    ++checked;
    const Wrench& w = c.client->wrench();
    double e = 0.0;
    for (std::size_t i = 0; i < 6; ++i)
      e = std::max(e, std::fabs(w[i] - kWrench[i]));
    if (e != 0.0) ++wrong;
    worst = std::max(worst, e);
  }
};

// 10 % of the records dropped: `lost` is exactly the number dropped between the first and the
// last record the client got, nothing else is counted, and the force is the emulator's
TEST(RdtFaults, DroppedRecordsAreCountedLostAndTheForceStaysRight) {
  Chain c(kConstant, 11);
  ASSERT_TRUE(c.up()) << c.sensor.process.output();
  ExactWrench exact{c};
  c.run(0.3, std::ref(exact));
  ASSERT_GE(c.health().accepted, 100u) << "no stream through the proxy";
  c.reset_age();
  c.proxy.set_faults({.drop = 0.1});
  c.run(2.0, std::ref(exact));
  for (int k = 0; k < 80 && exact.checked <= 1000; ++k)  // a loaded machine polls less often
    c.run(0.1, std::ref(exact));
  c.freeze();
  const Tally t = tally(c.proxy.events());
  print("drop 10 %", t, c);
  EXPECT_GT(t.dropped_inside, 100u);
  EXPECT_EQ(c.health().lost, t.dropped_inside);
  EXPECT_EQ(c.health().received, t.forwarded);
  EXPECT_EQ(c.health().accepted, t.forwarded);
  EXPECT_EQ(c.health().stale, 0u);
  EXPECT_EQ(c.health().implausible, 0u);
  EXPECT_EQ(c.health().restarts, 1u);
  EXPECT_EQ(exact.wrong, 0u);
  EXPECT_GT(exact.checked, 1000u);
}

// duplicates and adjacent swaps, on a ramp (Fx 0.1 N more each ms): every duplicate and every
// record that comes after its successor is stale, none is lost in the end (a late record takes
// its gap back), and the force used never goes back
TEST(RdtFaults, DuplicatedAndReorderedRecordsAreStaleAndNeverUsed) {
  const std::string ramp = out_path("ramp");
  {
    std::ofstream f(ramp);
    f << "time,x_force,y_force,z_force,theta_force\n";
    for (int k = 0; k < 4000; ++k)
      f << k * 0.001 << "," << k * 0.1 << ",0,0,0\n";
  }
  Chain c({"--noise", "0", "--force-log", ramp, "--counts-per-force", "1000000"}, 12);
  ASSERT_TRUE(c.up()) << c.sensor.process.output();
  double newest = -1.0;
  std::uint64_t backwards = 0;
  const auto never_back = [&] {
    const double x = c.client->force()[0];
    if (x < newest) ++backwards;
    newest = std::max(newest, x);
  };
  c.run(0.3, never_back);
  ASSERT_GE(c.health().accepted, 100u);
  c.proxy.set_faults({.duplicate = 0.1, .reorder = 0.1});
  c.run(2.0, never_back);
  c.proxy.set_faults({});  // the last held record goes after its successor
  c.run(0.05, never_back);
  c.freeze();
  const Tally t = tally(c.proxy.events());
  print("duplicate 10 %, reorder 10 %", t, c);
  EXPECT_GT(t.duplicated, 100u);
  EXPECT_GT(t.reordered, 100u);
  EXPECT_EQ(backwards, 0u) << "an older record was used";
  EXPECT_EQ(c.health().stale, t.duplicated + t.reordered);
  EXPECT_EQ(c.health().lost, 0u);
  EXPECT_EQ(c.health().received, t.forwarded + t.duplicated);
  EXPECT_EQ(c.health().accepted, t.forwarded - t.reordered);
  EXPECT_EQ(c.health().implausible, 0u);
  EXPECT_GT(newest, 200.0) << "the ramp went on";
}

// 5 % of the records get one of their 7 highest bits flipped, in any word: at 1e6 counts per N
// that is 33.5 N or more on a force, beyond the rate check's 12 N between records (22 N, 32 N
// after one or two not used), so each is caught, and by the rule the sequence, status and
// range give: a status bit is a bad status; a sequence bit costs its record (lost) and is held
// and refuted (implausible), or, bit 31, reads as older (stale); a force bit is implausible;
// ft_sequence is not used. The force used is always the emulator's.
TEST(RdtFaults, EveryCorruptionOfAHighBitIsCaughtWhereItHit) {
  Chain c(kConstant, 13);
  ASSERT_TRUE(c.up()) << c.sensor.process.output();
  ExactWrench exact{c};
  c.run(0.3, std::ref(exact));
  ASSERT_GE(c.health().accepted, 100u);
  c.proxy.set_faults({.corrupt = 0.05, .corrupt_low_bit = 25});
  c.run(3.0, std::ref(exact));
  c.proxy.set_faults({});
  c.run(0.05, std::ref(exact));
  c.freeze();
  const Tally t = tally(c.proxy.events());
  print("corrupt 5 %, bits 25 to 31", t, c);
  const std::uint64_t sequence = t.words(0, 0), sequence31 = t.words(0, 0, 31, 31),
                      status = t.words(2, 2), force = t.words(3, 8), ft = t.words(1, 1);
  std::printf(
      "  corrupted: rdt_sequence %llu (bit 31: %llu), ft_sequence %llu, status %llu, "
      "forces %llu\n",
      (unsigned long long)sequence, (unsigned long long)sequence31, (unsigned long long)ft,
      (unsigned long long)status, (unsigned long long)force);
  EXPECT_GT(t.corrupted, 100u);
  EXPECT_EQ(exact.wrong, 0u) << "a corrupted wrench was used; worst error " << exact.worst;
  EXPECT_EQ(c.health().bad_status, status);
  EXPECT_EQ(c.health().implausible, force + (sequence - sequence31));
  EXPECT_EQ(c.health().stale, sequence31);
  EXPECT_EQ(c.health().lost, sequence);
  EXPECT_EQ(c.health().malformed, 0u);
  EXPECT_EQ(c.health().accepted, t.forwarded - status - force - sequence);
}

// 5 % of the records get any one bit flipped: what passes is a flip too small for the checks
// (a force bit below 24, at most 8.4 N, or bit 24 after a record not used), ft_sequence, or a
// low sequence bit (a jump of at most 8, which costs that many records' time); nothing that
// passes is 33.5 N (bit 25) off. Every status flip is a bad status unless its record was made
// stale by a sequence flip before it
TEST(RdtFaults, AnyBitCorruptionPassesOnlyBelowTheRateBound) {
  Chain c(kConstant, 14);
  ASSERT_TRUE(c.up()) << c.sensor.process.output();
  ExactWrench exact{c};
  c.run(0.3, std::ref(exact));
  ASSERT_GE(c.health().accepted, 100u);
  c.proxy.set_faults({.corrupt = 0.05});
  c.run(3.0, std::ref(exact));
  c.proxy.set_faults({});
  c.run(0.05, std::ref(exact));
  c.freeze();
  const Tally t = tally(c.proxy.events());
  print("corrupt 5 %, any bit", t, c);
  const std::uint64_t status = t.words(2, 2), low_sequence = t.words(0, 0, 0, 3),
                      small_force = t.words(3, 8, 0, 23);
  std::printf(
      "  corrupted: force bits 0 to 23 %llu (%.0f %% of all), %llu of the accepted "
      "wrenches seen were not the emulator's, the worst by %.3f N\n",
      (unsigned long long)small_force,
      100.0 * static_cast<double>(small_force) / static_cast<double>(t.corrupted),
      (unsigned long long)exact.wrong, exact.worst);
  EXPECT_GT(t.corrupted, 100u);
  EXPECT_LT(exact.worst, 33.554432) << "a flip of bit 25 or above was used";
  EXPECT_GT(exact.wrong, 0u) << "small flips pass: RDT has no checksum";
  EXPECT_LE(c.health().bad_status, status);
  EXPECT_GE(c.health().bad_status + 8 * low_sequence, status);
  EXPECT_GE(c.health().lost, t.words(0, 0)) << "each sequence flip costs its record";
}

// the link's latency steps from 0 to 40 ms: no record comes for 40 ms and the newest sample ages
// past input.force_age_max (20 ms); the constant latency after that is not seen (RDT carries no
// time); back to 0 the 40 held records come at once, all used in order. Then 70 ms: longer than
// restart_after, the client asks for the stream again and takes the first record it gets
TEST(RdtFaults, ADelayIsSeenAsAnAgeingSampleAndBurstsAreUsedInOrder) {
  Chain c(kConstant, 15);
  ASSERT_TRUE(c.up()) << c.sensor.process.output();
  ExactWrench exact{c};
  c.run(0.3, std::ref(exact));
  ASSERT_GE(c.health().accepted, 100u);
  c.reset_age();
  c.run(0.3, std::ref(exact));
  const double clean = c.max_age;
  c.reset_age();
  c.proxy.set_faults({.delay = 0.04});
  c.run(0.1, std::ref(exact));
  const double onset = c.max_age;
  c.reset_age();
  c.run(0.3, std::ref(exact));
  const double delayed = c.max_age;
  c.reset_age();
  const auto before = c.health().accepted;
  c.proxy.set_faults({});
  c.run(0.1, std::ref(exact));
  const double burst = c.max_age;
  std::printf(
      "delay: the newest sample at most %.1f ms old without, %.1f ms at the step to 40 "
      "ms, %.1f ms while it lasts, %.1f ms at the step back; %llu records in 0.1 s "
      "after it\n",
      1e3 * clean, 1e3 * onset, 1e3 * delayed, 1e3 * burst,
      (unsigned long long)(c.health().accepted - before));
  EXPECT_LT(clean, 0.02);
  EXPECT_GT(onset, 0.035);
  EXPECT_LT(onset, 0.05 + 0.01);
  EXPECT_EQ(c.health().restarts, 1u) << "40 ms is shorter than restart_after";
  EXPECT_GT(c.health().accepted - before, 120u) << "the burst of 40 and 100 more";
  // longer than restart_after
  c.proxy.set_faults({.delay = 0.07});
  c.run(0.3, std::ref(exact));
  EXPECT_EQ(c.health().restarts, 2u);
  c.freeze(0.1);  // the 70 ms still in the delay line
  const Tally t = tally(c.proxy.events());
  print("delay 0, 40, 0, 70 ms", t, c);
  EXPECT_EQ(c.health().lost, 0u);
  EXPECT_EQ(c.health().stale, 0u);
  EXPECT_EQ(c.health().accepted, t.forwarded);
  EXPECT_EQ(exact.wrong, 0u);
}

}  // namespace
