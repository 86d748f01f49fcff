// Status: the value type for errors a user can cause (LevelDB style).
// A function that can fail returns Status and writes its result through an out-parameter.
#ifndef BEARINGDX_ENGINE_CORE_STATUS_H_
#define BEARINGDX_ENGINE_CORE_STATUS_H_

#include <string>
#include <string_view>
#include <utility>

namespace bdx {

class Status {
 public:
  // Codes mirror the gRPC ones the server maps them to.
  enum class Code {
    kOk = 0,
    kInvalidArgument,     // the caller's input is wrong; the message says which field and why
    kNotFound,            // a named thing (file, bearing, database version) does not exist
    kAlreadyExists,       // a thing to be created under a name exists already (build version)
    kFailedPrecondition,  // the system is not in a state to do this (e.g. no active build)
    kIoError,             // the operating system refused (open, read, write)
    kCorruption,          // a file exists but its content is not what it must be
    kResourceExhausted,   // a queue or limit is full
    kCancelled,           // the caller or a job cancel stopped the work
    kUnimplemented,
    kInternal,  // a bug: an invariant of ours failed
  };

  Status() = default;  // OK
  static Status Ok() { return Status(); }
  static Status InvalidArgument(std::string msg) {
    return {Code::kInvalidArgument, std::move(msg)};
  }
  static Status NotFound(std::string msg) { return {Code::kNotFound, std::move(msg)}; }
  static Status AlreadyExists(std::string msg) { return {Code::kAlreadyExists, std::move(msg)}; }
  static Status FailedPrecondition(std::string msg) {
    return {Code::kFailedPrecondition, std::move(msg)};
  }
  static Status IoError(std::string msg) { return {Code::kIoError, std::move(msg)}; }
  static Status Corruption(std::string msg) { return {Code::kCorruption, std::move(msg)}; }
  static Status ResourceExhausted(std::string msg) {
    return {Code::kResourceExhausted, std::move(msg)};
  }
  static Status Cancelled(std::string msg) { return {Code::kCancelled, std::move(msg)}; }
  static Status Unimplemented(std::string msg) { return {Code::kUnimplemented, std::move(msg)}; }
  static Status Internal(std::string msg) { return {Code::kInternal, std::move(msg)}; }

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }
  // "INVALID_ARGUMENT: samples[17] is NaN"; "OK" when ok.
  std::string ToString() const;
  // The same code with "<context>: " in front of the message; OK stays OK.
  Status WithContext(std::string_view context) const {
    if (ok()) return *this;
    return Status(code_, std::string(context) + ": " + message_);
  }

 private:
  Status(Code code, std::string msg) : code_(code), message_(std::move(msg)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

// "OK", "INVALID_ARGUMENT", ... (the gRPC spelling).
std::string_view StatusCodeToString(Status::Code code);

}  // namespace bdx

// Returns from the enclosing function when `expr` is not OK.
#define BDX_RETURN_IF_ERROR(expr)              \
  do {                                         \
    ::bdx::Status bdx_status_ = (expr);        \
    if (!bdx_status_.ok()) return bdx_status_; \
  } while (0)

#endif  // BEARINGDX_ENGINE_CORE_STATUS_H_
