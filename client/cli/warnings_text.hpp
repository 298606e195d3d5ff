#pragma once
/// How the CLI prints a job's state with its warnings: "j-3 SUCCEEDED, 2 warnings: <error>" and
/// one line per warning, "  warning not_quasi_static: <message> (value 0.0123, limit 0.001 1)".
/// Thread-safety: pure functions.

#include <google/protobuf/repeated_ptr_field.h>

#include <cstdio>
#include <string>

#include "client/cli/enum_text.hpp"
#include "rhizo/v1/jobs.pb.h"

namespace rhizo::cli {

/// "j-3 SUCCEEDED", then ", 1 warning" / ", 2 warnings" when there are any, then ": error".
inline std::string stateLine(const std::string& id, v1::JobState state, int warnings,
                             const std::string& error) {
    std::string line = id + " " + stateText(state);
    if (warnings > 0) {
        line += ", " + std::to_string(warnings) + (warnings == 1 ? " warning" : " warnings");
    }
    if (!error.empty()) line += ": " + error;
    return line;
}

/// "  warning <code>[/<reason>]: <message> (value <v>, limit <l> <unit>)".
inline std::string warningLine(const v1::Warning& w) {
    char numbers[96];
    std::snprintf(numbers, sizeof numbers, " (value %.6g, limit %.6g %s)", w.value(), w.limit(),
                  w.unit().c_str());
    return "  warning " + w.code() + (w.reason().empty() ? "" : "/" + w.reason()) + ": " +
           w.message() + numbers;
}

/// The warnings from index `from` on, one line each (with its newline).
inline std::string warningLines(const google::protobuf::RepeatedPtrField<v1::Warning>& warnings,
                                int from = 0) {
    std::string out;
    for (int k = from; k < warnings.size(); ++k) out += warningLine(warnings.Get(k)) + "\n";
    return out;
}

}  // namespace rhizo::cli
