#pragma once
/// The loop the growth, pullout and shear runners share, written once over the shape of the
/// core's scene runs: the run advanced in slices of ~0.1 s wall time; between slices the stop
/// flag (cancel → kCancelled; shutdown → a checkpoint, then kInterrupted), a progress sample
/// and, at the configured interval, a checkpoint ("ckpt-world" + the run's own role, one step).
/// Step-interval checkpoints fall on exact multiples of the interval from the last one, whatever
/// the slice sizes, so a resumed job meets the same checkpoint steps as an uninterrupted one
/// (the core runs are slice-independent and continue bit for bit from a checkpoint).
///
/// Cancellation has one path: the job's stop flag (RunContext::stopFlag), polled here between
/// slices and, inside the core runs the server does not slice (a specimen's preparation, a
/// shear's consolidation), through their stop hooks. See core/exec/exec.hpp.
/// Thread-safety: one job per call, on the job's thread.

#include <algorithm>
#include <chrono>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/scenes/scene_run.hpp"
#include "core/world/world.hpp"
#include "server/jobs/job_runner.hpp"

namespace rhizo::server {

/// A steady-clock duration in seconds.
inline double wallSeconds(std::chrono::steady_clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

/// A job's world and the run that drives it.
template <int D, SceneRun<D> Run>
struct SceneJob {
    World<D> world;
    Run run;
    std::int64_t resumedFrom = 0;  ///< world step of the checkpoint it resumed from, 0 = none
};

struct SliceSettings {
    std::string role;                       ///< the run's checkpoint role ("ckpt-pull")
    std::int64_t checkpointEverySteps = 0;  ///< 0: by wall time only
    /// World step at which the job's step budget is spent, and the failure message then; unset:
    /// no budget beyond the run's own.
    std::optional<std::int64_t> budgetEnd;
    std::string exhausted;
};

/// The job's latest checkpoint ("ckpt-world" + `role` of one step) when it has a readable one.
template <int D, SceneRun<D> Run>
std::optional<SceneJob<D, Run>> resumeFromCheckpoint(RunContext& ctx, const std::string& role) {
    auto world = ctx.artefact(ctx.job.id, "ckpt-world");
    auto run = ctx.artefact(ctx.job.id, role);
    if (!world || !run || world->first.step != run->first.step) return std::nullopt;
    auto w = World<D>::loadCheckpoint(world->second, ctx.threads);
    auto r = Run::load(run->second);
    if (!w || !r) return std::nullopt;
    return SceneJob<D, Run>{std::move(*w), std::move(*r), world->first.step};
}

/// Writes "ckpt-world" + `role` at the world's step.
template <int D, SceneRun<D> Run>
Status checkpointJob(RunContext& ctx, const SceneJob<D, Run>& job, const std::string& role) {
    std::vector<std::pair<std::string, std::vector<std::byte>>> files;
    files.emplace_back("ckpt-world", job.world.saveCheckpoint());
    files.emplace_back(role, job.run.save());
    return ctx.checkpoint(job.world.state().step, std::move(files));
}

/// Wall-clock pacing of the loop: the slice size that takes ~0.1 s, the ETA of a sample, the
/// checkpoint timer.
class SlicePacer {
  public:
    SlicePacer();
    std::int64_t slice() const noexcept { return slice_; }
    void beginSlice();
    /// Adapts the slice size to the wall time the slice took.
    void endSlice();
    /// Publishes the sample with its ETA from the elapsed time and its fraction.
    void publish(RunContext& ctx, ProgressSample sample) const;
    bool checkpointDue(const RunContext& ctx) const;
    void checkpointed();

  private:
    using Clock = std::chrono::steady_clock;
    Clock::time_point start_, sliceStart_, lastCheckpoint_;
    std::int64_t slice_ = 20;
};

/// What ends a job on a stop request: kCancelled, or a checkpoint then kInterrupted.
template <int D, SceneRun<D> Run>
RunResult stopResult(RunContext& ctx, StopReason stop, const SceneJob<D, Run>& job,
                     const std::string& role) {
    if (stop == StopReason::kCancel) return {Outcome::kCancelled, {}, "cancelled by request"};
    Status s = checkpointJob(ctx, job, role);
    return {s ? Outcome::kInterrupted : Outcome::kFailed, {}, s.message()};
}

/// Runs until the run is finished: nullopt then, else the job's final RunResult (stopped or
/// failed). `sample(job)` gives the progress after a slice (fraction, step, simulated time and
/// live values; the loop fills in the ETA); `hook` (none or one) goes to the run's advance as
/// its progress hook.
template <int D, SceneRun<D> Run, class Sample, class... Hook>
std::optional<RunResult> runInSlices(RunContext& ctx, SceneJob<D, Run>& job,
                                     const SliceSettings& settings, const Sample& sample,
                                     const Hook&... hook) {
    SlicePacer pacer;
    const auto step = [&job] { return job.world.state().step; };
    std::int64_t lastCheckpointStep = step();
    const std::int64_t everySteps = settings.checkpointEverySteps;
    while (!job.run.finished()) {
        std::int64_t steps = pacer.slice();
        if (settings.budgetEnd) {
            const std::int64_t left = *settings.budgetEnd - step();
            if (left <= 0) return RunResult{Outcome::kFailed, {}, settings.exhausted};
            steps = std::min(steps, left);
        }
        if (const StopReason stop = ctx.stopRequested(); stop != StopReason::kNone) {
            return stopResult(ctx, stop, job, settings.role);
        }
        if (everySteps > 0) steps = std::min(steps, lastCheckpointStep + everySteps - step());
        pacer.beginSlice();
        if (Status s = job.run.advance(job.world, std::max<std::int64_t>(1, steps), hook...); !s) {
            return RunResult{Outcome::kFailed, {}, s.toString()};
        }
        pacer.endSlice();
        pacer.publish(ctx, sample(job));
        if (job.run.finished()) break;
        const bool bySteps = everySteps > 0 && step() - lastCheckpointStep >= everySteps;
        if (bySteps || pacer.checkpointDue(ctx)) {
            if (Status s = checkpointJob(ctx, job, settings.role); !s) {
                return RunResult{Outcome::kFailed, {}, s.message()};
            }
            pacer.checkpointed();
            lastCheckpointStep = step();
        }
    }
    return std::nullopt;
}

}  // namespace rhizo::server
