#pragma once
/// Errors as values. A `Status` is either ok or a code plus a message that names the offending
/// field (with its value and allowed range) or the physical cause. `Result<T>` holds a value or
/// a non-ok status. Neither throws. Thread-safety: plain values, copy freely.

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace rhizo {

enum class StatusCode {
    kOk = 0,
    kInvalidArgument,     ///< a spec or input field is out of range or inconsistent
    kFailedPrecondition,  ///< the call does not fit the current state
    kUnstable,            ///< the simulation went (or would go) numerically unstable
    kCancelled,           ///< stopped cooperatively on request
    kDataLoss,            ///< a checkpoint or file is corrupt, truncated or of the wrong version
    kResourceExhausted,   ///< a size limit was hit
    kNotFound,
    kInternal,
};

/// Short name of a code ("INVALID_ARGUMENT"), for messages.
const char* statusCodeName(StatusCode code) noexcept;

class [[nodiscard]] Status {
public:
    Status() = default;
    Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

    static Status ok() { return {}; }
    bool isOk() const noexcept { return code_ == StatusCode::kOk; }
    explicit operator bool() const noexcept { return isOk(); }
    StatusCode code() const noexcept { return code_; }
    const std::string& message() const noexcept { return message_; }
    /// "INVALID_ARGUMENT: radius -1 m must be > 0".
    std::string toString() const;

private:
    StatusCode code_ = StatusCode::kOk;
    std::string message_;
};

inline Status invalidArgument(std::string message) {
    return {StatusCode::kInvalidArgument, std::move(message)};
}
inline Status failedPrecondition(std::string message) {
    return {StatusCode::kFailedPrecondition, std::move(message)};
}
inline Status unstable(std::string message) { return {StatusCode::kUnstable, std::move(message)}; }
inline Status dataLoss(std::string message) { return {StatusCode::kDataLoss, std::move(message)}; }
inline Status cancelled(std::string message) {
    return {StatusCode::kCancelled, std::move(message)};
}

template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
    Result(Status status) : status_(std::move(status)) {  // NOLINT: implicit by design
        assert(!status_.isOk() && "a Result built from a Status must carry an error");
    }

    bool isOk() const noexcept { return value_.has_value(); }
    explicit operator bool() const noexcept { return isOk(); }
    const Status& status() const noexcept { return status_; }
    T& value() & {
        assert(isOk());
        return *value_;
    }
    const T& value() const& {
        assert(isOk());
        return *value_;
    }
    T&& value() && {
        assert(isOk());
        return std::move(*value_);
    }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

private:
    std::optional<T> value_;
    Status status_;
};

/// Returns early from the enclosing function when `expr` yields a non-ok Status.
#define RHIZO_RETURN_IF_ERROR(expr)            \
    do {                                       \
        ::rhizo::Status rhizoStatus_ = (expr); \
        if (!rhizoStatus_.isOk()) return rhizoStatus_; \
    } while (false)

}  // namespace rhizo
