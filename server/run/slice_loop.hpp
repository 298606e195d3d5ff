#pragma once
/// The loop the growth, pullout and shear runners share: the core's run advanced in slices of
/// ~0.1 s wall time; between slices the stop flag (cancel → kCancelled; shutdown → a checkpoint,
/// then kInterrupted), a progress sample and, at the configured interval, a checkpoint.
/// Step-interval checkpoints fall on exact multiples of the interval from the last one, whatever
/// the slice sizes, so a resumed job meets the same checkpoint steps as an uninterrupted one
/// (the core runs are slice-independent and continue bit for bit from a checkpoint).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "server/jobs/job_runner.hpp"

namespace rhizo::server {

struct SliceHooks {
    std::function<bool()> finished;
    std::function<Status(std::int64_t steps)> advance;  ///< runs `steps` (≥ 1) more steps
    std::function<std::int64_t()> step;                 ///< the world's step
    /// The sample after a slice: fraction, step, simulated time and live values (the loop
    /// fills in the ETA).
    std::function<ProgressSample()> sample;
    std::function<Status()> checkpoint;
    std::int64_t checkpointEverySteps = 0;  ///< 0: by wall time only
    /// Steps the job may still take (a step budget), and the failure message once it is spent;
    /// unset: no budget.
    std::function<std::int64_t()> remaining;
    std::string exhausted;
};

/// Runs until `finished()`: nullopt then, else the job's final RunResult (stopped or failed).
std::optional<RunResult> runInSlices(RunContext& ctx, const SliceHooks& job);

}  // namespace rhizo::server
