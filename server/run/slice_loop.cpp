#include "server/run/slice_loop.hpp"

namespace rhizo::server {

namespace {

constexpr double kSliceSeconds = 0.1;  ///< target wall time between stop checks [s]

}  // namespace

SlicePacer::SlicePacer() : start_(Clock::now()), sliceStart_(start_), lastCheckpoint_(start_) {}

void SlicePacer::beginSlice() { sliceStart_ = Clock::now(); }

void SlicePacer::endSlice() {
    const double took = std::max(1e-6, wallSeconds(Clock::now() - sliceStart_));
    slice_ = std::clamp<std::int64_t>(static_cast<std::int64_t>(slice_ * kSliceSeconds / took), 1,
                                      1'000'000);
}

void SlicePacer::publish(RunContext& ctx, ProgressSample sample) const {
    const double elapsed = wallSeconds(Clock::now() - start_);
    sample.eta = sample.fraction > 0.0 ? elapsed * (1.0 - sample.fraction) / sample.fraction : -1.0;
    ctx.progress(std::move(sample));
}

bool SlicePacer::checkpointDue(const RunContext& ctx) const {
    return wallSeconds(Clock::now() - lastCheckpoint_) >= ctx.checkpointEverySeconds;
}

void SlicePacer::checkpointed() { lastCheckpoint_ = Clock::now(); }

}  // namespace rhizo::server
