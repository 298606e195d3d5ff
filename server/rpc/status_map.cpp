#include "server/rpc/status_map.hpp"

namespace rhizo::server {

grpc::Status toGrpc(const Status& s) {
    switch (s.code()) {
        case StatusCode::kOk:
            return grpc::Status::OK;
        case StatusCode::kInvalidArgument:
            return {grpc::StatusCode::INVALID_ARGUMENT, s.message()};
        case StatusCode::kFailedPrecondition:
            return {grpc::StatusCode::FAILED_PRECONDITION, s.message()};
        case StatusCode::kUnstable:
            return {grpc::StatusCode::INVALID_ARGUMENT, s.message()};
        case StatusCode::kCancelled:
            return {grpc::StatusCode::CANCELLED, s.message()};
        case StatusCode::kDataLoss:
            return {grpc::StatusCode::DATA_LOSS, s.message()};
        case StatusCode::kResourceExhausted:
            return {grpc::StatusCode::RESOURCE_EXHAUSTED, s.message()};
        case StatusCode::kNotFound:
            return {grpc::StatusCode::NOT_FOUND, s.message()};
        case StatusCode::kInternal:
            return {grpc::StatusCode::INTERNAL, s.message()};
    }
    return {grpc::StatusCode::UNKNOWN, s.message()};
}

grpc::Status unauthenticated(std::string message) {
    return {grpc::StatusCode::UNAUTHENTICATED, std::move(message)};
}

grpc::Status permissionDenied(std::string message) {
    return {grpc::StatusCode::PERMISSION_DENIED, std::move(message)};
}

grpc::Status unavailable(std::string message) {
    return {grpc::StatusCode::UNAVAILABLE, std::move(message)};
}

}  // namespace rhizo::server
