#include "iad/io/csv_log.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>
#include <unordered_map>

#include "iad/io/files.hpp"

#include "iad/core/validation.hpp"

namespace iad::io {

namespace {
constexpr std::size_t kFlushBytes = std::size_t{1} << 16;     // the writer's buffer
constexpr std::size_t kReadChunk = std::size_t{1} << 20;      // the reader's first buffer
constexpr std::size_t kMaxLineBytes = std::size_t{64} << 20;  // a header of 10^6 columns fits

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

struct LogReader::State {
  std::string source;
  ReadOptions options;
  std::vector<std::string> names;
  std::unordered_map<std::string_view, int> index;  // keys view into names
  int fd{-1};
  std::string buffer;  // [pos, end) not yet consumed
  std::size_t pos{0};
  std::size_t end{0};
  bool eof{false};
  std::size_t line_no{0};
  std::size_t rows{0};
  int time_col{-1};
  double prev_time{std::nan("")};
  std::vector<std::string_view> cells;

  ~State() {
    if (fd >= 0) ::close(fd);
  }

  /// The next line (without its newline), refilling the buffer from the file.
  Expected<bool> next_line(std::string_view& line) {
    for (;;) {
      const char* b = buffer.data() + pos;
      const void* nl = std::memchr(b, '\n', end - pos);
      if (nl != nullptr) {
        const auto n = static_cast<std::size_t>(static_cast<const char*>(nl) - b);
        line = std::string_view(b, n);
        pos += n + 1;
        ++line_no;
        return true;
      }
      if (eof) {
        if (pos == end) return false;
        line = std::string_view(b, end - pos);  // a last line without a newline
        pos = end;
        ++line_no;
        return true;
      }
      // keep the partial line, make room, read more
      if (pos > 0) {
        std::memmove(buffer.data(), buffer.data() + pos, end - pos);
        end -= pos;
        pos = 0;
      }
      if (end == buffer.size()) {
        if (buffer.size() >= kMaxLineBytes) {
          return parse_error(
              source, line_no + 1, 0,
              "a line longer than " + std::to_string(kMaxLineBytes >> 20) + " MiB: not a log");
        }
        buffer.resize(buffer.size() * 2);
      }
      auto got = read_some(fd, buffer.data() + end, buffer.size() - end, source);
      if (!got) return unexpected(got.error());
      if (*got == 0) eof = true;
      end += *got;
    }
  }
};

namespace {

/// A cell as quoted in a message: at most 40 characters of it.
std::string quote_cell(std::string_view cell) {
  constexpr std::size_t kMax = 40;
  std::string q(1, '\'');
  q.append(cell.substr(0, kMax));
  if (cell.size() <= kMax) return q += '\'';
  q.append("...' (");
  q.append(std::to_string(cell.size()));
  q.append(" characters)");
  return q;
}

Expected<LogReader> start(std::unique_ptr<LogReader::State> s) {
  std::string_view line;
  // header: the first non-empty line
  bool have_header = false;
  for (;;) {
    auto got = s->next_line(line);
    if (!got) return unexpected(got.error());
    if (!*got) break;
    if (!trim(line).empty()) {
      have_header = true;
      break;
    }
  }
  if (!have_header) return parse_error(s->source, 1, 0, "empty file: no header row");
  split(line, s->cells);
  s->names.reserve(s->cells.size());
  for (std::size_t c = 0; c < s->cells.size(); ++c) {
    if (s->cells[c].empty()) return parse_error(s->source, s->line_no, c + 1, "empty column name");
    s->names.emplace_back(s->cells[c]);
  }
  s->index.reserve(s->names.size());
  for (std::size_t c = 0; c < s->names.size(); ++c) {
    if (!s->index.emplace(s->names[c], static_cast<int>(c)).second) {
      return parse_error(s->source, s->line_no, c + 1,
                         "duplicate column " + quote_cell(s->names[c]));
    }
  }
  for (const auto& n : s->options.required) {
    if (s->index.find(n) == s->index.end()) {
      return unexpected(ErrorCode::ParseError, s->source + ": missing column '" + n +
                                                   "' (the header has " +
                                                   std::to_string(s->names.size()) + " columns)");
    }
  }
  if (const auto t = s->index.find("time"); t != s->index.end()) s->time_col = t->second;
  return LogReader::from_state(std::move(s));
}

}  // namespace

LogReader::LogReader(std::unique_ptr<State> s) : s_(std::move(s)) {}
LogReader::LogReader(LogReader&&) noexcept = default;
LogReader& LogReader::operator=(LogReader&&) noexcept = default;
LogReader::~LogReader() = default;

LogReader LogReader::from_state(std::unique_ptr<State> s) {
  return LogReader(std::move(s));
}

Expected<LogReader> LogReader::open(const std::filesystem::path& path, const ReadOptions& options) {
  auto file = open_bounded(path, kLogMaxBytes, "log");
  if (!file) return unexpected(file.error());
  auto s = std::make_unique<State>();
  s->fd = file->fd;
  s->source = path.string();
  s->options = options;
  s->buffer.resize(kReadChunk);
  return start(std::move(s));
}

Expected<LogReader> LogReader::from_text(std::string text, std::string source,
                                         const ReadOptions& options) {
  auto s = std::make_unique<State>();
  s->source = std::move(source);
  s->options = options;
  s->buffer = std::move(text);
  s->end = s->buffer.size();
  s->eof = true;
  return start(std::move(s));
}

const std::string& LogReader::source() const {
  return s_->source;
}
const std::vector<std::string>& LogReader::names() const {
  return s_->names;
}
int LogReader::index(std::string_view name) const {
  const auto i = s_->index.find(name);
  return i == s_->index.end() ? -1 : i->second;
}
std::size_t LogReader::rows() const {
  return s_->rows;
}

Expected<bool> LogReader::next(std::span<double> row) {
  State& s = *s_;
  const std::vector<std::string>& names = s.names;
  std::string_view line;
  for (;;) {
    auto got = s.next_line(line);
    if (!got) return unexpected(got.error());
    if (!*got) {
      if (s.rows == 0) return parse_error(s.source, s.line_no, 0, "no data rows");
      return false;
    }
    if (!trim(line).empty()) break;
  }
  split(line, s.cells);
  if (s.cells.size() != names.size()) {
    return parse_error(s.source, s.line_no, 0,
                       "expected " + std::to_string(names.size()) + " cells, found " +
                           std::to_string(s.cells.size()));
  }
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    if (!parse_double(s.cells[c], row[c])) {
      return parse_error(s.source, s.line_no, c + 1,
                         "column '" + names[c] + "': not a number: " + quote_cell(s.cells[c]));
    }
  }
  if (s.time_col >= 0) {
    const double t = row[static_cast<std::size_t>(s.time_col)];
    const auto col = static_cast<std::size_t>(s.time_col) + 1;
    if (!std::isfinite(t))
      return parse_error(s.source, s.line_no, col, "column 'time': not finite");
    if (std::isfinite(s.prev_time)) {
      if (s.options.time_increasing && !(t > s.prev_time)) {
        return parse_error(s.source, s.line_no, col,
                           "column 'time': not increasing (" + format_number(t) + " after " +
                               format_number(s.prev_time) + ")");
      }
      const double period = s.options.period;
      if (period > 0.0 &&
          std::fabs((t - s.prev_time) - period) > s.options.period_tolerance * period) {
        return parse_error(s.source, s.line_no, col,
                           "column 'time': step " + format_number(t - s.prev_time) +
                               " s differs from the period " + format_number(period) + " s");
      }
    }
    s.prev_time = t;
  }
  ++s.rows;
  return true;
}

namespace {

Expected<LogTable> read_all(LogReader& reader, const ReadOptions& options) {
  // the columns kept: all, or `keep` plus `required`, in the file's order
  std::vector<int> kept;
  for (std::size_t c = 0; c < reader.names().size(); ++c) {
    const std::string& n = reader.names()[c];
    const auto in = [&n](const std::vector<std::string>& v) {
      return std::find(v.begin(), v.end(), n) != v.end();
    };
    if (options.keep.empty() || in(options.keep) || in(options.required)) {
      kept.push_back(static_cast<int>(c));
    }
  }
  std::vector<std::string> names;
  for (const int c : kept)
    names.push_back(reader.names()[static_cast<std::size_t>(c)]);
  LogTable table(reader.source(), names);
  std::vector<double> row(reader.names().size());
  std::vector<double> keep_row(kept.size());
  for (;;) {
    auto more = reader.next(row);
    if (!more) return unexpected(more.error());
    if (!*more) break;
    for (std::size_t j = 0; j < kept.size(); ++j)
      keep_row[j] = row[static_cast<std::size_t>(kept[j])];
    table.add_row(keep_row);
  }
  return table;
}

}  // namespace

Expected<LogTable> parse_log(std::string_view text, std::string_view source,
                             const ReadOptions& options) {
  auto reader = LogReader::from_text(std::string(text), std::string(source), options);
  if (!reader) return unexpected(reader.error());
  return read_all(*reader, options);
}

Expected<LogTable> read_log(const std::filesystem::path& path, const ReadOptions& options) {
  auto reader = LogReader::open(path, options);
  if (!reader) return unexpected(reader.error());
  return read_all(*reader, options);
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
      rows_(other.rows_),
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
    rows_ = other.rows_;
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

Expected<std::uint64_t> LogWriter::sync() {
  if (file_ == nullptr) return unexpected(ErrorCode::IoError, "the log is closed");
  flush();
  if (std::fflush(file_) != 0) failed_ = true;
  if (failed_) return unexpected(ErrorCode::IoError, out_.path().string() + ": write error");
  const long at = std::ftell(file_);
  if (at < 0) return unexpected(ErrorCode::IoError, out_.path().string() + ": ftell failed");
  return static_cast<std::uint64_t>(at);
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
  ++rows_;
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
