#pragma once
/// How the CLI fails: the exit codes it documents in `rhizo --help`, gRPC status codes printed by
/// name (`rhizo: NOT_FOUND: no job 'j-999'`), and "did you mean" suggestions by edit distance.
/// Thread-safety: pure functions (the printing ones write to stderr).

#include <grpcpp/grpcpp.h>

#include <string>
#include <string_view>
#include <vector>

namespace rhizo::cli {

/// The exit status of `rhizo`; one per kind of failure a script may want to tell apart.
enum ExitCode : int {
    kExitOk = 0,
    kExitOther = 1,            ///< any failure not listed below
    kExitUsage = 2,            ///< a bad command line (unknown command or flag, a missing argument)
    kExitInvalid = 3,          ///< INVALID_ARGUMENT, or a spec file that cannot be read or parsed
    kExitNotFound = 4,         ///< NOT_FOUND: no such job, or it has no data of the kind asked for
    kExitUnavailable = 5,      ///< UNAVAILABLE / DEADLINE_EXCEEDED: the server cannot be reached
    kExitDenied = 6,           ///< UNAUTHENTICATED / PERMISSION_DENIED, or an unreadable token file
    kExitJobUnsuccessful = 7,  ///< a watched job ended FAILED or CANCELLED
};

/// The text `rhizo --help` ends with.
extern const char* const kExitCodesHelp;

/// The name of a gRPC status code ("NOT_FOUND"), or its number when it has none.
std::string codeName(grpc::StatusCode code);

/// The exit code for a failed call.
int exitCodeOf(grpc::StatusCode code);

/// Prints `rhizo: NAME: message` to stderr (with a hint when the server cannot be reached at
/// `server`) and returns the exit code for `status`.
int failed(const grpc::Status& status, const std::string& server);

/// Prints `rhizo: message` to stderr and returns `code`.
int fail(int code, const std::string& message);

/// Levenshtein distance between `a` and `b` (bytes).
std::size_t editDistance(std::string_view a, std::string_view b);

/// The candidate nearest to `word`, or "" when none is close (at most a third of the word's
/// length, and at least 1, edits away).
std::string nearest(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace rhizo::cli
