// Specimen jobs: the core's prepareSpecimen on the job's thread, with its progress hook
// relayed to the job's watchers and its stop hook polling the job's stop flag (a cancel or a
// shutdown ends the preparation between steps). Not checkpointed: an interrupted preparation
// restarts from the beginning.
#include <chrono>

#include "core/scenes/specimen.hpp"
#include "server/convert/spec_json.hpp"
#include "server/convert/specimen_convert.hpp"
#include "server/run/runners.hpp"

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
    SpecimenControl control;
    control.stop = [&ctx] { return ctx.stopRequested() != StopReason::kNone; };
    control.progress = [&](const SpecimenProgress& p) {
        const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
        ctx.progress({p.fraction,
                      p.step,
                      p.time,
                      p.fraction > 0.0 ? elapsed * (1.0 - p.fraction) / p.fraction : -1.0,
                      {{"unbalanced_ratio", p.unbalancedRatio}, {"elapsed_s", elapsed}}});
    };
    auto r = prepareSpecimen(toCoreSpecimen<D>(spec, ctx.threads), control);
    if (!r && r.status().code() == StatusCode::kCancelled) {
        return ctx.stopRequested() == StopReason::kShutdown
                   ? RunResult{Outcome::kInterrupted, {}, ""}
                   : RunResult{Outcome::kCancelled, {}, "cancelled by request"};
    }
    if (!r) return {Outcome::kFailed, {}, r.status().toString()};
    Status error;
    JobOutput out = specimenOutput(*r, ctx, error);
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
