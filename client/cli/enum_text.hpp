#pragma once
/// How the CLI prints a rhizo.v1 enum value: its name without the enum's prefix ("SUCCEEDED" for
/// JOB_STATE_SUCCEEDED). A value this client does not know — one a newer server sends — prints
/// as its number. Thread-safety: pure functions.

#include <google/protobuf/generated_enum_reflection.h>

#include <string>
#include <string_view>

#include "rhizo/v1/jobs.pb.h"

namespace rhizo::cli {

/// `value`'s name with `prefix` removed, or its number when `E` has no such value.
template <class E>
std::string enumText(E value, std::string_view prefix) {
    const auto* known = google::protobuf::GetEnumDescriptor<E>()->FindValueByNumber(value);
    if (known == nullptr) return std::to_string(static_cast<int>(value));
    std::string_view name = known->name();
    if (name.substr(0, prefix.size()) == prefix) name.remove_prefix(prefix.size());
    return std::string(name);
}

inline std::string stateText(v1::JobState s) { return enumText(s, "JOB_STATE_"); }
inline std::string kindText(v1::JobKind k) { return enumText(k, "JOB_KIND_"); }

}  // namespace rhizo::cli
