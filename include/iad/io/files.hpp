#pragma once
/// The user's files, kept safe: bounded reads that say why a file cannot be read, and outputs
/// that never destroy an input or an existing file. Not RT code.
///
/// Reading: a directory is refused ("is a directory"), so is anything that is not a regular
/// file (a FIFO, a device such as /dev/zero: "is not a regular file"), a file above the limit
/// (the limit is in the message), and a file that cannot be opened says why (strerror).
///
/// Writing (OutputFile): an output that is one of the inputs (the same file by identity, not by
/// name) is refused before any work, as is one whose folder does not exist or is not
/// writable. A regular output is written to a temporary file in the same folder and renamed
/// over the target by commit(); until then the target is untouched, and a failed or abandoned
/// output removes its temporary file. An output that exists and is a device or a FIFO (such as
/// /dev/null) is written in place.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "iad/core/expected.hpp"

namespace iad::io {

/// A config is a few kB: anything above 1 MiB is not one.
inline constexpr std::uintmax_t kConfigMaxBytes = std::uintmax_t{1} << 20;
/// A log: 4 GiB, an 8-hour shift of the 4-axis device's replay columns and more.
inline constexpr std::uintmax_t kLogMaxBytes = std::uintmax_t{4} << 30;

/// The whole of a regular file of at most max_bytes; `what` names it in messages ("config").
Expected<std::string> read_bounded(const std::filesystem::path& path, std::uintmax_t max_bytes,
                                   std::string_view what);

/// The same file (device and inode); false when either does not exist.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

/// Before the work: that `path` can be written (OutputFile::create's checks, a temporary file
/// made and removed) and is none of the inputs.
Expected<void> check_output(const std::filesystem::path& path,
                            std::span<const std::filesystem::path> inputs = {});

class OutputFile {
 public:
  /// Checks the output against the inputs and its folder; nothing is created yet.
  static Expected<OutputFile> create(const std::filesystem::path& path,
                                     std::span<const std::filesystem::path> inputs = {});
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&& other) noexcept;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();  ///< removes the temporary file unless committed

  /// Where to write: the temporary file (created empty by create()), or the device itself.
  const std::filesystem::path& write_path() const noexcept { return write_; }
  const std::filesystem::path& path() const noexcept { return path_; }
  /// A regular file (false: a device or FIFO written in place).
  bool regular() const noexcept { return regular_; }
  /// Renames the temporary file over the target.
  Expected<void> commit();

 private:
  OutputFile() = default;
  std::filesystem::path path_;
  std::filesystem::path write_;
  bool regular_{true};
  bool pending_{false};
};

}  // namespace iad::io
