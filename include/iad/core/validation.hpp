#pragma once
/// Parameter validation: every Params struct checks itself into a Validator, which collects
/// every violation with its key path (e.g. "admittance.mass[2]: must be > 0 (got 0)").
///
/// Not RT code: used by create() and by the config loader, which maps key paths to file lines.

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "iad/core/expected.hpp"
#include "iad/core/types.hpp"

namespace iad {

/// One parameter that is out of range or inconsistent.
struct Violation {
  std::string path;     ///< key path from the root of the validated struct, e.g. "mass[2]"
  std::string message;  ///< e.g. "must be > 0 (got 0)"
};

/// Formats a double compactly and exactly enough for messages (%.10g).
std::string format_number(double v);

class Validator {
 public:
  Validator() = default;

  /// A validator that writes into the same list under the key path prefix.name.
  Validator child(std::string_view name);

  void fail(std::string_view key, std::string message);

  void finite(std::string_view key, double v);
  void positive(std::string_view key, double v);
  void non_negative(std::string_view key, double v);
  /// lo <= v <= hi
  void in_range(std::string_view key, double v, double lo, double hi);
  /// A filter's cut-off: 0 <= f < 0.5 / period (0: off) [Hz]
  void cutoff(std::string_view key, double f, double period);
  void check(bool ok, std::string_view key, std::string message) {
    if (!ok) fail(key, std::move(message));
  }

  template <int N>
  void positive(std::string_view key, const Vec<N>& v) {
    for (int i = 0; i < N; ++i)
      positive(indexed(key, i), v[i]);
  }
  template <int N>
  void non_negative(std::string_view key, const Vec<N>& v) {
    for (int i = 0; i < N; ++i)
      non_negative(indexed(key, i), v[i]);
  }
  template <int N>
  void finite(std::string_view key, const Vec<N>& v) {
    for (int i = 0; i < N; ++i)
      finite(indexed(key, i), v[i]);
  }
  template <int N>
  void cutoff(std::string_view key, const Vec<N>& f, double period) {
    for (int i = 0; i < N; ++i)
      cutoff(indexed(key, i), f[i], period);
  }
  template <int N>
  void in_range(std::string_view key, const Vec<N>& v, double lo, double hi) {
    for (int i = 0; i < N; ++i)
      in_range(indexed(key, i), v[i], lo, hi);
  }

  static std::string indexed(std::string_view key, int i);

  bool ok() const { return list_->empty(); }
  const std::vector<Violation>& violations() const { return *list_; }

  /// All violations joined into one Error ("what: path: message; path: message").
  Error to_error(std::string_view what) const;

 private:
  Validator(std::vector<Violation>* list, std::string prefix)
      : list_(list), prefix_(std::move(prefix)) {}
  std::string full(std::string_view key) const;

  std::vector<Violation> own_;
  std::vector<Violation>* list_{&own_};
  std::string prefix_;

 public:
  Validator(const Validator&) = delete;
  Validator& operator=(const Validator&) = delete;
  Validator(Validator&& other) noexcept;
  Validator& operator=(Validator&&) = delete;
};

/// Runs params.validate(v) and returns the violations (empty when valid).
template <class P>
std::vector<Violation> validate(const P& params) {
  Validator v;
  params.validate(v);
  return v.violations();
}

}  // namespace iad
