#pragma once
/// The stored form of a spec: protobuf's JSON mapping with proto field names and every field
/// printed (deterministic: fields in number order), and the spec hash over it. Thread-safety:
/// pure functions.

#include <string>
#include <vector>

#include "core/base/status.hpp"
#include "rhizo/v1/jobs.pb.h"

namespace rhizo::server {

std::string toJson(const google::protobuf::Message& message);
/// Strict: unknown fields are errors (kInvalidArgument naming `what`).
Status fromJson(const std::string& json, google::protobuf::Message& message,
                const std::string& what);
/// Hex FNV-1a 64 of the model version, the kind, the resolved spec and the inputs' hashes.
std::string specHash(const std::string& modelVersion, int kind, const std::string& json,
                     const std::vector<std::string>& inputHashes);

}  // namespace rhizo::server
