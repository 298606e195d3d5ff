// Direct-shear jobs: the input specimen's (or growth's) final world rebuilt in the core's split
// box, consolidated and sheared. A rooted shear (of a growth) has the unrooted control shear of
// the growth's specimen as its second input (submission.hpp) and reports the reinforcement
// over it, with the Wu–Waldron estimate. Not checkpointed: an interrupted shear restarts.
#include <chrono>

#include "core/scenes/direct_shear.hpp"
#include "server/convert/spec_json.hpp"
#include "server/run/cancel_watch.hpp"
#include "server/run/runners.hpp"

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
RunResult runShearJob(RunContext& ctx, const v1::ShearSpec& spec, const Limits& limits) {
    const ShearInputs inputs = shearInputs(ctx);
    const JobId input = inputs.source;
    if (input == 0) return {Outcome::kFailed, {}, "shear job has no specimen or growth input"};
    auto bytes = ctx.artefact(input, "world");
    if (!bytes) return {Outcome::kFailed, {}, formatJobId(input) + " has no readable final state"};
    auto specimen = World<D>::loadCheckpoint(bytes->second, ctx.threads);
    if (!specimen) return {Outcome::kFailed, {}, specimen.status().toString()};
    const DirectShearSpec<D> core = toCore<D>(spec, ctx.threads);
    auto box = buildShearBox(*specimen, core);
    if (!box) return {Outcome::kFailed, {}, box.status().toString()};
    const auto t0 = std::chrono::steady_clock::now();
    auto progress = [&](const ShearSample& s, double fraction) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ctx.progress({fraction,
                      box->world.state().step,
                      box->world.state().time,
                      fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : -1.0,
                      {{"shear_stress_pa", s.shearStress}, {"normal_stress_pa", s.normalStress}}});
    };
    Result<DirectShearResult> r = [&] {
        CancelWatch watch(ctx, box->world.exec());
        return runDirectShear(*box, core, progress);
    }();
    if (!r && r.status().code() == StatusCode::kCancelled) {
        return ctx.stopRequested() == StopReason::kShutdown
                   ? RunResult{Outcome::kInterrupted, {}, ""}
                   : RunResult{Outcome::kCancelled, {}, "cancelled by request"};
    }
    if (!r) return {Outcome::kFailed, {}, r.status().toString()};
    JobOutput out = shearOutput(*r, limits.maxSeriesPoints);
    if (inputs.control != 0) {
        auto peak = controlPeak(ctx, inputs.control);
        if (!peak) return {Outcome::kFailed, {}, peak.status().message()};
        DirectShearResult control;
        control.peakShear = *peak;
        out.metrics.push_back({"control_peak_shear_pa", *peak, "Pa"});
        out.metrics.push_back({"reinforcement_pa", reinforcement(*r, control), "Pa"});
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
