#include "iad/core/validation.hpp"

#include <cstdio>

namespace iad {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

Validator::Validator(Validator&& other) noexcept
    : own_(std::move(other.own_)), prefix_(std::move(other.prefix_)) {
  list_ = other.list_ == &other.own_ ? &own_ : other.list_;
}

Validator Validator::child(std::string_view name) {
  return Validator(list_, full(name));
}

std::string Validator::full(std::string_view key) const {
  if (prefix_.empty()) return std::string(key);
  if (key.empty()) return prefix_;
  if (key.front() == '[') return prefix_ + std::string(key);
  return prefix_ + "." + std::string(key);
}

std::string Validator::indexed(std::string_view key, int i) {
  return std::string(key) + "[" + std::to_string(i) + "]";
}

void Validator::fail(std::string_view key, std::string message) {
  list_->push_back({full(key), std::move(message)});
}

void Validator::finite(std::string_view key, double v) {
  if (!std::isfinite(v)) fail(key, "must be finite (got " + format_number(v) + ")");
}

void Validator::positive(std::string_view key, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) fail(key, "must be > 0 (got " + format_number(v) + ")");
}

void Validator::non_negative(std::string_view key, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) fail(key, "must be >= 0 (got " + format_number(v) + ")");
}

void Validator::in_range(std::string_view key, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    fail(key, "must be in [" + format_number(lo) + ", " + format_number(hi) + "] (got " +
                  format_number(v) + ")");
  }
}

void Validator::cutoff(std::string_view key, double f, double period) {
  if (!(f >= 0.0 && f < 0.5 / period)) {
    fail(key,
         "must be in [0, " + format_number(0.5 / period) + ") Hz (got " + format_number(f) + ")");
  }
}

Error Validator::to_error(std::string_view what) const {
  std::string msg(what);
  msg += ": ";
  for (std::size_t i = 0; i < list_->size(); ++i) {
    if (i > 0) msg += "; ";
    msg += (*list_)[i].path + ": " + (*list_)[i].message;
  }
  return {ErrorCode::InvalidArgument, msg};
}

}  // namespace iad
