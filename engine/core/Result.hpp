#pragma once
// The engine's error policy, in one place.
//
// Expected failures (a bad file, a truncated record, a cancelled job, an unsupported format)
// are *returned*: a function that can fail that way returns Result<T> or Status, and the
// Error inside carries one sentence a user can read ("bag.bag: chunk at byte 4096 is
// truncated"). Broken preconditions (a caller's bug) throw PreconditionError. The engine
// never aborts and never prints; the CLI and the GUI catch at their boundary.
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace traverse {

enum class ErrorKind {
  Invalid,      // the caller asked for something impossible (bad argument, bad range)
  Io,           // the file system refused (missing file, no permission, disk full)
  Format,       // the bytes are not what the format says (corrupt, truncated)
  Unsupported,  // valid input that this build cannot handle (e.g. LAZ without LASzip)
  Cancelled,    // the user cancelled through Progress
};

struct Error {
  ErrorKind kind = ErrorKind::Invalid;
  std::string message;  // one sentence, no trailing newline

  static Error invalid(std::string m) { return {ErrorKind::Invalid, std::move(m)}; }
  static Error io(std::string m) { return {ErrorKind::Io, std::move(m)}; }
  static Error format(std::string m) { return {ErrorKind::Format, std::move(m)}; }
  static Error unsupported(std::string m) { return {ErrorKind::Unsupported, std::move(m)}; }
  static Error cancelled() { return {ErrorKind::Cancelled, "cancelled by the user"}; }
};

// Thrown for programming errors only (a violated precondition), never for bad input.
class PreconditionError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  const T& value() const& { return std::get<0>(checked()); }
  T& value() & { return std::get<0>(checked()); }
  T&& value() && { return std::get<0>(std::move(checked())); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  const Error& error() const {
    if (ok()) throw PreconditionError("Result::error() called on a success");
    return std::get<1>(v_);
  }

 private:
  const std::variant<T, Error>& checked() const {
    if (!ok()) throw PreconditionError("Result::value() on a failure: " + std::get<1>(v_).message);
    return v_;
  }
  std::variant<T, Error>& checked() {
    if (!ok()) throw PreconditionError("Result::value() on a failure: " + std::get<1>(v_).message);
    return v_;
  }
  std::variant<T, Error> v_;
};

// Result without a value.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), failed_(true) {}  // NOLINT
  static Status success() { return {}; }

  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const Error& error() const {
    if (!failed_) throw PreconditionError("Status::error() called on a success");
    return error_;
  }

 private:
  Error error_;
  bool failed_ = false;
};

}  // namespace traverse

// Propagate a failure from a Status/Result expression to the caller.
#define TRAVERSE_TRY(expr)                                 \
  do {                                                     \
    auto traverse_try_status_ = (expr);                    \
    if (!traverse_try_status_.ok()) return traverse_try_status_.error(); \
  } while (false)
