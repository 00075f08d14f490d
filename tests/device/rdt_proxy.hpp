#pragma once
// A UDP proxy on loopback between a Net F/T client and an RDT server (the emulator), for the
// fault tests: it listens on an ephemeral port of 127.0.0.1 (the client's "sensor"), forwards
// the client's requests to the server and the server's records back, and does to each record
// what its faults say, drawn from a seeded RNG in the order the records come:
//
//   drop       the record is not sent on
//   corrupt    bits of it are flipped (RDT has no checksum): a random bit, from corrupt_low_bit
//              to 31, of a random one of its 9 big-endian words allowed by corrupt_words
//              (0 rdt_sequence, 1 ft_sequence, 2 status, 3..8 Fx Fy Fz Tx Ty Tz)
//   duplicate  it is sent twice
//   reorder    it is held and sent after the next record (an adjacent swap)
//   delay      every record is held `delay` seconds, order kept (a delay line: a delay that
//              grows leaves a gap, one that shrinks a burst)
//
// It is a thread of the test (ppoll with 1 ms timeouts, under SCHED_FIFO where granted: it
// stands for the network, realtime.hpp; the destructor stops and joins it) and
// it logs, per record, the true sequence and counts and what it did, for the test to compare
// with what the client counted. Not RT code: it allocates.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include "iad/device/netft_rdt.hpp"
#include "realtime.hpp"

namespace iad::test {

namespace rdt = iad::device::rdt;

struct RdtFaults {
  double drop{0.0};                    ///< probability a record is dropped
  double corrupt{0.0};                 ///< probability a record has a bit flipped
  double duplicate{0.0};               ///< probability a record is sent twice
  double reorder{0.0};                 ///< probability a record is swapped with the next
  double delay{0.0};                   ///< seconds every record is held
  int corrupt_low_bit{0};              ///< lowest bit of a word a corruption flips (0..31)
  std::uint16_t corrupt_words{0x1FF};  ///< words a corruption may hit (bit w: word w)
};

/// What the proxy did to one record from the server.
struct RdtEvent {
  std::uint32_t sequence{0};             ///< its true rdt_sequence
  std::array<std::int32_t, 6> counts{};  ///< its true counts
  bool dropped{false}, duplicated{false}, reordered{false};
  int corrupt_word{-1};  ///< the word a bit was flipped in (-1: none)
  int corrupt_bit{-1};   ///< and the bit (31: the word's most significant)
};

class RdtProxy {
 public:
  /// Forwards to 127.0.0.1:server_port. port() is 0 when a socket could not be made.
  RdtProxy(int server_port, std::uint64_t seed, RdtFaults faults = {})
      : faults_(faults), rng_(seed) {
    client_fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    server_fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (bind(client_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return;
    socklen_t len = sizeof a;
    getsockname(client_fd_, reinterpret_cast<sockaddr*>(&a), &len);
    sockaddr_in s{};
    s.sin_family = AF_INET;
    s.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    s.sin_port = htons(static_cast<std::uint16_t>(server_port));
    if (connect(server_fd_, reinterpret_cast<sockaddr*>(&s), sizeof s) != 0) return;
    port_ = ntohs(a.sin_port);
    events_.reserve(1 << 16);
    thread_ = std::thread([this] { run(); });
  }
  RdtProxy(const RdtProxy&) = delete;
  RdtProxy& operator=(const RdtProxy&) = delete;
  ~RdtProxy() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    close(client_fd_);
    close(server_fd_);
  }

  int port() const { return port_; }
  void set_faults(const RdtFaults& f) {
    std::lock_guard<std::mutex> l(mutex_);
    faults_ = f;
  }
  /// Every record from the server so far, in the order it came.
  std::vector<RdtEvent> events() const {
    std::lock_guard<std::mutex> l(mutex_);
    return events_;
  }
  std::size_t records() const {
    std::lock_guard<std::mutex> l(mutex_);
    return events_.size();
  }
  std::uint64_t requests() const { return requests_; }

 private:
  using Clock = std::chrono::steady_clock;
  using Bytes = std::array<std::uint8_t, rdt::kRecordSize>;
  struct Pending {
    Clock::time_point due;
    std::vector<std::uint8_t> bytes;
  };

  void run() {
    (void)fifo_thread(kEmulatorPriority);  // the network, not a share of a loaded machine
    std::array<std::uint8_t, 512> buf{};
    while (!stop_) {
      // wake for the next record due, a datagram, or 1 ms (to see stop_)
      auto wait = std::chrono::nanoseconds(std::chrono::milliseconds(1));
      if (!line_.empty()) {
        wait = std::clamp(
            std::chrono::duration_cast<std::chrono::nanoseconds>(line_.front().due - Clock::now()),
            std::chrono::nanoseconds(0), wait);
      }
      const timespec ts{0, static_cast<long>(wait.count())};
      std::array<pollfd, 2> p{pollfd{client_fd_, POLLIN, 0}, pollfd{server_fd_, POLLIN, 0}};
      (void)ppoll(p.data(), p.size(), &ts, nullptr);
      // the client's requests go to the server unchanged
      for (int k = 0; k < 64; ++k) {
        socklen_t len = sizeof client_;
        sockaddr_in from{};
        const ssize_t n = recvfrom(client_fd_, buf.data(), buf.size(), 0,
                                   reinterpret_cast<sockaddr*>(&from), &len);
        if (n < 0) break;
        client_ = from;
        has_client_ = true;
        ++requests_;
        (void)send(server_fd_, buf.data(), static_cast<std::size_t>(n), 0);
      }
      // the server's records, through the faults
      for (int k = 0; k < 256; ++k) {
        const ssize_t n = recv(server_fd_, buf.data(), buf.size(), 0);
        if (n < 0) break;
        if (static_cast<std::size_t>(n) != rdt::kRecordSize) {  // not a record: as it is
          enqueue(std::vector<std::uint8_t>(buf.begin(), buf.begin() + n));
          continue;
        }
        Bytes b{};
        std::copy(buf.begin(), buf.begin() + n, b.begin());
        on_record(b);
      }
      // a held record the stream did not follow within 20 ms goes on unswapped
      if (held_ && Clock::now() - held_since_ > std::chrono::milliseconds(20)) {
        for (auto& h : *held_)
          enqueue(std::move(h));
        held_.reset();
        std::lock_guard<std::mutex> l(mutex_);
        events_[held_event_].reordered = false;
      }
      // what is due
      while (!line_.empty() && line_.front().due <= Clock::now()) {
        if (has_client_) {
          (void)sendto(client_fd_, line_.front().bytes.data(), line_.front().bytes.size(), 0,
                       reinterpret_cast<const sockaddr*>(&client_), sizeof client_);
        }
        line_.pop_front();
      }
    }
  }

  void on_record(Bytes b) {
    RdtFaults f;
    {
      std::lock_guard<std::mutex> l(mutex_);
      f = faults_;
    }
    RdtEvent e;
    const auto r = rdt::decode_record(b);
    e.sequence = r->rdt_sequence;
    e.counts = r->counts;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // every draw is made for every record, so that the faults of record k depend on the seed
    // and k only, not on which faults are on
    const double d_drop = u(rng_), d_corrupt = u(rng_), d_dup = u(rng_), d_reorder = u(rng_);
    const auto d_word = rng_(), d_bit = rng_();
    e.dropped = d_drop < f.drop;
    if (!e.dropped && d_corrupt < f.corrupt && (f.corrupt_words & 0x1FF) != 0) {
      std::array<int, 9> allowed{};
      int count = 0;
      for (int w = 0; w < 9; ++w)
        if (f.corrupt_words & (1u << w)) allowed[static_cast<std::size_t>(count++)] = w;
      e.corrupt_word = allowed[static_cast<std::size_t>(d_word % static_cast<unsigned>(count))];
      const int low = std::clamp(f.corrupt_low_bit, 0, 31);
      e.corrupt_bit = low + static_cast<int>(d_bit % static_cast<unsigned>(32 - low));
      // big-endian: bit 31 is in the word's first byte
      b[static_cast<std::size_t>(4 * e.corrupt_word + 3 - e.corrupt_bit / 8)] ^=
          static_cast<std::uint8_t>(1u << (e.corrupt_bit % 8));
    }
    e.duplicated = !e.dropped && d_dup < f.duplicate;
    e.reordered = !e.dropped && !held_ && d_reorder < f.reorder;
    std::size_t index = 0;
    {
      std::lock_guard<std::mutex> l(mutex_);
      index = events_.size();
      events_.push_back(e);
    }
    if (e.dropped) return;
    std::vector<std::vector<std::uint8_t>> copies(e.duplicated ? 2 : 1,
                                                  std::vector<std::uint8_t>(b.begin(), b.end()));
    if (e.reordered) {
      held_ = std::move(copies);
      held_since_ = Clock::now();
      held_event_ = index;
      return;
    }
    for (auto& c : copies)
      enqueue(std::move(c), f.delay);
    if (held_) {  // the record held for this one goes after it
      for (auto& h : *held_)
        enqueue(std::move(h), f.delay);
      held_.reset();
    }
  }

  void enqueue(std::vector<std::uint8_t> bytes, double delay = 0.0) {
    auto due = Clock::now() +
               std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(delay));
    if (!line_.empty() && due < line_.back().due) due = line_.back().due;  // order kept
    line_.push_back({due, std::move(bytes)});
  }

  int client_fd_{-1}, server_fd_{-1};
  int port_{0};
  sockaddr_in client_{};
  bool has_client_{false};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> requests_{0};
  mutable std::mutex mutex_;
  RdtFaults faults_;
  std::vector<RdtEvent> events_;
  std::mt19937_64 rng_;
  std::deque<Pending> line_;
  std::optional<std::vector<std::vector<std::uint8_t>>> held_;
  Clock::time_point held_since_{};
  std::size_t held_event_{0};
  std::thread thread_;
};

/// What the proxy did, summed over its log.
struct Tally {
  std::uint64_t records{0}, forwarded{0}, dropped{0}, dropped_inside{0}, duplicated{0},
      reordered{0}, corrupted{0};
  std::array<std::array<std::uint64_t, 32>, 9> at{};  // corruptions by word and bit
  std::uint64_t words(int from, int to, int bit_from = 0, int bit_to = 31) const {
    std::uint64_t n = 0;
    for (int w = from; w <= to; ++w)
      for (int b = bit_from; b <= bit_to; ++b)
        n += at[static_cast<std::size_t>(w)][static_cast<std::size_t>(b)];
    return n;
  }
};

inline Tally tally(const std::vector<RdtEvent>& ev) {
  Tally t;
  t.records = ev.size();
  std::size_t first = ev.size(), last = 0;
  for (std::size_t k = 0; k < ev.size(); ++k) {
    if (ev[k].dropped) continue;
    first = std::min(first, k);
    last = k;
  }
  for (std::size_t k = 0; k < ev.size(); ++k) {
    const auto& e = ev[k];
    if (e.dropped) {
      ++t.dropped;
      if (k > first && k < last) ++t.dropped_inside;  // a gap the client can see
      continue;
    }
    ++t.forwarded;
    t.duplicated += e.duplicated;
    t.reordered += e.reordered;
    if (e.corrupt_word >= 0) {
      ++t.corrupted;
      ++t.at[static_cast<std::size_t>(e.corrupt_word)][static_cast<std::size_t>(e.corrupt_bit)];
    }
  }
  return t;
}

}  // namespace iad::test
