#include "core/base/status.hpp"

namespace rhizo {

const char* statusCodeName(StatusCode code) noexcept {
    switch (code) {
        case StatusCode::kOk: return "OK";
        case StatusCode::kInvalidArgument: return "INVALID_ARGUMENT";
        case StatusCode::kFailedPrecondition: return "FAILED_PRECONDITION";
        case StatusCode::kUnstable: return "UNSTABLE";
        case StatusCode::kCancelled: return "CANCELLED";
        case StatusCode::kDataLoss: return "DATA_LOSS";
        case StatusCode::kResourceExhausted: return "RESOURCE_EXHAUSTED";
        case StatusCode::kNotFound: return "NOT_FOUND";
        case StatusCode::kInternal: return "INTERNAL";
    }
    return "UNKNOWN";
}

std::string Status::toString() const {
    if (isOk()) return "OK";
    return std::string(statusCodeName(code_)) + ": " + message_;
}

}  // namespace rhizo
