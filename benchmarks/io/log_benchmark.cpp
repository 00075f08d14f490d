// The log writer: rows of a simulate log (63 columns of the 4-axis device) written to
// /dev/null, by io::LogWriter (shortest round-trip numbers, buffered) beside the writer it
// replaced (every value with snprintf "%.17g", written cell by cell), in the same run.
//   build/benchmarks/io/io_benchmark
// Counter rows_per_s; a 120 s log is 60000 rows.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "iad/io/csv_log.hpp"
#include "iad/io/files.hpp"

namespace {

constexpr std::size_t kColumns = 63;

/// Rows like a simulate log's: measured and desired values, small whole numbers (flags,
/// modes) and zeros, in the proportions of the 4-axis log.
std::vector<std::vector<double>> rows(std::size_t n) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> value(0.0, 1.0);
  std::vector<std::vector<double>> out(n, std::vector<double>(kColumns));
  for (std::size_t k = 0; k < n; ++k) {
    out[k][0] = 0.002 * static_cast<double>(k);
    for (std::size_t c = 1; c < kColumns; ++c) {
      out[k][c] = c % 15 == 14 || c % 15 == 0 ? 0.0 : value(rng);  // the brake and stop columns
    }
  }
  return out;
}

std::vector<std::string> names() {
  std::vector<std::string> n;
  for (std::size_t c = 0; c < kColumns; ++c) {
    std::string name = std::to_string(c);
    name.insert(0, 1, 'c');
    n.push_back(std::move(name));
  }
  return n;
}

void BM_LogWriter(benchmark::State& state) {
  const auto in = rows(4096);
  auto w = *iad::io::LogWriter::open("/dev/null", names());
  std::size_t k = 0;
  for (auto _ : state) {
    w.row(in[k]);
    if (++k == in.size()) k = 0;
  }
  state.counters["rows_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// the previous writer, for comparison: snprintf("%.17g") and a write per cell
void BM_PreviousWriter(benchmark::State& state) {
  const auto in = rows(4096);
  std::FILE* f = std::fopen("/dev/null", "w");
  std::size_t k = 0;
  char buf[32];
  for (auto _ : state) {
    for (std::size_t i = 0; i < kColumns; ++i) {
      const int n = std::snprintf(buf, sizeof buf, "%.17g", in[k][i]);
      std::fwrite(buf, 1, static_cast<std::size_t>(n), f);
      std::fputc(i + 1 < kColumns ? ',' : '\n', f);
    }
    if (++k == in.size()) k = 0;
  }
  std::fclose(f);
  state.counters["rows_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// the reader: the same rows as text, parsed row by row (LogReader over memory), for the time an
// 8-hour log (14.4 million rows) takes to read
void BM_LogReader(benchmark::State& state) {
  const auto in = rows(4096);
  const std::string path = "/tmp/iadctl_log_benchmark.csv";
  {
    auto w = *iad::io::LogWriter::open(path, names());
    for (const auto& r : in)
      w.row(r);
    (void)w.close();
  }
  const auto text = iad::io::read_bounded(path, iad::io::kLogMaxBytes, "log");
  std::remove(path.c_str());
  std::vector<double> row(kColumns);
  std::size_t total = 0;
  for (auto _ : state) {
    auto r = *iad::io::LogReader::from_text(*text, "bench");
    while (*r.next(row))
      benchmark::DoNotOptimize(row.data());
    total += in.size();
  }
  state.counters["rows_per_s"] =
      benchmark::Counter(static_cast<double>(total), benchmark::Counter::kIsRate);
  state.counters["bytes_per_row"] =
      static_cast<double>(text->size()) / static_cast<double>(in.size());
}

}  // namespace

BENCHMARK(BM_LogWriter);
BENCHMARK(BM_PreviousWriter);
BENCHMARK(BM_LogReader);

BENCHMARK_MAIN();
