#pragma once
/// Every grpc::Status the server sends is made here (STYLE.md: exactly one mapping): the core's
/// Status through `toGrpc`, and the refusals that belong to the transport alone (no core
/// StatusCode names them). Handlers build a core Status (`invalidArgument(...)`) and map it.

#include <grpcpp/support/status.h>

#include <string>

#include "core/base/status.hpp"

namespace rhizo::server {

grpc::Status toGrpc(const Status& status);

/// A call without the bearer token the server needs, or with another one.
grpc::Status unauthenticated(std::string message);

/// An authenticated caller who may not do this (cancel another user's job).
grpc::Status permissionDenied(std::string message);

/// The server is stopping; the call may be retried once it is back.
grpc::Status unavailable(std::string message);

}  // namespace rhizo::server
