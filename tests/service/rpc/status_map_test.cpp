// The one mapping to grpc::Status: every core StatusCode to its gRPC code with the message kept,
// and the transport's own refusals.
#include "server/rpc/status_map.hpp"

#include <gtest/gtest.h>

namespace rhizo::server {
namespace {

TEST(StatusMap, EveryCoreCodeMapsToItsGrpcCodeKeepingTheMessage) {
    const std::pair<StatusCode, grpc::StatusCode> pairs[] = {
        {StatusCode::kInvalidArgument, grpc::StatusCode::INVALID_ARGUMENT},
        {StatusCode::kFailedPrecondition, grpc::StatusCode::FAILED_PRECONDITION},
        {StatusCode::kUnstable, grpc::StatusCode::INVALID_ARGUMENT},
        {StatusCode::kCancelled, grpc::StatusCode::CANCELLED},
        {StatusCode::kDataLoss, grpc::StatusCode::DATA_LOSS},
        {StatusCode::kResourceExhausted, grpc::StatusCode::RESOURCE_EXHAUSTED},
        {StatusCode::kNotFound, grpc::StatusCode::NOT_FOUND},
        {StatusCode::kInternal, grpc::StatusCode::INTERNAL},
    };
    for (const auto& [core, grpcCode] : pairs) {
        const grpc::Status s = toGrpc(Status(core, "spec.x = 1: why"));
        EXPECT_EQ(s.error_code(), grpcCode) << statusCodeName(core);
        EXPECT_EQ(s.error_message(), "spec.x = 1: why") << statusCodeName(core);
    }
    EXPECT_TRUE(toGrpc(Status::ok()).ok());
}

TEST(StatusMap, TheTransportsOwnRefusalsHaveTheirCodes) {
    const grpc::Status who = unauthenticated("no token");
    EXPECT_EQ(who.error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_EQ(who.error_message(), "no token");
    const grpc::Status later = unavailable("stopping");
    EXPECT_EQ(later.error_code(), grpc::StatusCode::UNAVAILABLE);
    EXPECT_EQ(later.error_message(), "stopping");
}

}  // namespace
}  // namespace rhizo::server
