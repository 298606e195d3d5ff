#pragma once
// What the converter tests share: a message parsed from JSON (a parse error fails the test) and
// the shape of a table of refused specs.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <string>

#include "core/base/status.hpp"

namespace rhizo::server::testing {

/// The message of type M that `json` spells; a parse error fails the calling test.
template <class M>
M parseJson(const std::string& json) {
    M message;
    const auto s = google::protobuf::util::JsonStringToMessage(json, &message);
    EXPECT_TRUE(s.ok()) << s.message() << " in " << json;
    return message;
}

/// A spec and what its converter answers: the code and the whole message.
struct RefusalCase {
    const char* json;
    StatusCode code;
    const char* message;
};

constexpr StatusCode kBad = StatusCode::kInvalidArgument;

}  // namespace rhizo::server::testing
