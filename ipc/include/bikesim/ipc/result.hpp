#pragma once
// A value or an error with a human-readable message (C++20 has no std::expected). Used by the non-RT parts of
// ipc: attaching, creating, opening. Nothing here is used on the RT path.
#include <string>
#include <utility>
#include <variant>

namespace bikesim::ipc {

enum class ErrorCode {
  kMissing,              // the file / socket does not exist (daemon not running)
  kTooSmall,             // file smaller than the header declares (truncated)
  kBadMagic,             // not a bikesim state ring
  kNotReady,             // the writer has not finished initializing the header yet
  kIncompatibleVersion,  // major version differs
  kBadLayout,            // header fields inconsistent (slot size, count, header size)
  kSchemaMismatch,       // CycleRecord field list differs (tool and daemon built from different sources)
  kStale,                // heartbeat too old: the daemon is dead or hung
  kInUse,                // a live daemon owns the file / socket
  kPermission,           // EACCES / EPERM
  kConnectionRefused,    // socket exists but nobody listens
  kInvalidArgument,      // bad parameter
  kIo,                   // any other system error
  kExists,               // an output file already exists (recordings are never overwritten without --force)
  kUntrustedOwner,       // the file is owned by a user the daemon does not run as (docs/design.md §13)
};

struct Error {
  ErrorCode code = ErrorCode::kIo;
  std::string message;
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)
  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  const T& value() const& { return std::get<0>(v_); }
  T* operator->() { return &std::get<0>(v_); }
  T& operator*() { return std::get<0>(v_); }
  [[nodiscard]] const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT(google-explicit-constructor)
  [[nodiscard]] bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  [[nodiscard]] const Error& error() const { return error_; }

 private:
  Error error_{};
  bool ok_ = true;
};

}  // namespace bikesim::ipc
