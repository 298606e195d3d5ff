#include "server/run/slice_loop.hpp"

#include <algorithm>
#include <chrono>

namespace rhizo::server {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kSliceSeconds = 0.1;  ///< target wall time between stop checks [s]

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

std::optional<RunResult> runInSlices(RunContext& ctx, const SliceHooks& job) {
    const auto t0 = Clock::now();
    auto lastCheckpoint = t0;
    std::int64_t slice = 20, lastCheckpointStep = job.step();
    const std::int64_t everySteps = job.checkpointEverySteps;
    while (!job.finished()) {
        std::int64_t steps = slice;
        if (job.remaining) {
            const std::int64_t left = job.remaining();
            if (left <= 0) return RunResult{Outcome::kFailed, {}, job.exhausted};
            steps = std::min(steps, left);
        }
        const StopReason stop = ctx.stopRequested();
        if (stop == StopReason::kCancel) {
            return RunResult{Outcome::kCancelled, {}, "cancelled by request"};
        }
        if (stop == StopReason::kShutdown) {
            Status s = job.checkpoint();
            return RunResult{s ? Outcome::kInterrupted : Outcome::kFailed, {}, s.message()};
        }
        if (everySteps > 0) steps = std::min(steps, lastCheckpointStep + everySteps - job.step());
        const auto c0 = Clock::now();
        if (Status s = job.advance(std::max<std::int64_t>(1, steps)); !s) {
            return RunResult{Outcome::kFailed, {}, s.toString()};
        }
        const double took = std::max(1e-6, seconds(Clock::now() - c0));
        slice = std::clamp<std::int64_t>(static_cast<std::int64_t>(slice * kSliceSeconds / took), 1,
                                         1'000'000);
        ProgressSample sample = job.sample();
        const double elapsed = seconds(Clock::now() - t0);
        sample.eta =
            sample.fraction > 0.0 ? elapsed * (1.0 - sample.fraction) / sample.fraction : -1.0;
        ctx.progress(std::move(sample));
        if (job.finished()) break;
        const bool bySteps = everySteps > 0 && job.step() - lastCheckpointStep >= everySteps;
        const bool byTime = seconds(Clock::now() - lastCheckpoint) >= ctx.checkpointEverySeconds;
        if (bySteps || byTime) {
            if (Status s = job.checkpoint(); !s)
                return RunResult{Outcome::kFailed, {}, s.message()};
            lastCheckpoint = Clock::now();
            lastCheckpointStep = job.step();
        }
    }
    return std::nullopt;
}

}  // namespace rhizo::server
