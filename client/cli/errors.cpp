#include "client/cli/errors.hpp"

#include <algorithm>
#include <cstdio>

namespace rhizo::cli {

const char* const kExitCodesHelp =
    "Exit codes:\n"
    "  0  ok\n"
    "  1  other failure\n"
    "  2  usage: unknown command or flag, missing argument\n"
    "  3  invalid argument (the server's INVALID_ARGUMENT, or a spec file that cannot be read\n"
    "     or parsed)\n"
    "  4  not found (no such job, or it has no series / trajectories)\n"
    "  5  unavailable (the server cannot be reached within --connect-timeout, or a deadline\n"
    "     passed)\n"
    "  6  unauthenticated or permission denied (or an unreadable --token-file)\n"
    "  7  a watched job ended FAILED or CANCELLED\n"
    "  130  watch stopped by Ctrl-C (the job goes on)\n";

std::string codeName(grpc::StatusCode code) {
    switch (code) {
        case grpc::StatusCode::OK:
            return "OK";
        case grpc::StatusCode::CANCELLED:
            return "CANCELLED";
        case grpc::StatusCode::UNKNOWN:
            return "UNKNOWN";
        case grpc::StatusCode::INVALID_ARGUMENT:
            return "INVALID_ARGUMENT";
        case grpc::StatusCode::DEADLINE_EXCEEDED:
            return "DEADLINE_EXCEEDED";
        case grpc::StatusCode::NOT_FOUND:
            return "NOT_FOUND";
        case grpc::StatusCode::ALREADY_EXISTS:
            return "ALREADY_EXISTS";
        case grpc::StatusCode::PERMISSION_DENIED:
            return "PERMISSION_DENIED";
        case grpc::StatusCode::UNAUTHENTICATED:
            return "UNAUTHENTICATED";
        case grpc::StatusCode::RESOURCE_EXHAUSTED:
            return "RESOURCE_EXHAUSTED";
        case grpc::StatusCode::FAILED_PRECONDITION:
            return "FAILED_PRECONDITION";
        case grpc::StatusCode::ABORTED:
            return "ABORTED";
        case grpc::StatusCode::OUT_OF_RANGE:
            return "OUT_OF_RANGE";
        case grpc::StatusCode::UNIMPLEMENTED:
            return "UNIMPLEMENTED";
        case grpc::StatusCode::INTERNAL:
            return "INTERNAL";
        case grpc::StatusCode::UNAVAILABLE:
            return "UNAVAILABLE";
        case grpc::StatusCode::DATA_LOSS:
            return "DATA_LOSS";
        default:
            return std::to_string(static_cast<int>(code));
    }
}

int exitCodeOf(grpc::StatusCode code) {
    switch (code) {
        case grpc::StatusCode::OK:
            return kExitOk;
        case grpc::StatusCode::INVALID_ARGUMENT:
        case grpc::StatusCode::OUT_OF_RANGE:
            return kExitInvalid;
        case grpc::StatusCode::NOT_FOUND:
            return kExitNotFound;
        case grpc::StatusCode::UNAVAILABLE:
        case grpc::StatusCode::DEADLINE_EXCEEDED:
            return kExitUnavailable;
        case grpc::StatusCode::UNAUTHENTICATED:
        case grpc::StatusCode::PERMISSION_DENIED:
            return kExitDenied;
        default:
            return kExitOther;
    }
}

int failed(const grpc::Status& status, const std::string& server) {
    std::string message = status.error_message();
    if (status.error_code() == grpc::StatusCode::UNAVAILABLE ||
        status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
        message += message.find(server) == std::string::npos
                       ? " (is rhizod running at " + server + "?)"
                       : " (is rhizod running?)";
    }
    std::fprintf(stderr, "rhizo: %s: %s\n", codeName(status.error_code()).c_str(), message.c_str());
    return exitCodeOf(status.error_code());
}

int fail(int code, const std::string& message) {
    std::fprintf(stderr, "rhizo: %s\n", message.c_str());
    return code;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = above;
        }
    }
    return row[b.size()];
}

std::string nearest(std::string_view word, const std::vector<std::string>& candidates) {
    const std::size_t limit = std::max<std::size_t>(1, word.size() / 3);
    std::string best;
    std::size_t bestDistance = limit + 1;
    for (const auto& c : candidates) {
        const std::size_t d = editDistance(word, c);
        if (d < bestDistance) {
            bestDistance = d;
            best = c;
        }
    }
    return best;
}

}  // namespace rhizo::cli
