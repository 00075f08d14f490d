#include "iad/io/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "config_schema.hpp"
#include "iad/core/validation.hpp"
#include "iad/io/files.hpp"
#include "iad/io/json.hpp"

namespace iad::io {
namespace {

using schema::Key;

// ---- enum names: the tables beside each enum in core (enum_names.hpp) -----------------

/// Keys of earlier versions, and what replaced them.
std::string renamed(const std::string& path) {
  const std::string prefix = "controller.safety.on_";
  if (path.rfind(prefix, 0) == 0) {
    const std::string name = path.substr(prefix.size());
    for (const FaultInfo& f : kFaultTable) {
      if (name == f.key || (name == "missed_periods" && f.fault == Fault::TimeJump)) {
        return " (replaced by controller.safety.functions." + std::string(f.key) +
               ": warn, ss2, ss1 or sto per axis; hold was ss2, stop was ss1; docs/safety.md)";
      }
    }
    return " (the on_* reactions are replaced by controller.safety.functions: warn, ss2, ss1 "
           "or sto per axis; docs/safety.md)";
  }
  return "";
}

template <class E>
const char* enum_name(E e) {
  return name_in(enum_names(e), e);
}

template <class E>
std::string enum_choices() {
  return iad::enum_choices<E>(", ");
}

// ---- reader -----------------------------------------------------------------------------

struct Mark {
  int line{0};
  int column{0};
};

Mark mark_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {};
  return {m.line + 1, m.column + 1};
}

class Reader {
 public:
  Reader(std::string file, std::vector<ConfigDiagnostic>& out)
      : file_(std::move(file)), out_(out) {}

  void error(const Mark& m, const std::string& path, std::string message) {
    out_.push_back({file_, m.line, m.column, path, std::move(message)});
  }

  /// Reads the map `node` at `path` with `fn`, then reports its unknown and duplicate keys.
  void read_map(const YAML::Node& node, const std::string& path, const std::function<void()>& fn) {
    frames_.push_back({node, path, {}});
    fn();
    Frame& f = frames_.back();
    std::set<std::string> seen;
    for (auto it = f.node.begin(); it != f.node.end(); ++it) {
      const std::string k = it->first.Scalar();
      const std::string kp = join(f.path, k);
      if (!seen.insert(k).second) {
        error(mark_of(it->first), kp, "duplicate key");
      } else if (!f.used.count(k)) {
        const std::string was = renamed(kp);
        error(mark_of(it->first), kp, "unknown key" + (was.empty() ? suggestion(f, k) : was));
      }
    }
    frames_.pop_back();
  }

  void section(const char* name, const char* /*doc*/, const std::function<void()>& fn) {
    YAML::Node child;
    if (!lookup(name, child)) return;
    const std::string path = join(frames_.back().path, name);
    if (!child.IsMap()) {
      error(mark_of(child), path, "expected a map of keys");
      return;
    }
    read_map(child, path, fn);
  }

  void field(const Key& k, double& out) {
    YAML::Node n;
    if (!lookup(k.name, n)) return;
    read_number(n, join(frames_.back().path, k.name), out);
  }

  void field(const Key& k, int& out) {
    YAML::Node n;
    if (!lookup(k.name, n)) return;
    const std::string path = join(frames_.back().path, k.name);
    record(path, n);
    int v = 0;
    if (!n.IsScalar() || !YAML::convert<int>::decode(n, v)) {
      error(mark_of(n), path, "expected an integer" + got(n));
      return;
    }
    out = v;
  }

  void field(const Key& k, std::uint64_t& out) {
    YAML::Node n;
    if (!lookup(k.name, n)) return;
    const std::string path = join(frames_.back().path, k.name);
    record(path, n);
    unsigned long long v = 0;
    if (!n.IsScalar() || n.Scalar().find('-') != std::string::npos ||
        !YAML::convert<unsigned long long>::decode(n, v)) {
      error(mark_of(n), path, "expected a non-negative integer" + got(n));
      return;
    }
    out = v;
  }

  /// A section that may be absent; `present` tells whether it was there.
  void optional_section(const char* name, const char* doc, bool& present,
                        const std::function<void()>& fn) {
    Frame& f = frames_.back();
    f.used.insert(name);
    const YAML::Node n = f.node[name];
    present = n.IsDefined() && !n.IsNull();
    // a key without its section (a truncated file, a section deleted by mistake) is an error:
    // leave the key out for no section
    if (n.IsDefined() && n.IsNull()) {
      error(mark_of(n), join(f.path, name),
            "is empty: give its keys, or leave the key out for no such section");
    }
    if (present) section(name, doc, fn);
  }

  void field(const Key& k, bool& out) {
    YAML::Node n;
    if (!lookup(k.name, n)) return;
    read_bool(n, join(frames_.back().path, k.name), out);
  }

  template <int N>
  void field(const Key& k, Vec<N>& out) {
    per_axis<N>(k, "one number", out.data(), &Reader::read_number);
  }

  template <std::size_t N>
  void field(const Key& k, std::array<bool, N>& out) {
    per_axis<static_cast<int>(N)>(k, "true, false", out.data(), &Reader::read_bool);
  }

  template <std::size_t N>
  void field(const Key& k, std::array<int, N>& out) {
    per_axis<static_cast<int>(N)>(k, "one integer", out.data(), &Reader::read_int);
  }

  void field(const Key& k, std::string& out) {
    YAML::Node n;
    if (!lookup(k.name, n)) return;
    const std::string path = join(frames_.back().path, k.name);
    record(path, n);
    if (!n.IsScalar()) {
      error(mark_of(n), path, "expected a string" + got(n));
      return;
    }
    out = n.Scalar();
  }

  template <class E>
  requires std::is_enum_v<E>
  void field(const Key& k, E& out) {
    YAML::Node n;
    if (!lookup(k.name, n)) return;
    read_enum(n, join(frames_.back().path, k.name), out);
  }

  template <class E, std::size_t N>
  requires std::is_enum_v<E>
  void field(const Key& k, std::array<E, N>& out) {
    per_axis<static_cast<int>(N)>(k, ("one of " + enum_choices<E>()).c_str(), out.data(),
                                  &Reader::read_enum<E>);
  }

  template <class E>
  bool read_enum(const YAML::Node& n, const std::string& path, E& out) {
    record(path, n);
    if (n.IsScalar()) {
      if (const auto value = from_string<E>(n.Scalar())) {
        out = *value;
        return true;
      }
    }
    error(mark_of(n), path, "expected one of " + enum_choices<E>() + got(n));
    return false;
  }

  /// The mark of a key path, or of its closest recorded ancestor.
  Mark find(std::string path) const {
    for (;;) {
      if (auto it = marks_.find(path); it != marks_.end()) return it->second;
      const std::size_t cut = path.find_last_of(".[");
      if (cut == std::string::npos) return {};
      path.resize(cut);
    }
  }

  void record(const std::string& path, const YAML::Node& n) { marks_[path] = mark_of(n); }

 private:
  struct Frame {
    YAML::Node node;
    std::string path;
    std::set<std::string> used;
  };

  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

  static std::string got(const YAML::Node& n) {
    if (n.IsScalar()) return " (got '" + n.Scalar() + "')";
    if (n.IsSequence()) return " (got a list)";
    if (n.IsMap()) return " (got a map)";
    return " (got nothing)";
  }

  std::string suggestion(const Frame& f, const std::string& k) const {
    // the closest used key by edit distance, when close enough to be a typo
    std::string best;
    std::size_t best_d = 3;
    for (const auto& u : f.used) {
      const std::size_t d = edit_distance(k, u);
      if (d < best_d) {
        best_d = d;
        best = u;
      }
    }
    return best.empty() ? "" : " (did you mean '" + best + "'?)";
  }

  static std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
      row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    return row[b.size()];
  }

  bool lookup(const char* key, YAML::Node& out) {
    Frame& f = frames_.back();
    f.used.insert(key);
    const YAML::Node n = f.node[key];
    if (!n.IsDefined() || n.IsNull()) {
      const std::string path = join(f.path, key);
      error(mark_of(n.IsDefined() ? n : f.node), path,
            n.IsDefined() ? "no value"
                          : "missing key (every key is required; see "
                            "docs/config_reference.md)");
      return false;
    }
    out = n;
    return true;
  }

  /// A per-axis key: one value for every axis, or a list of N (x, y, z, theta), each read by
  /// read_one(node, path, value).
  template <int N, class T>
  void per_axis(const Key& k, const char* one, T* out,
                bool (Reader::*read_one)(const YAML::Node&, const std::string&, T&)) {
    YAML::Node n;
    if (!lookup(k.name, n)) return;
    const std::string path = join(frames_.back().path, k.name);
    record(path, n);
    if (n.IsScalar()) {
      T v{};
      if ((this->*read_one)(n, path, v)) std::fill(out, out + N, v);
      return;
    }
    if (!n.IsSequence() || n.size() != static_cast<std::size_t>(N)) {
      error(mark_of(n), path,
            std::string("expected ") + one + " or a list of " + std::to_string(N) +
                " (x, y, z, theta)" +
                (n.IsSequence() ? " (got " + std::to_string(n.size()) + " values)" : got(n)));
      return;
    }
    for (int i = 0; i < N; ++i) {
      (this->*read_one)(n[static_cast<std::size_t>(i)], Validator::indexed(path, i), out[i]);
    }
  }

  bool read_bool(const YAML::Node& n, const std::string& path, bool& out) {
    record(path, n);
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
      error(mark_of(n), path, "expected true or false" + got(n));
      return false;
    }
    out = v;
    return true;
  }

  bool read_int(const YAML::Node& n, const std::string& path, int& out) {
    record(path, n);
    int v = 0;
    if (!n.IsScalar() || !YAML::convert<int>::decode(n, v)) {
      error(mark_of(n), path, "expected an integer" + got(n));
      return false;
    }
    out = v;
    return true;
  }

  bool read_number(const YAML::Node& n, const std::string& path, double& out) {
    record(path, n);
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
      error(mark_of(n), path, "expected a number" + got(n));
      return false;
    }
    if (!std::isfinite(v)) {
      error(mark_of(n), path, "must be finite" + got(n));
      return false;
    }
    out = v;
    return true;
  }

  std::string file_;
  std::vector<ConfigDiagnostic>& out_;
  std::vector<Frame> frames_;
  std::map<std::string, Mark> marks_;
};

// ---- writer -----------------------------------------------------------------------------

/// The shortest text that reads back as the same double.
std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

class Writer {
 public:
  explicit Writer(YAML::Emitter& e) : e_(e) {}
  void section(const char* name, const char* doc, const std::function<void()>& fn) {
    e_ << YAML::Key << name << YAML::Comment(doc) << YAML::Value << YAML::BeginMap;
    fn();
    e_ << YAML::EndMap;
  }
  void field(const Key& k, double v) { e_ << YAML::Key << k.name << YAML::Value << shortest(v); }
  void field(const Key& k, int v) { e_ << YAML::Key << k.name << YAML::Value << v; }
  void field(const Key& k, std::uint64_t v) {
    e_ << YAML::Key << k.name << YAML::Value << static_cast<unsigned long long>(v);
  }
  void field(const Key& k, bool v) { e_ << YAML::Key << k.name << YAML::Value << v; }
  void optional_section(const char* name, const char* doc, bool present,
                        const std::function<void()>& fn) {
    if (present) section(name, doc, fn);
  }
  template <int N>
  void field(const Key& k, const Vec<N>& v) {
    e_ << YAML::Key << k.name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < N; ++i)
      e_ << shortest(v[i]);
    e_ << YAML::EndSeq;
  }
  template <std::size_t N>
  void field(const Key& k, const std::array<bool, N>& v) {
    e_ << YAML::Key << k.name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (bool b : v)
      e_ << b;
    e_ << YAML::EndSeq;
  }
  template <std::size_t N>
  void field(const Key& k, const std::array<int, N>& v) {
    e_ << YAML::Key << k.name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int x : v)
      e_ << x;
    e_ << YAML::EndSeq;
  }
  void field(const Key& k, const std::string& v) {
    e_ << YAML::Key << k.name << YAML::Value << YAML::DoubleQuoted << v;
  }
  template <class E>
  requires std::is_enum_v<E>
  void field(const Key& k, E v) { e_ << YAML::Key << k.name << YAML::Value << enum_name(v); }
  template <class E, std::size_t N>
  requires std::is_enum_v<E>
  void field(const Key& k, const std::array<E, N>& v) {
    e_ << YAML::Key << k.name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (E x : v)
      e_ << enum_name(x);
    e_ << YAML::EndSeq;
  }

 private:
  YAML::Emitter& e_;
};

// ---- reference --------------------------------------------------------------------------

class Reference {
 public:
  explicit Reference(std::ostringstream& os) : os_(os) {}
  void section(const char* name, const char* doc, const std::function<void()>& fn) {
    path_.push_back(name);
    os_ << "\n### `" << joined() << "`\n\n" << doc << ".\n\n";
    os_ << "| key | type | unit | default | bounds | meaning |\n";
    os_ << "| --- | --- | --- | --- | --- | --- |\n";
    fn();
    path_.pop_back();
  }
  void field(const Key& k, double v) { row(k, "number", format_number(v)); }
  void field(const Key& k, int v) { row(k, "integer", std::to_string(v)); }
  void field(const Key& k, std::uint64_t v) { row(k, "integer", std::to_string(v)); }
  void optional_section(const char* name, const char* doc, bool /*present*/,
                        const std::function<void()>& fn) {
    section(name, doc, fn);
  }
  void field(const Key& k, bool v) { row(k, "boolean", v ? "true" : "false"); }
  template <int N>
  void field(const Key& k, const Vec<N>& v) {
    std::string d;
    bool same = true;
    for (int i = 1; i < N; ++i)
      same = same && v[i] == v[0];
    if (same) {
      d = format_number(v[0]);
    } else {
      d = "[";
      for (int i = 0; i < N; ++i)
        d += (i ? ", " : "") + format_number(v[i]);
      d += "]";
    }
    row(k, "per axis", d);
  }
  template <std::size_t N>
  void field(const Key& k, const std::array<bool, N>& v) {
    std::string d = "[";
    for (std::size_t i = 0; i < N; ++i)
      d += std::string(i ? ", " : "") + (v[i] ? "true" : "false");
    row(k, "per axis, boolean", d + "]");
  }
  template <std::size_t N>
  void field(const Key& k, const std::array<int, N>& v) {
    std::string d = "[";
    for (std::size_t i = 0; i < N; ++i)
      d += (i ? ", " : "") + std::to_string(v[i]);
    row(k, "per axis, integer", d + "]");
  }
  void field(const Key& k, const std::string& v) { row(k, "string", "`" + v + "`"); }
  template <class E>
  requires std::is_enum_v<E>
  void field(const Key& k, E v) { row(k, "one of " + enum_choices<E>(), enum_name(v)); }
  template <class E, std::size_t N>
  requires std::is_enum_v<E>
  void field(const Key& k, const std::array<E, N>& v) {
    bool same = true;
    for (std::size_t i = 1; i < N; ++i)
      same = same && v[i] == v[0];
    std::string d = same ? enum_name(v[0]) : "[";
    for (std::size_t i = 0; !same && i < N; ++i)
      d += std::string(i ? ", " : "") + enum_name(v[i]);
    row(k, "per axis, one of " + enum_choices<E>(), same ? d : d + "]");
  }

 private:
  std::string joined() const {
    std::string s;
    for (const auto& p : path_)
      s += (s.empty() ? "" : ".") + p;
    return s;
  }
  void row(const Key& k, const std::string& type, const std::string& def) {
    os_ << "| `" << k.name << "` | " << type << " | " << k.unit << " | " << def << " | " << k.bounds
        << " | " << k.doc << " |\n";
  }
  std::ostringstream& os_;
  std::vector<std::string> path_;
};

/// The top level: which sections a file holds.
template <class V, class C>
void visit_config(V& v, C& c) {
  v.section("controller", "the admittance controller of the device (docs/control_law.md)",
            [&] { schema::visit_controller(v, c.controller); });
  bool present = c.simulation.has_value();
  if (!present) c.simulation.emplace();
  v.optional_section("simulation",
                     "the simulated device and its operators; optional (a real device has none)",
                     present, [&] { schema::visit_simulation(v, *c.simulation); });
  if (!present) c.simulation.reset();
  bool hw = c.hardware.has_value();
  if (!hw) c.hardware.emplace();
  v.optional_section("hardware",
                     "a real device's sensor and drives, for `run --device hw` (docs/devices.md); "
                     "optional, flags override it",
                     hw, [&] { schema::visit_hardware(v, *c.hardware); });
  if (!hw) c.hardware.reset();
}

std::vector<ConfigDiagnostic> read_text(std::string_view text, std::string_view source,
                                        Config& config) {
  std::vector<ConfigDiagnostic> out;
  const std::string file(source);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::ParserException& e) {
    out.push_back({file, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax: " + e.msg});
    return out;
  }
  if (!root.IsMap()) {
    out.push_back({file, 1, 1, "", "expected a map with a 'controller' section"});
    return out;
  }
  config.source = file;
  Reader r(file, out);
  try {
    r.read_map(root, "", [&] { visit_config(r, config); });
  } catch (const YAML::Exception& e) {
    out.push_back({file, e.mark.line + 1, e.mark.column + 1, "", e.msg});
    return out;
  }
  Validator v;
  {
    Validator c = v.child("controller");
    config.controller.validate(c);
  }
  if (config.simulation) {
    Validator c = v.child("simulation");
    config.simulation->validate(c);
    // the simulated device runs at the controller's period
    if (config.simulation->device.period != config.controller.period) {
      c.fail("device.period", "must equal controller.period " +
                                  format_number(config.controller.period) + " (got " +
                                  format_number(config.simulation->device.period) + ")");
    }
  }
  if (config.hardware) {
    Validator c = v.child("hardware");
    config.hardware->validate(c);
  }
  for (const auto& violation : v.violations()) {
    const Mark m = r.find(violation.path);
    out.push_back({file, m.line, m.column, violation.path, violation.message});
  }
  return out;
}

Expected<Config> from_diagnostics(std::vector<ConfigDiagnostic> d, Config config) {
  if (d.empty()) return config;
  std::string msg;
  for (const auto& x : d) {
    if (!msg.empty()) msg += '\n';
    msg += x.to_string();
  }
  return unexpected(ErrorCode::InvalidArgument, msg);
}

Expected<std::string> slurp(const std::filesystem::path& path) {
  // a config is a few kB; anything larger than kConfigMaxBytes is not one
  return read_bounded(path, kConfigMaxBytes, "config");
}

}  // namespace

std::string ConfigDiagnostic::to_string() const {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ":" << line << ":" << column;
  os << ": ";
  if (!path.empty()) os << path << ": ";
  os << message;
  return os.str();
}

Expected<Config> parse_config(std::string_view text, std::string_view source) {
  Config c;
  auto d = read_text(text, source, c);
  return from_diagnostics(std::move(d), std::move(c));
}

Expected<Config> load_config(const std::filesystem::path& path) {
  auto text = slurp(path);
  if (!text) return unexpected(text.error());
  return parse_config(*text, path.string());
}

std::vector<ConfigDiagnostic> check_config_text(std::string_view text, std::string_view source) {
  Config c;
  return read_text(text, source, c);
}

std::vector<ConfigDiagnostic> check_config(const std::filesystem::path& path) {
  auto text = slurp(path);
  if (!text) {
    // the reader's message names the file already
    std::string m = text.error().message;
    const std::string prefix = path.string() + ": ";
    if (m.rfind(prefix, 0) == 0) m.erase(0, prefix.size());
    return {{path.string(), 0, 0, "", m}};
  }
  return check_config_text(*text, path.string());
}

Expected<Config> with_value(const Config& config, std::string_view dotted_key,
                            std::string_view yaml_value) {
  const std::string key(dotted_key);
  YAML::Node root;
  YAML::Node value;
  try {
    root = YAML::Load(to_yaml(config));
    value = YAML::Load(std::string(yaml_value));
  } catch (const YAML::Exception& e) {
    return unexpected(ErrorCode::InvalidArgument,
                      key + ": the value '" + std::string(yaml_value) + "' is not YAML: " + e.msg);
  }
  // walk to the key's parent; every part must exist (a typo is an error, not a new key)
  std::size_t begin = 0;
  std::vector<std::string> parts;
  for (;;) {
    const std::size_t dot = key.find('.', begin);
    parts.push_back(key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin));
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  YAML::Node node;
  node.reset(root);  // (assigning a Node would overwrite the node it refers to)
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    walked += (walked.empty() ? "" : ".") + parts[i];
    if (!node.IsMap() || !node[parts[i]]) {
      return unexpected(ErrorCode::InvalidArgument,
                        "unknown config key '" + walked + "' (in '" + key + "')");
    }
    if (i + 1 == parts.size()) {
      if (node[parts[i]].IsMap()) {
        return unexpected(ErrorCode::InvalidArgument, "'" + key + "' is a section, not a value");
      }
      node[parts[i]] = value;
    } else {
      node.reset(node[parts[i]]);
    }
  }
  YAML::Emitter out;
  out << root;
  return parse_config(out.c_str(), config.source + " with " + key + "=" + std::string(yaml_value));
}

std::string to_yaml(const Config& config) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::Comment("effective configuration written by iadctl (from " + config.source + ")");
  e << YAML::BeginMap;
  Writer w(e);
  Config copy = config;
  visit_config(w, copy);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

Expected<void> write_config(const std::filesystem::path& path, const Config& config) {
  return write_text(path, to_yaml(config));
}

std::string config_reference_markdown() {
  std::ostringstream os;
  os << "# Configuration reference\n\n"
        "Generated by `iadctl check-config --reference` from the schema in\n"
        "`src/io/config_schema.hpp`; a test keeps this file equal to that output.\n\n"
        "Every key is required (a config says everything it relies on); unknown, duplicate,\n"
        "mistyped and out-of-range keys are errors with file, line and key path. A per-axis\n"
        "value is one number for every axis or a list of four in the order x, y, z, theta.\n"
        "For theta read m as rad, N as N·m and kg as kg·m². The default is the value a\n"
        "default-constructed `Params` holds in the code; `configs/iad4.yaml` gives the\n"
        "paper's device with the source of every value.\n";
  Config c;
  Reference ref(os);
  visit_config(ref, c);
  return os.str();
}

}  // namespace iad::io
