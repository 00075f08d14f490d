#include "iad/io/csv_log.hpp"

#include <cerrno>
#include <cstring>

#include "iad/io/files.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "iad/core/validation.hpp"

namespace iad::io {

namespace {
constexpr std::size_t kFlushBytes = std::size_t{1} << 16;  // the writer's buffer
}  // namespace
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

/// Splits one line on commas (no quoting: log cells are numbers and names are identifiers).
void split(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(trim(line.substr(start)));
      return;
    }
    cells.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

bool parse_double(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

Unexpected<Error> parse_error(std::string_view source, std::size_t line, std::size_t column,
                              std::string_view what) {
  std::ostringstream os;
  os << source << ":" << line;
  if (column > 0) os << ":" << column;
  os << ": " << what;
  return unexpected(ErrorCode::ParseError, os.str());
}

}  // namespace

LogTable::LogTable(std::string source, std::vector<std::string> names)
    : source_(std::move(source)), names_(std::move(names)), columns_(names_.size()) {}

int LogTable::index(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

const std::vector<double>& LogTable::column(std::string_view name) const {
  return columns_[static_cast<std::size_t>(index(name))];
}

Expected<void> LogTable::require(std::span<const std::string> names) const {
  for (const auto& n : names) {
    if (!has(n)) {
      return unexpected(ErrorCode::ParseError, source_ + ": missing column '" + n +
                                                   "' (the header has " +
                                                   std::to_string(names_.size()) + " columns)");
    }
  }
  return {};
}

void LogTable::add_row(std::span<const double> values) {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    columns_[i].push_back(i < values.size() ? values[i] : std::nan(""));
  }
}

Expected<LogTable> parse_log(std::string_view text, std::string_view source,
                             const ReadOptions& options) {
  std::vector<std::string_view> cells;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    return true;
  };

  std::string_view line;
  // header: the first non-empty line
  bool have_header = false;
  while (next_line(line)) {
    if (!trim(line).empty()) {
      have_header = true;
      break;
    }
  }
  if (!have_header) return parse_error(source, 1, 0, "empty file: no header row");
  split(line, cells);
  std::vector<std::string> names;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (cells[c].empty()) return parse_error(source, line_no, c + 1, "empty column name");
    for (const auto& n : names) {
      if (n == cells[c]) {
        return parse_error(source, line_no, c + 1,
                           "duplicate column '" + std::string(cells[c]) + "'");
      }
    }
    names.emplace_back(cells[c]);
  }
  LogTable table(std::string(source), names);
  if (auto r = table.require(options.required); !r) return unexpected(r.error());

  const int time_col = table.index("time");
  std::vector<double> row(names.size());
  double prev_time = std::nan("");
  while (next_line(line)) {
    if (trim(line).empty()) continue;
    split(line, cells);
    if (cells.size() != names.size()) {
      return parse_error(source, line_no, 0,
                         "expected " + std::to_string(names.size()) + " cells, found " +
                             std::to_string(cells.size()));
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (!parse_double(cells[c], row[c])) {
        return parse_error(
            source, line_no, c + 1,
            "column '" + names[c] + "': not a number: '" + std::string(cells[c]) + "'");
      }
    }
    if (time_col >= 0) {
      const double t = row[static_cast<std::size_t>(time_col)];
      if (!std::isfinite(t)) {
        return parse_error(source, line_no, static_cast<std::size_t>(time_col) + 1,
                           "column 'time': not finite");
      }
      if (std::isfinite(prev_time)) {
        if (options.time_increasing && !(t > prev_time)) {
          return parse_error(source, line_no, static_cast<std::size_t>(time_col) + 1,
                             "column 'time': not increasing (" + format_number(t) + " after " +
                                 format_number(prev_time) + ")");
        }
        if (options.period > 0.0 && std::fabs((t - prev_time) - options.period) >
                                        options.period_tolerance * options.period) {
          return parse_error(source, line_no, static_cast<std::size_t>(time_col) + 1,
                             "column 'time': step " + format_number(t - prev_time) +
                                 " s differs from the period " + format_number(options.period) +
                                 " s");
        }
      }
      prev_time = t;
    }
    table.add_row(row);
  }
  if (table.rows() == 0) return parse_error(source, line_no, 0, "no data rows");
  return table;
}

Expected<LogTable> read_log(const std::filesystem::path& path, const ReadOptions& options) {
  auto text = read_bounded(path, kLogMaxBytes, "log");
  if (!text) return unexpected(text.error());
  return parse_log(*text, path.string(), options);
}

Expected<LogWriter> LogWriter::open(const std::filesystem::path& path,
                                    std::vector<std::string> names) {
  auto out = OutputFile::create(path);
  if (!out) return unexpected(out.error());
  std::FILE* f = std::fopen(out->write_path().c_str(), "w");
  if (f == nullptr) {
    return unexpected(ErrorCode::IoError,
                      path.string() + ": cannot open for writing: " + std::strerror(errno));
  }
  LogWriter w(std::move(*out), f, std::move(names));
  for (std::size_t i = 0; i < w.names_.size(); ++i) {
    w.buffer_ += w.names_[i];
    w.buffer_ += i + 1 < w.names_.size() ? ',' : '\n';
  }
  return w;
}

LogWriter::LogWriter(OutputFile out, std::FILE* file, std::vector<std::string> names)
    : out_(std::move(out)), file_(file), names_(std::move(names)) {
  buffer_.reserve(kFlushBytes + 64 * names_.size());
}

LogWriter::LogWriter(LogWriter&& other) noexcept
    : out_(std::move(other.out_)),
      file_(other.file_),
      names_(std::move(other.names_)),
      buffer_(std::move(other.buffer_)),
      failed_(other.failed_) {
  other.file_ = nullptr;
}

LogWriter& LogWriter::operator=(LogWriter&& other) noexcept {
  if (this != &other) {
    if (file_ != nullptr) std::fclose(file_);
    out_ = std::move(other.out_);
    file_ = other.file_;
    names_ = std::move(other.names_);
    buffer_ = std::move(other.buffer_);
    failed_ = other.failed_;
    other.file_ = nullptr;
  }
  return *this;
}

LogWriter::~LogWriter() {
  if (file_ != nullptr) std::fclose(file_);  // not closed: the target stays as it was
}

void LogWriter::flush() noexcept {
  if (buffer_.empty()) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) failed_ = true;
  buffer_.clear();
}

void LogWriter::row(std::span<const double> values) {
  if (file_ == nullptr) return;
  char buf[32];
  for (std::size_t i = 0; i < names_.size(); ++i) {
    const double v = i < values.size() ? values[i] : std::nan("");
    // the shortest text that reads back as the same double; nan and inf as such. Small whole
    // numbers (flags, modes, zeros: half the columns) take the integer path, the same text
    const auto r = std::fabs(v) <= 9999.0 && v == std::trunc(v) && !std::signbit(v)
                       ? std::to_chars(buf, buf + sizeof buf, static_cast<int>(v))
                       : std::to_chars(buf, buf + sizeof buf, v);
    buffer_.append(buf, r.ptr);
    buffer_ += i + 1 < names_.size() ? ',' : '\n';
  }
  if (buffer_.size() >= kFlushBytes) flush();
}

Expected<void> LogWriter::close() {
  if (file_ == nullptr) return {};
  flush();
  const bool flush_failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed_ || flush_failed || close_failed) {
    return unexpected(ErrorCode::IoError, out_.path().string() + ": write error (" +
                                              "the file that was there is kept)");
  }
  return out_.commit();
}

Expected<void> write_log(const std::filesystem::path& path, const LogTable& table) {
  auto w = LogWriter::open(path, table.names());
  if (!w) return unexpected(w.error());
  std::vector<double> row(table.names().size());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    for (std::size_t c = 0; c < row.size(); ++c)
      row[c] = table.column(static_cast<int>(c))[r];
    w->row(row);
  }
  return w->close();
}

std::string axis_column(std::string_view axis, std::string_view field) {
  std::string s(axis);
  s += '_';
  s += field;
  return s;
}

}  // namespace iad::io
