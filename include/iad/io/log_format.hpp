#pragma once
/// The log schema (iad/core/log_schema.hpp) as the writers and readers use it: the names of a
/// kind of log in canonical order, the unit of a column, the record beside each log (which
/// schema, which iadctl, which config), and docs/log_format.md. Not RT code.

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "iad/core/expected.hpp"
#include "iad/core/log_schema.hpp"

namespace iad::io {

/// iadctl's version (the CMake project's).
std::string_view iadctl_version() noexcept;

using log_schema::log_columns;

/// The schema's entry for a column name (global or `A_field`), or nullptr.
const log_schema::Column* find_column(std::string_view name);
/// The unit of a column ("" when the schema does not know it).
std::string_view column_unit(std::string_view name);

/// `names` in canonical order: the schema's columns first, in its order, then the others in
/// the order given. Duplicates are kept once.
std::vector<std::string> canonical_order(std::span<const std::string> names);

/// Beside LOG.csv: LOG.config.yaml (the effective config) and LOG.meta.json (this record).
std::filesystem::path config_beside(const std::filesystem::path& log);
std::filesystem::path meta_beside(const std::filesystem::path& log);

/// A 64-bit FNV-1a hash of a text, as 16 hex digits (identifies a config, not a secret).
std::string text_hash(std::string_view text);

/// What produced a log, written beside it as JSON.
struct LogMeta {
  std::string command;           ///< simulate, run, replay
  std::string config_yaml;       ///< the effective config, as written beside the log
  std::filesystem::path config;  ///< where that config was written (empty: not written)
  std::filesystem::path input;   ///< replay: the log replayed
  double period{0.0};            ///< [s]
  std::uint64_t rows{0};
  std::vector<std::string> columns;
  std::vector<std::pair<std::string, std::string>> extra;  ///< scenario, seed, ...: JSON values
};

/// The JSON of a LogMeta: schema version, iadctl version, command, config hash and file,
/// period, rows, and the columns with their units.
std::string to_json(const LogMeta& meta);
/// Writes meta_beside(log).
Expected<void> write_log_meta(const std::filesystem::path& log, const LogMeta& meta);

/// Whether the config and the record go beside `log`: a regular file or a new one (a device such
/// as /dev/null gets nothing beside it).
bool writes_beside(const std::filesystem::path& log);
/// Before the work: LOG.config.yaml and LOG.meta.json can be written and are none of the inputs.
Expected<void> check_beside(const std::filesystem::path& log,
                            std::span<const std::filesystem::path> inputs);
/// After the log: the effective config (meta.config_yaml) as config_beside(log), then the record.
Expected<void> write_beside(const std::filesystem::path& log, const LogMeta& meta);

/// docs/log_format.md, generated from the schema.
std::string log_reference();

}  // namespace iad::io
