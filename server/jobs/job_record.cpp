#include "server/jobs/job_record.hpp"

#include <cstdlib>

namespace rhizo::server {

namespace {
constexpr const char* kKindNames[] = {"unspecified", "specimen", "growth",
                                      "pullout",     "shear",    "sweep"};
constexpr const char* kStateNames[] = {"unspecified", "queued", "running",
                                       "succeeded",   "failed", "cancelled"};
}  // namespace

const char* kindName(JobKind kind) noexcept { return kKindNames[static_cast<int>(kind)]; }
const char* stateName(JobState state) noexcept { return kStateNames[static_cast<int>(state)]; }

JobKind kindFromName(const std::string& name) noexcept {
    for (int k = 1; k < 6; ++k) {
        if (name == kKindNames[k]) return static_cast<JobKind>(k);
    }
    return JobKind::kUnspecified;
}

JobState stateFromName(const std::string& name) noexcept {
    for (int k = 1; k < 6; ++k) {
        if (name == kStateNames[k]) return static_cast<JobState>(k);
    }
    return JobState::kUnspecified;
}

std::string formatJobId(JobId id) { return "j-" + std::to_string(id); }

JobId parseJobId(const std::string& text) noexcept {
    const std::string digits = text.rfind("j-", 0) == 0 ? text.substr(2) : text;
    if (digits.empty() || digits.size() > 18) return 0;
    for (char c : digits) {
        if (c < '0' || c > '9') return 0;
    }
    return std::strtoll(digits.c_str(), nullptr, 10);
}

}  // namespace rhizo::server
