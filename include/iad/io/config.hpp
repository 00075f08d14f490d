#pragma once
/// The YAML configuration of a device and its controller
/// (docs/design.md#what-the-outside-world-sees, docs/config_reference.md).
///
/// One schema (config_schema.hpp) lists every key once, with its unit, bounds and meaning; the
/// loader, the writer of the effective configuration and the generated reference
/// (docs/config_reference.md) all walk it, so they cannot disagree.
///
/// Strict: an unknown key, a missing key, a duplicate key, a value of the wrong type or out of
/// range is an error naming the file, line, column and key path; every error is reported, not
/// just the first. Per-axis values are a list of 4 (x, y, z, theta) or one number for all axes.
///
/// Not RT code.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "iad/core/controller.hpp"
#include "iad/core/expected.hpp"
#include "iad/io/hardware_config.hpp"
#include "iad/sim/scenario.hpp"

namespace iad::io {

inline constexpr int kAxes = 4;  ///< x, y, z, theta

/// A loaded, validated configuration.
struct Config {
  std::string source;  ///< the file it came from
  ControllerParams<kAxes> controller;
  /// The simulated device and its operators (section `simulation`, optional: a config for a
  /// real device has none; `iadctl simulate` and `reproduce` need it).
  std::optional<sim::SimParams> simulation;
  /// A real device's links (section `hardware`, optional): `iadctl run --device hw`.
  std::optional<HardwareConfig> hardware;
};

/// One problem in a config file.
struct ConfigDiagnostic {
  std::string file;
  int line{0};          ///< 1-based; 0 when unknown
  int column{0};        ///< 1-based; 0 when unknown
  std::string path;     ///< key path, e.g. "controller.admittance.mass[2]"
  std::string message;  ///< e.g. "must be > 0 (got 0)"

  /// "file:line:col: path: message"
  std::string to_string() const;
};

/// Loads and validates; on failure the Error's message lists every diagnostic, one per line.
Expected<Config> load_config(const std::filesystem::path& path);
/// The same from text; `source` names it in messages.
Expected<Config> parse_config(std::string_view text, std::string_view source);

/// Every diagnostic of a file (empty when it is valid).
std::vector<ConfigDiagnostic> check_config(const std::filesystem::path& path);
std::vector<ConfigDiagnostic> check_config_text(std::string_view text, std::string_view source);

/// The configuration as YAML in the same schema (loads back to the same values).
std::string to_yaml(const Config& config);
/// `config` with the key at `dotted_key` (e.g. "controller.admittance.mass") set to `yaml_value`
/// (YAML: "36", "[30, 30, 30, 3]", "pid"), validated as a loaded file is. Errors
/// (InvalidArgument): a key the config does not have, a value the schema refuses.
Expected<Config> with_value(const Config& config, std::string_view dotted_key,
                            std::string_view yaml_value);
Expected<void> write_config(const std::filesystem::path& path, const Config& config);

/// The reference of every key as a Markdown table (docs/config_reference.md is this output).
std::string config_reference_markdown();

}  // namespace iad::io
