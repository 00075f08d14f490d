#pragma once
/// CSV logs in the format of docs/log_format.md: one header row, then one row per control
/// period; the columns of the log schema (iad/core/log_schema.hpp), by name, in any order.
/// Readers take columns by name and read as a stream: a log of a whole shift costs the memory
/// of the columns kept, not of the file.
///
/// Not RT code. Errors name the file, the line and the column.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "iad/core/expected.hpp"
#include "iad/io/files.hpp"

namespace iad::io {

/// A log read into memory, column by column.
class LogTable {
 public:
  LogTable() = default;
  LogTable(std::string source, std::vector<std::string> names);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& names() const { return names_; }
  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }
  bool has(std::string_view name) const { return index(name) >= 0; }
  /// Column index, or -1 when absent.
  int index(std::string_view name) const;
  /// The column by name; the caller checks has() or uses require().
  const std::vector<double>& column(std::string_view name) const;
  const std::vector<double>& column(int i) const { return columns_[i]; }
  std::vector<double>& column(int i) { return columns_[i]; }

  /// An error naming the first absent column and the file, or success.
  Expected<void> require(std::span<const std::string> names) const;

  void add_row(std::span<const double> values);

 private:
  std::string source_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
};

struct ReadOptions {
  /// Columns that must be present (checked after the header is read).
  std::vector<std::string> required;
  /// When > 0: the time step must equal this period within period_tolerance (relative).
  double period{0.0};
  double period_tolerance{0.05};
  /// Rows must have strictly increasing `time` (when the column exists).
  bool time_increasing{true};
  /// read_log only: when not empty, the table keeps these columns (and the required ones) and
  /// drops the others after checking them.
  std::vector<std::string> keep{};
};

/// A log read row by row: the header at open(), then next() until it returns false. Every
/// check of read_log is made as the rows come (a malformed row is an error when it is reached).
class LogReader {
 public:
  static Expected<LogReader> open(const std::filesystem::path& path,
                                  const ReadOptions& options = {});
  /// Over text in memory; `source` names it in messages.
  static Expected<LogReader> from_text(std::string text, std::string source,
                                       const ReadOptions& options = {});
  LogReader(LogReader&&) noexcept;
  LogReader& operator=(LogReader&&) noexcept;
  ~LogReader();

  const std::string& source() const;
  const std::vector<std::string>& names() const;
  /// Column index, or -1 when absent.
  int index(std::string_view name) const;
  bool has(std::string_view name) const { return index(name) >= 0; }
  /// The next row into `row` (names().size() values): true, or false after the last row. An
  /// error for a malformed row, and for a log without any row.
  Expected<bool> next(std::span<double> row);
  /// Rows returned so far.
  std::size_t rows() const;

  struct State;
  static LogReader from_state(std::unique_ptr<State> s);

 private:
  explicit LogReader(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

/// Reads a CSV log. Rejects: an unreadable file, an empty file, a duplicate or empty column
/// name, a row with the wrong number of cells, a non-numeric cell (NaN and inf are accepted as
/// such: sensor faults are data), time not increasing, a step off the period, a missing column.
Expected<LogTable> read_log(const std::filesystem::path& path, const ReadOptions& options = {});
/// The same, from text in memory; `source` names it in messages.
Expected<LogTable> parse_log(std::string_view text, std::string_view source,
                             const ReadOptions& options = {});

/// Writes a log row by row, each number in its shortest round-trip form (std::to_chars; nan and
/// inf as such), through OutputFile (files.hpp): the target is replaced only by close(), so a
/// run that fails or is killed leaves the file that was there. Not RT: the rt loop hands rows
/// to a writer thread that owns this.
class LogWriter {
 public:
  static Expected<LogWriter> open(const std::filesystem::path& path,
                                  std::vector<std::string> names);
  LogWriter(LogWriter&& other) noexcept;
  LogWriter& operator=(LogWriter&& other) noexcept;
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;
  ~LogWriter();

  const std::vector<std::string>& names() const { return names_; }
  /// Rows written so far.
  std::uint64_t rows() const { return rows_; }
  /// One row; values.size() must equal names().size() (extra values are ignored, missing ones
  /// written as nan).
  void row(std::span<const double> values);
  /// Writes the rows so far to the file being written (write_path()) and returns its size:
  /// whole rows only, readable by another thread or process while the log goes on.
  Expected<std::uint64_t> sync();
  /// Where the rows go until close() puts the file in place.
  const std::filesystem::path& write_path() const noexcept { return out_.write_path(); }
  /// Flushes, closes and puts the file in place; reports a write error (the target is then
  /// left as it was).
  Expected<void> close();

 private:
  LogWriter(OutputFile out, std::FILE* file, std::vector<std::string> names);
  void flush() noexcept;
  OutputFile out_;
  std::FILE* file_{nullptr};
  std::vector<std::string> names_;
  std::string buffer_;
  std::uint64_t rows_{0};
  bool failed_{false};
};

/// Writes a whole table.
Expected<void> write_log(const std::filesystem::path& path, const LogTable& table);

/// The axis-column name, e.g. axis_column("x", "force") == "x_force".
std::string axis_column(std::string_view axis, std::string_view field);

}  // namespace iad::io
