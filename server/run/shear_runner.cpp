// Direct-shear jobs: the input specimen's (or growth's) final world rebuilt in the core's split
// box, consolidated and sheared. A rooted shear (of a growth) has the unrooted control shear of
// the growth's specimen as its second input (submission.hpp) and reports the reinforcement
// over it, with the Wu–Waldron estimate. Checkpointed like growth and pullout: a re-queued job
// resumes from its latest checkpoint.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "core/scenes/shear/direct_shear.hpp"
#include "server/convert/shear_convert.hpp"
#include "server/run/root_polylines.hpp"
#include "server/run/run_warnings.hpp"
#include "server/run/runners.hpp"
#include "server/run/slice_loop.hpp"

namespace rhizo::server {

namespace {

/// What the roots carry across the plane at the peak sample (ShearSample's root and bond
/// forces, the means over that sample's interval), and its shear term over the nominal area:
/// Wu–Waldron's mechanism with the measured force instead of every root at its strength,
/// Δτ ≈ T_s/A (the core test RootCrossingTheShearPlaneRaisesThePeak). Empty without a peak
/// sample.
/// The index of the peak sample in r.series (the first at displacementAtPeak); size() if none.
std::size_t peakIndex(const DirectShearResult& r) {
    const auto peak = std::find_if(r.series.begin(), r.series.end(), [&r](const ShearSample& s) {
        return s.displacement == r.displacementAtPeak;
    });
    return static_cast<std::size_t>(peak - r.series.begin());
}

std::vector<Metric> carriedAtPeak(const DirectShearResult& r, const char* force) {
    const std::size_t k = peakIndex(r);
    if (k == r.series.size() || !(r.area > 0.0)) return {};
    const auto peak = r.series.begin() + static_cast<std::ptrdiff_t>(k);
    return {{"root_shear_force_at_peak", peak->rootShearForce, force},
            {"root_normal_force_at_peak", peak->rootNormalForce, force},
            {"bond_shear_force_at_peak", peak->bondShearForce, force},
            {"bond_normal_force_at_peak", peak->bondNormalForce, force},
            {"root_carried_pa", peak->rootShearForce / r.area, "Pa"},
            {"bond_carried_pa", peak->bondShearForce / r.area, "Pa"}};
}

template <int D>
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
                   {"platen_mass", r.platenMass, D == 2 ? "kg/m" : "kg"},
                   {"box_width_m", r.boxWidth, "m"},
                   {"box_height_m", r.boxHeight, "m"},
                   {"largest_grain_m", r.largestGrain, "m"},
                   {"steps", static_cast<double>(r.steps), "1"},
                   {"step_budget_spent", r.stepBudgetSpent ? 1.0 : 0.0, "1"}};
    SeriesData tau{"shear_stress", "horizontal_displacement", "m", "shear_stress", "Pa", {}};
    SeriesData dy{
        "vertical_displacement", "horizontal_displacement", "m", "vertical_displacement", "m", {}};
    // A rooted shear's series (direct_shear.hpp, ShearSample): what the roots carry across
    // the plane, what their bonds carry of it, their rise and their interfacial slip.
    const char* force = D == 2 ? "N/m" : "N";
    const std::string x = "horizontal_displacement";
    std::vector<SeriesData> roots = {{"root_shear_force", x, "m", "root_shear_force", force, {}},
                                     {"root_normal_force", x, "m", "root_normal_force", force, {}},
                                     {"bond_shear_force", x, "m", "bond_shear_force", force, {}},
                                     {"bond_normal_force", x, "m", "bond_normal_force", force, {}},
                                     {"root_rise", x, "m", "root_rise", "m", {}},
                                     {"root_slip", x, "m", "root_slip", "m", {}}};
    const std::size_t stride =
        r.series.size() / static_cast<std::size_t>(std::max<std::int64_t>(1, maxPoints)) + 1;
    // Every stride-th sample, and the peak's, so the series hold the point the _at_peak
    // metrics were read at.
    const std::size_t peak = peakIndex(r);
    for (std::size_t k = 0; k < r.series.size(); ++k) {
        if (k % stride != 0 && k != peak) continue;
        tau.points.emplace_back(r.series[k].displacement, r.series[k].shearStress);
        dy.points.emplace_back(r.series[k].displacement, r.series[k].verticalDisplacement);
        const ShearSample& p = r.series[k];
        const double ys[] = {p.rootShearForce,  p.rootNormalForce, p.bondShearForce,
                             p.bondNormalForce, p.rootRise,        p.rootSlip};
        for (std::size_t n = 0; n < roots.size(); ++n)
            roots[n].points.emplace_back(p.displacement, ys[n]);
    }
    out.series = {tau, dy};
    if (r.crossingBonds > 0) {
        for (SeriesData& series : roots) out.series.push_back(std::move(series));
        for (Metric& m : carriedAtPeak(r, force)) out.metrics.push_back(std::move(m));
    }
    return out;
}

/// The servo's doubt: the normal stress it held strayed from its target beyond kServoTolerance.
JobWarning servoWarning(const DirectShearResult& r) {
    using warnings::fmt;
    return {warnings::kServoOffTarget,
            "",
            "the servo platen missed its normal stress by up to " +
                fmt(100.0 * r.normalStressError) + " % of normal_stress_pa (tolerance " +
                fmt(100.0 * warnings::kServoTolerance) +
                " %); the peak was not sheared at the "
                "stress asked",
            r.normalStressError,
            warnings::kServoTolerance,
            "1"};
}

/// The box lost grains: they no longer load it, and the platen sinks into the gap they left.
JobWarning escapedWarning(std::int32_t escaped) {
    return {warnings::kGrainsEscaped, "",
            std::to_string(escaped) +
                " bodies ended wholly outside the split box (ShearRun::escapedBodies): the box "
                "no longer holds the soil it was sheared with",
            static_cast<double>(escaped), 0.0, "1"};
}

/// The box's doubts: narrower or thinner than ASTM D3080's 10 and 6 largest grains.
std::vector<JobWarning> boxWarnings(const DirectShearResult& r) {
    using warnings::fmt;
    std::vector<JobWarning> out;
    if (!(r.largestGrain > 0.0)) return out;
    const double wide = r.boxWidth / r.largestGrain, high = r.boxHeight / r.largestGrain;
    if (wide < warnings::kMinShearWidthInGrains) {
        out.push_back({warnings::kShearBoxSmall, warnings::kWidth,
                       "the box is " + fmt(wide) + " largest grains wide (" + fmt(r.boxWidth) +
                           " m / " + fmt(r.largestGrain) + " m), below ASTM D3080's " +
                           fmt(warnings::kMinShearWidthInGrains) +
                           ": a few force chains carry it, the peak is theirs, not the soil's",
                       wide, warnings::kMinShearWidthInGrains, "1"});
    }
    if (high < warnings::kMinShearHeightInGrains) {
        out.push_back({warnings::kShearBoxSmall, warnings::kHeight,
                       "the box is " + fmt(high) + " largest grains high (" + fmt(r.boxHeight) +
                           " m / " + fmt(r.largestGrain) + " m), below ASTM D3080's " +
                           fmt(warnings::kMinShearHeightInGrains),
                       high, warnings::kMinShearHeightInGrains, "1"});
    }
    return out;
}

/// A rooted shear's doubts: no root crosses its plane; its reinforcement over the control is
/// within the chaos floor (kChaosFloorFraction of the control's peak).
std::vector<JobWarning> rootedWarnings(const DirectShearResult& r, double controlPeak,
                                       double reinforcementPa) {
    using warnings::fmt;
    std::vector<JobWarning> out;
    if (r.crossingBonds == 0) {
        out.push_back({warnings::kPlaneNotCrossed, "",
                       "no root bond crosses the shear plane (split_height_m): the roots do not "
                       "reinforce it, and reinforcement_pa is the difference of two soils",
                       0.0, 1.0, "1"});
    }
    const double floor = warnings::kChaosFloorFraction * std::abs(controlPeak);
    if (std::abs(reinforcementPa) < floor) {
        out.push_back({warnings::kWithinChaosFloor, "",
                       "reinforcement_pa = " + fmt(reinforcementPa) + " Pa is within " +
                           fmt(100.0 * warnings::kChaosFloorFraction) +
                           " % of the control's peak (" + fmt(controlPeak) +
                           " Pa), the spread of a peak over replicas: it is noise",
                       std::abs(reinforcementPa), floor, "Pa"});
    }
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

constexpr const char* kShearCheckpointRole = "ckpt-shear";

template <int D>
using ShearJob = SceneJob<D, ShearRun<D>>;  ///< the split box's world and the run

/// The job's latest checkpoint when it has a readable one, else a new split box built from the
/// input's final state and consolidated.
template <int D>
Result<ShearJob<D>> startOrResume(RunContext& ctx, JobId input, const DirectShearSpec<D>& core) {
    if (auto resumed = resumeFromCheckpoint<D, ShearRun<D>>(ctx, kShearCheckpointRole)) {
        return std::move(*resumed);
    }
    auto bytes = ctx.artefact(input, "world");
    if (!bytes) return failedPrecondition(formatJobId(input) + " has no readable final state");
    auto specimen = World<D>::loadCheckpoint(bytes->second, ctx.threads);
    if (!specimen) return specimen.status();
    // The consolidation's stop hook: the job's stop flag (slice_loop.hpp: one cancellation path).
    auto box =
        buildShearBox(*specimen, core, [&ctx] { return ctx.stopRequested() != StopReason::kNone; });
    if (!box) return box.status();
    auto run = ShearRun<D>::start(*box, core);
    if (!run) return run.status();
    return ShearJob<D>{std::move(box->world), std::move(*run), 0};
}

/// Shears in slices of ShearRun::advance (slice_loop.hpp); ShearRun continues bit for bit from
/// a checkpoint, so a resumed shear ends as the uninterrupted one.
template <int D>
RunResult runShearJob(RunContext& ctx, const ShearInputs& inputs, const DirectShearSpec<D>& core,
                      const Limits& limits) {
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
    ShearSample latest{};
    double fraction = 0.0;
    const ShearProgress onSample = [&](const ShearSample& sample, double f) {
        latest = sample;
        fraction = f;
    };
    const auto progress = [&](const ShearJob<D>& job) {
        return ProgressSample{
            fraction,
            job.world.state().step,
            job.world.state().time,
            -1.0,
            {{"shear_stress_pa", latest.shearStress}, {"normal_stress_pa", latest.normalStress}}};
    };
    const SliceSettings settings{kShearCheckpointRole, ctx.checkpointEverySteps, std::nullopt, ""};
    if (auto stopped = runInSlices(ctx, j, settings, progress, onSample)) {
        return std::move(*stopped);
    }
    const DirectShearResult r = j.run.result();
    JobOutput out = shearOutput<D>(r, limits.maxSeriesPoints);
    out.metrics.push_back({"resumed_from_step", static_cast<double>(j.resumedFrom), "1"});
    const std::int32_t escaped = j.run.escapedBodies(j.world);
    out.metrics.push_back({"escaped_bodies", static_cast<double>(escaped), "1"});
    if (escaped > 0) out.warnings.push_back(escapedWarning(escaped));
    // The sheared state, as the specimen and growth runners keep theirs (StreamState, export).
    auto state = ctx.finalArtefact("world", j.world.state().step, j.world.saveCheckpoint());
    if (!state)
        return {Outcome::kFailed, {}, "writing the sheared state: " + state.status().message()};
    out.artefacts.push_back(*state);
    if (inputs.control != 0) {
        // A rooted shear: its roots as the shear leaves them (the split box keeps every id).
        auto roots = rootsIn<D>(ctx, inputs.source, j.world);
        if (!roots) return {Outcome::kFailed, {}, "the sheared roots: " + roots.status().message()};
        out.trajectories = std::move(*roots);
        auto peak = controlPeak(ctx, inputs.control);
        if (!peak) return {Outcome::kFailed, {}, peak.status().message()};
        DirectShearResult control;
        control.peakShear = *peak;
        const double gain = reinforcement(r, control);
        out.metrics.push_back({"control_peak_shear_pa", *peak, "Pa"});
        out.metrics.push_back({"reinforcement_pa", gain, "Pa"});
        for (JobWarning& w : rootedWarnings(r, *peak, gain)) out.warnings.push_back(std::move(w));
    }
    for (JobWarning& w : boxWarnings(r)) out.warnings.push_back(std::move(w));
    if (r.normalStressError > warnings::kServoTolerance) {
        out.warnings.insert(out.warnings.begin(), servoWarning(r));
    }
    return {Outcome::kSucceeded, std::move(out), ""};
}

/// The stored spec converted against the box of the specimen the shear descends from.
template <int D>
RunResult convertAndRun(RunContext& ctx, const ShearInputs& inputs, const v1::ShearSpec& stored,
                        const std::vector<double>& box, const Limits& limits) {
    auto core = shearToCore<D>(stored, box, "shear", limits, ctx.threads);
    if (!core) return {Outcome::kFailed, {}, core.status().message()};
    return runShearJob<D>(ctx, inputs, *core, limits);
}

class ShearRunner final : public JobRunner {
  public:
    explicit ShearRunner(const Limits& limits) : limits_(limits) {}
    RunResult run(RunContext& ctx) override {
        auto spec = storedSpec(ctx.job);
        if (!spec) return {Outcome::kFailed, {}, spec.status().message()};
        const ShearInputs inputs = shearInputs(ctx);
        if (inputs.source == 0) {
            return {Outcome::kFailed, {}, "shear job has no specimen or growth input"};
        }
        // The dimension and the box are those of the specimen the sheared world descends from.
        const std::vector<double> box = specimenBoxOf(ctx, inputs.source);
        if (box.size() != 2 && box.size() != 3) {
            return {Outcome::kFailed,
                    {},
                    "shear job's input " + formatJobId(inputs.source) +
                        " has no readable specimen spec"};
        }
        return box.size() == 3 ? convertAndRun<3>(ctx, inputs, spec->shear(), box, limits_)
                               : convertAndRun<2>(ctx, inputs, spec->shear(), box, limits_);
    }

  private:
    Limits limits_;
};

}  // namespace

std::unique_ptr<JobRunner> makeShearRunner(const Limits& limits) {
    return std::make_unique<ShearRunner>(limits);
}

}  // namespace rhizo::server
