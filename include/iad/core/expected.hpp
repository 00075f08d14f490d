#pragma once
/// Expected<T>: a value or an Error, for construction, configuration and files (never in step()).
///
/// A small stand-in for std::expected (C++23) / tl::expected, which Debian 12 does not package.

#include <string>
#include <utility>
#include <variant>

namespace iad {

enum class ErrorCode {
  InvalidArgument,  ///< a parameter out of range or inconsistent
  ParseError,       ///< a file that is not of the expected format
  IoError,          ///< a file that cannot be opened, read or written
  RunFailed,        ///< a run that could not complete
};

struct Error {
  ErrorCode code{ErrorCode::InvalidArgument};
  std::string message;  ///< names the file, line and key path where there is one
};

template <class E>
struct Unexpected {
  E error;
};

inline Unexpected<Error> unexpected(Error e) {
  return {std::move(e)};
}
inline Unexpected<Error> unexpected(ErrorCode code, std::string message) {
  return {Error{code, std::move(message)}};
}

template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : data_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit
  Expected(Unexpected<Error> e) : data_(std::in_place_index<1>, std::move(e.error)) {}  // NOLINT

  bool has_value() const noexcept { return data_.index() == 0; }
  explicit operator bool() const noexcept { return has_value(); }

  T& value() & { return std::get<0>(data_); }
  const T& value() const& { return std::get<0>(data_); }
  T&& value() && { return std::get<0>(std::move(data_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const& { return std::get<1>(data_); }

 private:
  std::variant<T, Error> data_;
};

/// Expected<void>: success or an Error.
template <>
class [[nodiscard]] Expected<void> {
 public:
  Expected() = default;
  Expected(Unexpected<Error> e) : error_(std::move(e.error)), ok_(false) {}  // NOLINT: implicit

  bool has_value() const noexcept { return ok_; }
  explicit operator bool() const noexcept { return ok_; }
  const Error& error() const& { return error_; }

 private:
  Error error_{};
  bool ok_{true};
};

}  // namespace iad
