// Direct-shear jobs: the input specimen's (or growth's) final world rebuilt in the core's split
// box, consolidated and sheared. A rooted shear (of a growth) has the unrooted control shear of
// the growth's specimen as its second input (submission.hpp) and reports the reinforcement
// over it, with the Wu–Waldron estimate. Checkpointed like growth and pullout: a re-queued job
// resumes from its latest checkpoint.
#include <algorithm>

#include "core/scenes/shear/direct_shear.hpp"
#include "server/convert/spec_json.hpp"
#include "server/run/runners.hpp"
#include "server/run/slice_loop.hpp"

namespace rhizo::server {

namespace {

template <int D>
DirectShearSpec<D> toCore(const v1::ShearSpec& s, int threads) {
    DirectShearSpec<D> c;
    c.splitHeight = s.split_height_m();
    c.normalStress = s.normal_stress_pa();
    c.shearVelocity = s.shear_velocity_m_per_s();
    c.maxDisplacement = s.max_displacement_m();
    c.sampleInterval = std::min(c.sampleInterval, c.maxDisplacement);
    c.maxSteps = s.max_steps();
    c.threads = threads;
    return c;
}

JobOutput shearOutput(const DirectShearResult& r, std::int64_t maxPoints) {
    JobOutput out;
    out.metrics = {{"peak_shear_pa", r.peakShear, "Pa"},
                   {"displacement_at_peak_m", r.displacementAtPeak, "m"},
                   {"residual_shear_pa", r.residualShear, "Pa"},
                   {"peak_ratio", r.peakRatio, "1"},
                   {"friction_angle_rad", r.frictionAngle, "rad"},
                   {"normal_stress_error", r.normalStressError, "1"},
                   {"crossing_bonds", static_cast<double>(r.crossingBonds), "1"},
                   {"wu_waldron_pa", r.wuWaldron, "Pa"},
                   {"area_m2", r.area, "m²"},
                   {"steps", static_cast<double>(r.steps), "1"},
                   {"step_budget_spent", r.stepBudgetSpent ? 1.0 : 0.0, "1"}};
    SeriesData tau{"shear_stress", "horizontal_displacement", "m", "shear_stress", "Pa", {}};
    SeriesData dy{
        "vertical_displacement", "horizontal_displacement", "m", "vertical_displacement", "m", {}};
    const std::size_t stride =
        r.series.size() / static_cast<std::size_t>(std::max<std::int64_t>(1, maxPoints)) + 1;
    for (std::size_t k = 0; k < r.series.size(); k += stride) {
        tau.points.emplace_back(r.series[k].displacement, r.series[k].shearStress);
        dy.points.emplace_back(r.series[k].displacement, r.series[k].verticalDisplacement);
    }
    out.series = {tau, dy};
    return out;
}

/// A shear's inputs: the specimen or growth it shears and, for a growth, the control shear.
struct ShearInputs {
    JobId source = 0;
    JobId control = 0;  ///< 0 = none (an unrooted shear)
};

ShearInputs shearInputs(RunContext& ctx) {
    ShearInputs in;
    for (JobId id : ctx.job.inputs) {
        auto job = ctx.record(id);
        if (job && job->kind == JobKind::kShear)
            in.control = id;
        else
            in.source = id;
    }
    return in;
}

/// The control's peak shear stress [Pa], from its stored metrics.
Result<double> controlPeak(RunContext& ctx, JobId control) {
    for (const Metric& m : ctx.metrics(control)) {
        if (m.name == "peak_shear_pa") return m.value;
    }
    return failedPrecondition("control shear " + formatJobId(control) +
                              " has no peak_shear_pa metric");
}

template <int D>
struct ShearJob {
    World<D> world;  ///< the split box's world
    ShearRun<D> run;
    std::int64_t resumedFrom = 0;  ///< world step of the checkpoint it resumed from, 0 = none
};

/// The job's latest checkpoint ("ckpt-world" + "ckpt-shear" of one step) when it has a
/// readable one, else a new split box built from the input's final state and consolidated.
template <int D>
Result<ShearJob<D>> startOrResume(RunContext& ctx, JobId input, const DirectShearSpec<D>& core) {
    auto ckWorld = ctx.artefact(ctx.job.id, "ckpt-world");
    auto ckShear = ctx.artefact(ctx.job.id, "ckpt-shear");
    if (ckWorld && ckShear && ckWorld->first.step == ckShear->first.step) {
        auto world = World<D>::loadCheckpoint(ckWorld->second, ctx.threads);
        auto run = ShearRun<D>::load(ckShear->second);
        if (world && run)
            return ShearJob<D>{std::move(*world), std::move(*run), ckWorld->first.step};
    }
    auto bytes = ctx.artefact(input, "world");
    if (!bytes) return failedPrecondition(formatJobId(input) + " has no readable final state");
    auto specimen = World<D>::loadCheckpoint(bytes->second, ctx.threads);
    if (!specimen) return specimen.status();
    auto box =
        buildShearBox(*specimen, core, [&ctx] { return ctx.stopRequested() != StopReason::kNone; });
    if (!box) return box.status();
    auto run = ShearRun<D>::start(*box, core);
    if (!run) return run.status();
    return ShearJob<D>{std::move(box->world), std::move(*run), 0};
}

template <int D>
Status checkpoint(RunContext& ctx, ShearJob<D>& j) {
    std::vector<std::pair<std::string, std::vector<std::byte>>> files;
    files.emplace_back("ckpt-world", j.world.saveCheckpoint());
    files.emplace_back("ckpt-shear", j.run.save());
    return ctx.checkpoint(j.world.state().step, std::move(files));
}

/// Shears in slices of ShearRun::advance (slice_loop.hpp); ShearRun continues bit for bit from
/// a checkpoint, so a resumed shear ends as the uninterrupted one.
template <int D>
RunResult runShearJob(RunContext& ctx, const v1::ShearSpec& spec, const Limits& limits) {
    const ShearInputs inputs = shearInputs(ctx);
    if (inputs.source == 0) {
        return {Outcome::kFailed, {}, "shear job has no specimen or growth input"};
    }
    const DirectShearSpec<D> core = toCore<D>(spec, ctx.threads);
    auto started = startOrResume<D>(ctx, inputs.source, core);
    if (!started && started.status().code() == StatusCode::kCancelled) {
        // Stopped during consolidation, before the first checkpoint: a cancel ends the job, a
        // shutdown re-queues it to consolidate again.
        return ctx.stopRequested() == StopReason::kCancel
                   ? RunResult{Outcome::kCancelled, {}, "cancelled by request"}
                   : RunResult{Outcome::kInterrupted, {}, started.status().message()};
    }
    if (!started) return {Outcome::kFailed, {}, started.status().toString()};
    ShearJob<D>& j = *started;
    ShearSample latest{0.0, 0.0, 0.0, 0.0};
    double fraction = 0.0;
    auto onSample = [&](const ShearSample& sample, double f) {
        latest = sample;
        fraction = f;
    };
    SliceHooks hooks;
    hooks.finished = [&] { return j.run.finished(); };
    hooks.advance = [&](std::int64_t steps) { return j.run.advance(j.world, steps, onSample); };
    hooks.step = [&] { return j.world.state().step; };
    hooks.sample = [&] {
        return ProgressSample{
            fraction,
            j.world.state().step,
            j.world.state().time,
            -1.0,
            {{"shear_stress_pa", latest.shearStress}, {"normal_stress_pa", latest.normalStress}}};
    };
    hooks.checkpoint = [&] { return checkpoint(ctx, j); };
    hooks.checkpointEverySteps = ctx.checkpointEverySteps;
    if (auto stopped = runInSlices(ctx, hooks)) return std::move(*stopped);
    const DirectShearResult r = j.run.result();
    JobOutput out = shearOutput(r, limits.maxSeriesPoints);
    out.metrics.push_back({"resumed_from_step", static_cast<double>(j.resumedFrom), "1"});
    if (inputs.control != 0) {
        auto peak = controlPeak(ctx, inputs.control);
        if (!peak) return {Outcome::kFailed, {}, peak.status().message()};
        DirectShearResult control;
        control.peakShear = *peak;
        out.metrics.push_back({"control_peak_shear_pa", *peak, "Pa"});
        out.metrics.push_back({"reinforcement_pa", reinforcement(r, control), "Pa"});
    }
    return {Outcome::kSucceeded, std::move(out), ""};
}

class ShearRunner final : public JobRunner {
  public:
    explicit ShearRunner(const Limits& limits) : limits_(limits) {}
    RunResult run(RunContext& ctx) override {
        v1::JobSpec spec;
        if (Status s = fromJson(ctx.job.specJson, spec, "stored spec"); !s) {
            return {Outcome::kFailed, {}, s.message()};
        }
        const JobId source = shearInputs(ctx).source;
        if (source == 0) return {Outcome::kFailed, {}, "shear job has no specimen or growth input"};
        return specimenDimension(ctx, source) == 3 ? runShearJob<3>(ctx, spec.shear(), limits_)
                                                   : runShearJob<2>(ctx, spec.shear(), limits_);
    }

  private:
    Limits limits_;
};

}  // namespace

std::unique_ptr<JobRunner> makeShearRunner(const Limits& limits) {
    return std::make_unique<ShearRunner>(limits);
}

}  // namespace rhizo::server
