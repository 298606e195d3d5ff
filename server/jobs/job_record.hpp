#pragma once
/// The server's view of a job, free of gRPC and protobuf so that the store, the scheduler and
/// the executor can be tested alone (and under ThreadSanitizer). Enum values equal the
/// rhizo.v1 proto enums. Times are Unix seconds (UTC). Thread-safety: plain values.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace rhizo::server {

enum class JobKind : int { kUnspecified = 0, kSpecimen, kGrowth, kPullout, kShear, kSweep };
enum class JobState : int { kUnspecified = 0, kQueued, kRunning, kSucceeded, kFailed, kCancelled };

using JobId = std::int64_t;  ///< > 0; shown to users as "j-<n>"

inline bool isFinal(JobState s) noexcept {
    return s == JobState::kSucceeded || s == JobState::kFailed || s == JobState::kCancelled;
}
const char* kindName(JobKind kind) noexcept;     ///< "specimen", "growth", ...
const char* stateName(JobState state) noexcept;  ///< "queued", "running", ...
JobKind kindFromName(const std::string& name) noexcept;
JobState stateFromName(const std::string& name) noexcept;
std::string formatJobId(JobId id);
/// "j-12" or "12" → 12; anything else → 0.
JobId parseJobId(const std::string& text) noexcept;

/// A doubt about a finished job's result, raised by the runner that knows it (server/run/); the
/// codes are stable strings (proto/rhizo/v1/jobs.proto, message Warning, lists them and what
/// `value` and `limit` are for each). `error` is for failures only.
struct JobWarning {
    std::string code;     ///< e.g. "not_quasi_static", "root_short"
    std::string reason;   ///< the cause within the code (root_short: "step_budget", ...), or ""
    std::string message;  ///< one sentence for a person, with the numbers
    double value = 0.0;   ///< the measured quantity, in `unit`
    double limit = 0.0;   ///< the limit it crossed, in `unit`
    std::string unit;     ///< "1" for a dimensionless ratio
};

struct JobRecord {
    JobId id = 0;
    JobKind kind = JobKind::kUnspecified;
    JobState state = JobState::kQueued;
    std::string specJson;  ///< the resolved spec (proto JSON, proto field names)
    std::string specHash;  ///< hex, covers spec + input hashes + model version
    std::map<std::string, std::string> labels;  ///< of the submission that created it
    std::string owner;                          ///< the user who submitted it; "" = anonymous
    std::string idempotencyKey;                 ///< empty = none
    JobId parentId = 0;                         ///< the sweep that made it, 0 = none
    std::vector<JobId> inputs;                  ///< upstream jobs
    std::uint64_t seed = 0;
    std::string modelVersion;
    int threads = 1;
    double createdAt = 0.0, startedAt = 0.0, finishedAt = 0.0;  ///< [s] Unix time, 0 = not yet
    std::string error;
    int attempts = 0;
    std::vector<JobWarning> warnings;  ///< in the order raised (table job_warnings)
};

struct Metric {
    std::string name;
    double value = 0.0;
    std::string unit;
};

struct SeriesData {
    std::string name, xName, xUnit, yName, yUnit;
    std::vector<std::pair<double, double>> points;
};

struct TrajectoryData {
    int root = 0, parent = -1, attachNode = -1, order = 0;
    double length = 0.0, tortuosity = 1.0;
    std::vector<std::array<double, 4>> nodes;  ///< x, y, z [m], radius [m]
    bool stoppedBySoil = false;  ///< the soil stopped its tip short of its total length
};

/// A file beside the database, named by the hash of its contents.
struct Artefact {
    JobId jobId = 0;
    /// "world" (World checkpoint), "grower" (GrowthRun state), "displacement" (a growth's soil
    /// displacement per grain, a serialised rhizo.v1.DisplacementField)
    std::string role;
    std::int64_t step = 0;
    std::string hash;  ///< hex FNV-1a 64 of the bytes
    std::string file;  ///< name inside the artefact directory
    std::int64_t bytes = 0;
};

/// What a finished job leaves in the database.
struct JobOutput {
    std::vector<Metric> metrics;
    std::vector<SeriesData> series;
    std::vector<TrajectoryData> trajectories;
    std::vector<Artefact> artefacts;  ///< final state files (already written and synced)
    std::string failureMode;
    /// Stored with the job whatever its final state (a failed growth says how far it got).
    std::vector<JobWarning> warnings;
};

}  // namespace rhizo::server
