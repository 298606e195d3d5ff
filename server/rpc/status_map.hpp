#pragma once
/// The one mapping from the core's Status to grpc::Status (STYLE.md: exactly one function).

#include <grpcpp/support/status.h>

#include "core/base/status.hpp"

namespace rhizo::server {

grpc::Status toGrpc(const Status& status);

}  // namespace rhizo::server
