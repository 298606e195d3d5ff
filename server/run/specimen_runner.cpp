// Specimen jobs: the core's prepareSpecimen on the job's thread, with its progress hook
// relayed to the job's watchers, its stop hook polling the job's stop flag (a cancel or a
// shutdown ends the preparation between steps) and its checkpoint hook writing "ckpt-world" +
// "ckpt-specimen" at the configured interval. A re-queued job resumes from its latest pair
// (resumeSpecimen) and ends as an uninterrupted run would, bit for bit; an unreadable pair
// starts the preparation again.
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "core/scenes/specimen/specimen.hpp"
#include "server/convert/spec_json.hpp"
#include "server/convert/specimen_convert.hpp"
#include "server/run/runners.hpp"
#include "server/run/slice_loop.hpp"

namespace rhizo::server {

namespace {

using Clock = std::chrono::steady_clock;

template <int D>
JobOutput specimenOutput(SpecimenResult<D>& r, RunContext& ctx, Status& error) {
    JobOutput out;
    out.metrics = {{"porosity", r.porosity, "1"},
                   {"coordination", r.coordination, "1"},
                   {"mean_stress_pa", r.meanStress, "Pa"},
                   {"unbalanced_ratio", r.unbalancedRatio, "1"},
                   {"max_overlap_ratio", r.maxOverlapRatio, "1"},
                   {"preparation_friction", r.preparationFriction, "1"},
                   {"particles", static_cast<double>(r.particles), "1"},
                   {"steps", static_cast<double>(r.steps), "1"},
                   {"simulated_time_s", r.world.state().time, "s"},
                   {"wall_time_s", r.wallTime, "s"}};
    const auto bytes = r.world.saveCheckpoint();
    auto art = ctx.finalArtefact("world", r.world.state().step, bytes);
    if (!art)
        error = art.status();
    else
        out.artefacts.push_back(*art);
    return out;
}


template <int D>
RunResult runSpecimen(RunContext& ctx, const v1::SpecimenSpec& spec) {
    const auto t0 = Clock::now();
    const SpecimenSpec<D> core = toCoreSpecimen<D>(spec, ctx.threads);
    auto ckWorld = ctx.artefact(ctx.job.id, "ckpt-world");
    auto ckState = ctx.artefact(ctx.job.id, "ckpt-specimen");
    const bool resumable = ckWorld && ckState && ckWorld->first.step == ckState->first.step;
    std::int64_t lastCheckpointStep = resumable ? ckWorld->first.step : 0;
    auto lastCheckpoint = t0;
    SpecimenControl control;
    control.stop = [&ctx] { return ctx.stopRequested() != StopReason::kNone; };
    control.progress = [&](const SpecimenProgress& p) {
        const double elapsed = wallSeconds(Clock::now() - t0);
        ctx.progress({p.fraction,
                      p.step,
                      p.time,
                      p.fraction > 0.0 ? elapsed * (1.0 - p.fraction) / p.fraction : -1.0,
                      {{"unbalanced_ratio", p.unbalancedRatio}, {"elapsed_s", elapsed}}});
    };
    // Safe points come every control interval (50 steps): a step interval is met at the first
    // safe point at or past it.
    control.checkpointDue = [&](std::int64_t step) {
        const bool bySteps =
            ctx.checkpointEverySteps > 0 && step - lastCheckpointStep >= ctx.checkpointEverySteps;
        return bySteps || wallSeconds(Clock::now() - lastCheckpoint) >= ctx.checkpointEverySeconds;
    };
    control.checkpoint = [&](const SpecimenCheckpoint& cp) {
        std::vector<std::pair<std::string, std::vector<std::byte>>> files;
        files.emplace_back("ckpt-world", cp.world);
        files.emplace_back("ckpt-specimen", cp.state);
        Status s = ctx.checkpoint(cp.step, std::move(files));
        lastCheckpoint = Clock::now();
        lastCheckpointStep = cp.step;
        return s;
    };
    std::int64_t resumedFrom = 0;
    auto r = [&]() -> Result<SpecimenResult<D>> {
        if (resumable) {
            auto resumed = resumeSpecimen(core, ckWorld->second, ckState->second, control);
            const StatusCode code = resumed ? StatusCode::kOk : resumed.status().code();
            if (code != StatusCode::kDataLoss && code != StatusCode::kInvalidArgument) {
                resumedFrom = ckWorld->first.step;
                return resumed;
            }
            lastCheckpointStep = 0;  // an unreadable checkpoint: start again
        }
        return prepareSpecimen(core, control);
    }();
    if (!r && r.status().code() == StatusCode::kCancelled) {
        return ctx.stopRequested() == StopReason::kShutdown
                   ? RunResult{Outcome::kInterrupted, {}, ""}
                   : RunResult{Outcome::kCancelled, {}, "cancelled by request"};
    }
    if (!r) return {Outcome::kFailed, {}, r.status().toString()};
    Status error;
    JobOutput out = specimenOutput(*r, ctx, error);
    out.metrics.push_back({"resumed_from_step", static_cast<double>(resumedFrom), "1"});
    if (!error) return {Outcome::kFailed, {}, "writing the specimen state: " + error.message()};
    return {Outcome::kSucceeded, std::move(out), ""};
}

class SpecimenRunner final : public JobRunner {
  public:
    RunResult run(RunContext& ctx) override {
        v1::JobSpec spec;
        if (Status s = fromJson(ctx.job.specJson, spec, "stored spec"); !s) {
            return {Outcome::kFailed, {}, s.message()};
        }
        return spec.specimen().dimension() == 3 ? runSpecimen<3>(ctx, spec.specimen())
                                                : runSpecimen<2>(ctx, spec.specimen());
    }
};

}  // namespace

std::unique_ptr<JobRunner> makeSpecimenRunner() { return std::make_unique<SpecimenRunner>(); }

}  // namespace rhizo::server
