#pragma once
// A value or an error message. Readers return this instead of throwing so that bad input is an
// ordinary outcome the caller reports (the message names the file and the problem).
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace rvx {

struct Error {
  std::string message;  // the file or field, and the problem
  // The request or settings field at fault ("step_mm", "label_table_path"), when there is one:
  // the command line maps it to its flag (cli/options.h), the application to its control.
  std::string field = {};
};

// An error about `field`: "field: problem".
inline Error field_error(const std::string& field, const std::string& problem) {
  return Error{field + ": " + problem, field};
}

template <class T>
class Result {
 public:
  Result(T value) : state_(std::move(value)) {}
  Result(Error error) : state_(std::move(error)) {}

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(state_); }
  const T& value() const& { return std::get<0>(state_); }
  T&& value() && { return std::get<0>(std::move(state_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  const std::string& error() const { return std::get<1>(state_).message; }
  const Error& error_value() const { return std::get<1>(state_); }

 private:
  std::variant<T, Error> state_;
};

// For operations that produce nothing but can fail.
struct Ok {};
using Status = Result<Ok>;

}  // namespace rvx
