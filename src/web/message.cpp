#include "iad/web/message.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <memory>

#include "iad/io/json.hpp"

namespace iad::web {
namespace {

// A JSON value of the small subset the page sends: objects, arrays, strings, numbers, bools
// and null, nested at most kDepth deep.
struct Value {
  enum class Kind { Null, Bool, Number, String, Array, Object } kind{Kind::Null};
  bool flag{false};
  double number{0.0};
  std::string text;
  std::vector<Value> items;       // an array's; an object's values
  std::vector<std::string> keys;  // an object's keys, in the order of its values
};

constexpr int kDepth = 4;

class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s) {}

  Expected<Value> document() {
    Value v;
    if (auto e = value(v, 0); !e) return unexpected(e.error());
    skip();
    if (i_ != s_.size()) return unexpected(fail("text after the JSON value").error());
    return v;
  }

 private:
  Expected<void> fail(const std::string& what) const {
    return unexpected(ErrorCode::InvalidArgument,
                      "malformed message: " + what + " at byte " + std::to_string(i_));
  }
  void skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r'))
      ++i_;
  }
  bool literal(std::string_view word) {
    if (s_.substr(i_, word.size()) != word) return false;
    i_ += word.size();
    return true;
  }

  Expected<void> value(Value& v, int depth) {
    if (depth > kDepth) return fail("nested too deep");
    skip();
    if (i_ >= s_.size()) return fail("a value expected");
    const char c = s_[i_];
    if (c == '{') return object(v, depth);
    if (c == '[') return array(v, depth);
    if (c == '"') {
      v.kind = Value::Kind::String;
      return string(v.text);
    }
    if (literal("true")) {
      v.kind = Value::Kind::Bool;
      v.flag = true;
      return {};
    }
    if (literal("false")) {
      v.kind = Value::Kind::Bool;
      return {};
    }
    if (literal("null")) return {};
    return number(v);
  }

  Expected<void> number(Value& v) {
    // JSON's grammar: -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
    const std::size_t start = i_;
    auto digits = [&] {
      const std::size_t d = i_;
      while (i_ < s_.size() && s_[i_] >= '0' && s_[i_] <= '9')
        ++i_;
      return i_ - d;
    };
    if (i_ < s_.size() && s_[i_] == '-') ++i_;
    const std::size_t int_start = i_;
    if (digits() == 0) return fail("a value expected");
    if (s_[int_start] == '0' && i_ - int_start > 1) return fail("a leading zero");
    if (i_ < s_.size() && s_[i_] == '.') {
      ++i_;
      if (digits() == 0) return fail("digits after '.'");
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      if (digits() == 0) return fail("digits in the exponent");
    }
    double x = 0.0;
    const auto r = std::from_chars(s_.data() + start, s_.data() + i_, x);
    if (r.ec != std::errc() || !std::isfinite(x)) return fail("a number out of range");
    v.kind = Value::Kind::Number;
    v.number = x;
    return {};
  }

  Expected<void> string(std::string& out) {
    ++i_;  // the opening quote
    while (i_ < s_.size()) {
      const char c = s_[i_++];
      if (c == '"') return {};
      if (static_cast<unsigned char>(c) < 0x20) return fail("a control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) break;
      const char e = s_[i_++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          // ASCII only: the page's strings are names and fault specs
          unsigned code = 0;
          if (i_ + 4 > s_.size()) return fail("a short \\u escape");
          const auto r = std::from_chars(s_.data() + i_, s_.data() + i_ + 4, code, 16);
          if (r.ptr != s_.data() + i_ + 4) return fail("a bad \\u escape");
          if (code == 0 || code > 0x7f) return fail("a \\u escape beyond ASCII");
          out += static_cast<char>(code);
          i_ += 4;
          break;
        }
        default:
          return fail("an unknown escape");
      }
    }
    return fail("an unterminated string");
  }

  Expected<void> array(Value& v, int depth) {
    v.kind = Value::Kind::Array;
    ++i_;
    skip();
    if (i_ < s_.size() && s_[i_] == ']') {
      ++i_;
      return {};
    }
    for (;;) {
      if (v.items.size() >= 16) return fail("an array of more than 16 items");
      Value item;
      if (auto e = value(item, depth + 1); !e) return e;
      v.items.push_back(std::move(item));
      skip();
      if (i_ >= s_.size()) return fail("an unterminated array");
      if (s_[i_] == ']') {
        ++i_;
        return {};
      }
      if (s_[i_] != ',') return fail("',' or ']' expected");
      ++i_;
    }
  }

  Expected<void> object(Value& v, int depth) {
    v.kind = Value::Kind::Object;
    ++i_;
    skip();
    if (i_ < s_.size() && s_[i_] == '}') {
      ++i_;
      return {};
    }
    for (;;) {
      skip();
      if (i_ >= s_.size() || s_[i_] != '"') return fail("a key expected");
      std::string key;
      if (auto e = string(key); !e) return e;
      for (const auto& k : v.keys) {
        if (k == key) return fail("the key '" + key + "' twice");
      }
      skip();
      if (i_ >= s_.size() || s_[i_] != ':') return fail("':' expected");
      ++i_;
      Value item;
      if (auto e = value(item, depth + 1); !e) return e;
      v.keys.push_back(std::move(key));
      v.items.push_back(std::move(item));
      skip();
      if (i_ >= s_.size()) return fail("an unterminated object");
      if (s_[i_] == '}') {
        ++i_;
        return {};
      }
      if (s_[i_] != ',') return fail("',' or '}' expected");
      ++i_;
    }
  }

  std::string_view s_;
  std::size_t i_{0};
};

const Value* member(const Value& o, std::string_view key) {
  for (std::size_t i = 0; i < o.keys.size(); ++i) {
    if (o.keys[i] == key) return &o.items[i];
  }
  return nullptr;
}

Error bad(const std::string& what) {
  return Error{ErrorCode::InvalidArgument, what};
}

// the keys of a message of this type: exactly these, no others
Expected<void> keys_are(const Value& o, std::initializer_list<std::string_view> keys,
                        std::string_view type) {
  for (const auto& m : o.keys) {
    bool known = false;
    for (auto k : keys)
      known = known || m == k;
    if (!known)
      return unexpected(bad("a " + std::string(type) + " message has no key '" + m + "'"));
  }
  for (auto k : keys) {
    if (member(o, k) == nullptr)
      return unexpected(bad("a " + std::string(type) + " message needs '" + std::string(k) + "'"));
  }
  return {};
}

}  // namespace

Expected<ClientMessage> parse_client_message(std::string_view text) {
  if (text.size() > kMessageMax) {
    return unexpected(bad("a message of " + std::to_string(text.size()) + " bytes (at most " +
                          std::to_string(kMessageMax) + ")"));
  }
  auto doc = Parser(text).document();
  if (!doc) return unexpected(doc.error());
  if (doc->kind != Value::Kind::Object) return unexpected(bad("a message is a JSON object"));
  const Value* type = member(*doc, "type");
  if (type == nullptr || type->kind != Value::Kind::String)
    return unexpected(bad("a message needs a \"type\" string"));
  const std::string& t = type->text;
  if (t == "force") {
    if (auto k = keys_are(*doc, {"type", "value"}, t); !k) return unexpected(k.error());
    const Value& v = *member(*doc, "value");
    if (v.kind != Value::Kind::Array || v.items.size() != 4)
      return unexpected(bad("force: \"value\" is an array of 4 numbers"));
    ForceMessage f;
    for (std::size_t i = 0; i < 4; ++i) {
      if (v.items[i].kind != Value::Kind::Number)
        return unexpected(bad("force: \"value\" is an array of 4 numbers"));
      f.value[i] = v.items[i].number;
    }
    return ClientMessage(f);
  }
  if (t == "set") {
    if (auto k = keys_are(*doc, {"type", "key", "value"}, t); !k) return unexpected(k.error());
    const Value& key = *member(*doc, "key");
    const Value& v = *member(*doc, "value");
    if (key.kind != Value::Kind::String) return unexpected(bad("set: \"key\" is a string"));
    SetMessage s;
    s.key = key.text;
    switch (v.kind) {
      case Value::Kind::String:
        s.value = v.text;
        break;
      case Value::Kind::Bool:
        s.value = v.flag;
        break;
      case Value::Kind::Number:
        s.value = v.number;
        break;
      case Value::Kind::Array: {
        std::vector<double> xs;
        for (const auto& item : v.items) {
          if (item.kind != Value::Kind::Number)
            return unexpected(bad("set: an array value holds numbers only"));
          xs.push_back(item.number);
        }
        s.value = std::move(xs);
        break;
      }
      default:
        return unexpected(bad("set: \"value\" is a string, a bool, a number or an array"));
    }
    return ClientMessage(std::move(s));
  }
  if (t == "fault") {
    if (auto k = keys_are(*doc, {"type", "spec"}, t); !k) return unexpected(k.error());
    const Value& spec = *member(*doc, "spec");
    if (spec.kind != Value::Kind::String) return unexpected(bad("fault: \"spec\" is a string"));
    return ClientMessage(FaultMessage{spec.text});
  }
  if (t == "reset_faults") {
    if (auto k = keys_are(*doc, {"type"}, t); !k) return unexpected(k.error());
    return ClientMessage(ResetMessage{});
  }
  return unexpected(bad("an unknown message type '" + t + "'"));
}

std::string json_array(const double* values, std::size_t n) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) s += ',';
    s += io::json_number(values[i]);
  }
  s += ']';
  return s;
}

}  // namespace iad::web
