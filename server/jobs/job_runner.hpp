#pragma once
/// What the executor asks of a job kind: run one job to its end, cooperatively stoppable.
/// Runners see the world through RunContext only (progress, checkpoints, upstream artefacts),
/// so the scheduler and executor can be tested with fake runners, without the core.

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/base/status.hpp"
#include "server/jobs/job_record.hpp"
#include "server/jobs/progress_bus.hpp"
#include "server/jobs/scheduler.hpp"

namespace rhizo::server {

struct RunContext {
    const JobRecord& job;
    int threads = 1;                        ///< thread budget of this job's arena
    std::int64_t checkpointEverySteps = 0;  ///< 0 = by wall time only
    double checkpointEverySeconds = 30.0;   ///< [s]
    /// A StopReason, raised from other threads: the one way a job is stopped. The runner polls
    /// it between the slices it runs (server/run/slice_loop.hpp) and hands it to the core loops
    /// it does not slice as their stop hook; the core has no flag of its own (core/exec/exec.hpp).
    const std::atomic<int>& stopFlag;
    std::function<void(const ProgressSample&)> progress;
    /// Writes and syncs the files, then records them (one transaction), in that order.
    std::function<Status(std::int64_t step,
                         std::vector<std::pair<std::string, std::vector<std::byte>>>)>
        checkpoint;
    /// The latest artefact `role` of job `id` (an input's final state, or this job's own
    /// checkpoint when resuming); nullopt when there is none.
    std::function<std::optional<std::pair<Artefact, std::vector<std::byte>>>(JobId,
                                                                             const std::string&)>
        artefact;
    /// The stored record of another job (an input), or nullopt.
    std::function<std::optional<JobRecord>(JobId)> record;
    /// The stored metrics of another job (an input that succeeded); empty when it has none.
    std::function<std::vector<Metric>(JobId)> metrics;
    /// Writes and syncs a final-state file; the row is committed with the results.
    std::function<Result<Artefact>(const std::string& role, std::int64_t step,
                                   std::span<const std::byte>)>
        finalArtefact;

    StopReason stopRequested() const noexcept {
        return static_cast<StopReason>(stopFlag.load(std::memory_order_relaxed));
    }
};

struct RunResult {
    Outcome outcome = Outcome::kFailed;
    JobOutput output;
    std::string error;
};

class JobRunner {
  public:
    virtual ~JobRunner() = default;
    /// Runs the job; on a stop request returns kCancelled (cancel) or kInterrupted (shutdown,
    /// after a checkpoint where the job has one) within about a second.
    virtual RunResult run(RunContext& context) = 0;
};

}  // namespace rhizo::server
