#include "iad/io/json.hpp"

#include "iad/io/files.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>

namespace iad::io {

std::string json_quote(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void JsonTree::set(std::string dotted_key, JsonScalar value) {
  for (auto& [k, v] : entries_) {
    if (k == dotted_key) {
      v = std::move(value);
      return;
    }
  }
  entries_.emplace_back(std::move(dotted_key), std::move(value));
}

const JsonScalar* JsonTree::find(std::string_view dotted_key) const {
  for (const auto& [k, v] : entries_) {
    if (k == dotted_key) return &v;
  }
  return nullptr;
}

void JsonTree::merge(const std::string& prefix, const JsonTree& other) {
  for (const auto& [k, v] : other.entries_)
    set(prefix.empty() ? k : prefix + "." + k, v);
}

namespace {

struct Node {
  std::vector<std::pair<std::string, std::unique_ptr<Node>>> children;
  const JsonScalar* value{nullptr};
  Node* child(const std::string& name) {
    for (auto& [n, c] : children) {
      if (n == name) return c.get();
    }
    children.emplace_back(name, std::make_unique<Node>());
    return children.back().second.get();
  }
};

void emit(const Node& n, int depth, std::string& out) {
  if (n.value != nullptr && n.children.empty()) {
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) {
            out += json_number(v);
          } else if constexpr (std::is_same_v<T, bool>) {
            out += v ? "true" : "false";
          } else if constexpr (std::is_same_v<T, JsonStrings>) {
            out += "[";
            for (std::size_t i = 0; i < v.size(); ++i)
              out += (i ? ", " : "") + json_quote(v[i]);
            out += "]";
          } else {
            out += json_quote(v);
          }
        },
        *n.value);
    return;
  }
  out += "{";
  const std::string pad(static_cast<std::size_t>(2 * (depth + 1)), ' ');
  for (std::size_t i = 0; i < n.children.size(); ++i) {
    out += i ? ",\n" : "\n";
    out += pad;
    out += json_quote(n.children[i].first);
    out += ": ";
    emit(*n.children[i].second, depth + 1, out);
  }
  if (!n.children.empty()) {
    out += '\n';
    out.append(static_cast<std::size_t>(2 * depth), ' ');
  }
  out += "}";
}

}  // namespace

std::string JsonTree::dump() const {
  Node root;
  for (const auto& [k, v] : entries_) {
    Node* n = &root;
    std::size_t start = 0;
    for (;;) {
      const std::size_t dot = k.find('.', start);
      n = n->child(k.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    n->value = &v;
  }
  std::string out;
  emit(root, 0, out);
  out += '\n';
  return out;
}

Expected<void> write_text(const std::filesystem::path& path, const std::string& text) {
  auto file = OutputFile::create(path);  // a temporary file, renamed over the target at the end
  if (!file) return unexpected(file.error());
  {
    std::ofstream out(file->write_path(), std::ios::binary);
    if (!out) return unexpected(ErrorCode::IoError, path.string() + ": cannot open for writing");
    out << text;
    out.close();
    if (!out) return unexpected(ErrorCode::IoError, path.string() + ": write error");
  }
  return file->commit();
}

}  // namespace iad::io
