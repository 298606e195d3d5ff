// Pullout jobs: the grown world and grower of the input growth job, the core's Pullout run in
// slices with checkpoints, and its result as metrics, series, the failure mode and the final
// "world" (the pulled state) with the roots in it (trajectories). A re-queued job (after a shutdown
// or a crash) resumes from its latest checkpoint.
#include <algorithm>

#include "core/observe/soil_metrics.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/stage_boundary.hpp"
#include "core/walls/lid.hpp"
#include "server/convert/fidelity_convert.hpp"
#include "server/convert/pullout_convert.hpp"
#include "server/run/fidelity_stage.hpp"
#include "server/run/root_polylines.hpp"
#include "server/run/run_warnings.hpp"
#include "server/run/runners.hpp"
#include "server/run/slice_loop.hpp"

namespace rhizo::server {

namespace {

constexpr const char* kPullCheckpointRole = "ckpt-pull";

template <int D>
JobOutput pulloutOutput(const PulloutResult<D>& r, std::int64_t maxPoints) {
    const char* force = D == 2 ? "N/m" : "N";
    JobOutput out;
    out.failureMode = failureModeName(r.mode);
    out.metrics = {
        {"peak_force", r.peakForce, force},
        {"displacement_at_peak_m", r.displacementAtPeak, "m"},
        // Two readings of the strength (pullout.hpp): (A) per width, peak / (d·t), and (B) per
        // circular section, peak·t / (π d²/4); pullout_strength_pa is (A), its older name.
        {"pullout_strength_pa", r.strength, "Pa"},
        {"pullout_strength_width_pa", r.strengthWidth, "Pa"},
        {"pullout_strength_section_pa", r.strengthSection, "Pa"},
        {"pullout_energy", r.energy, D == 2 ? "J/m" : "J"},
        {"initial_stiffness", r.initialStiffness, D == 2 ? "N/m per m" : "N/m"},
        {"residual_force", r.residualForce, force},
        {"broken_bonds", static_cast<double>(r.brokenBonds), "1"},
        {"first_break_depth_m", r.firstBreak.happened ? r.firstBreak.depth : -1.0, "m"},
        {"first_break_force", r.firstBreak.force, force},
        {"inertial_number", r.inertialNumber, "1"},
        {"inertial_number_at_peak", r.inertialNumberAtPeak, "1"},
        {"quasi_static", r.quasiStatic() ? 1.0 : 0.0, "1"},
        {"root_diameter_m", r.diameter, "m"},
        {"embedded_length_m", r.estimates.embeddedLength, "m"},
        {"interface_shear_pa", r.estimates.interfaceShear, "Pa"},
        {"slip_capacity", r.estimates.slipCapacity, force},
        {"root_normal_stress_pa", r.estimates.rootNormalStress, "Pa"},
        {"root_slip_capacity", r.estimates.rootSlipCapacity, force},
        {"root_normal_stress_at_peak_pa", r.rootNormalStressAtPeak, "Pa"},
        // The shaft's share (end bearing left out): the stress the interface friction acts on.
        {"root_shaft_normal_stress_pa", r.estimates.rootShaftNormalStress, "Pa"},
        {"root_shaft_normal_stress_at_peak_pa", r.rootShaftNormalStressAtPeak, "Pa"},
        {"break_capacity", r.estimates.breakCapacity, force},
        {"critical_length_m", r.estimates.criticalLength, "m"},
        {"predicted_breakage", r.estimates.predicted == FailureMode::kBreakage ? 1.0 : 0.0, "1"},
        {"root_out", r.rootOut ? 1.0 : 0.0, "1"},
        {"steps", static_cast<double>(r.steps), "1"}};
    SeriesData f{"force_displacement", "displacement", "m", "pull_force", force, {}};
    SeriesData s{"slip_displacement", "displacement", "m", "slip", "m", {}};
    SeriesData n{"shaft_stress_displacement", "displacement", "m", "shaft_normal_stress", "Pa", {}};
    const std::size_t stride =
        r.series.size() / static_cast<std::size_t>(std::max<std::int64_t>(1, maxPoints)) + 1;
    for (std::size_t k = 0; k < r.series.size(); k += stride) {
        f.points.emplace_back(r.series[k].displacement, r.series[k].force);
        s.points.emplace_back(r.series[k].displacement, r.series[k].slip);
        n.points.emplace_back(r.series[k].displacement, r.series[k].shaftStress);
    }
    SeriesData t{"tension_at_peak", "arc_length", "m", "tension", force, {}};
    for (const auto& p : r.tensionAtPeak) t.points.emplace_back(p.arcLength, p.tension);
    out.series = {f, s, t, n};
    return out;
}

/// The pull's doubts: not quasi-static (the core's inertial number over the spec's limit, with
/// the soil's mean stress or, when that passes, with the stress on the root's shaft at the peak).
template <int D>
std::vector<JobWarning> pulloutWarnings(const PulloutResult<D>& r, const PulloutSpec<D>& spec) {
    if (r.quasiStatic()) return {};
    using warnings::fmt;
    const double limit = spec.quasiStaticLimit;
    if (r.rateCheck == QuasiStaticVerdict::kNotInTheBox) {
        return {{warnings::kNotQuasiStatic, "",
                 "the pull was not quasi-static: inertial number " + fmt(r.inertialNumber) + " > " +
                     fmt(limit) + " at pull_velocity_m_per_s = " + fmt(spec.velocity) +
                     " m/s; the peak is inflated by inertia, pull slower",
                 r.inertialNumber, limit, "1"}};
    }
    return {{warnings::kNotQuasiStatic, "",
             "the pull was not quasi-static at the root: inertial number " +
                 fmt(r.inertialNumberAtPeak) + " > " + fmt(limit) +
                 " with the stress on the root's shaft at the peak (" +
                 fmt(r.rootShaftNormalStressAtPeak) + " Pa) at pull_velocity_m_per_s = " +
                 fmt(spec.velocity) + " m/s; the peak depends on the rate, pull slower",
             r.inertialNumberAtPeak, limit, "1"}};
}

template <int D>
using PullJob = SceneJob<D, PulloutRun<D>>;

/// The job's latest checkpoint when it has a readable one, else a new pull of the input
/// growth's final state: set up for a pull through the lid when the spec gives one
/// (PulloutSpec.lid, stage_boundary.hpp; a resumed pull has it in its world).
template <int D>
Result<PullJob<D>> startOrResume(RunContext& ctx, const v1::PulloutSpec& stored,
                                 const PulloutSpec<D>& spec, const StageFidelity& fidelity) {
    if (auto resumed = resumeFromCheckpoint<D, PulloutRun<D>>(ctx, kPullCheckpointRole)) {
        return std::move(*resumed);
    }
    const JobId input = ctx.job.inputs[0];
    auto worldBytes = ctx.artefact(input, "world");
    auto growerBytes = ctx.artefact(input, "grower");
    if (!worldBytes || !growerBytes) {
        return failedPrecondition("growth " + formatJobId(input) + " has no readable grown state");
    }
    auto world = World<D>::loadCheckpoint(worldBytes->second, ctx.threads);
    if (!world) return world.status();
    auto grower = GrowthRun<D>::load(growerBytes->second);
    if (!grower) return grower.status();
    const auto roots = grower->trajectories(*world);
    // The pull's fidelity knobs, before the pull measures its soil (fidelity_stage.hpp).
    const auto pulled = static_cast<std::size_t>(std::max(0, spec.clamp.root));
    if (pulled < roots.size() && stored.has_lid()) {
        const AxisBox<D> box = wallBox(world->state());
        RHIZO_RETURN_IF_ERROR(setUpPullThroughLid(
            *world, roots[pulled], pullLidToCore(stored, lidArea<D>(box.lo, box.hi))));
    }
    if (pulled < roots.size()) {
        auto applied = applyStageFidelity(
            *world, fidelity, pullRegion(*world, roots[pulled].nodes, spec.maxDisplacement));
        if (!applied) return applied.status();
    }
    auto pull = PulloutRun<D>::start(*world, roots, spec);
    if (!pull) return pull.status();
    return PullJob<D>{std::move(*world), std::move(*pull), 0};
}

/// Runs the pull in slices (slice_loop.hpp); PulloutRun::advance is slice-independent, and a
/// loaded checkpoint continues bit for bit.
template <int D>
RunResult runPulloutJob(RunContext& ctx, const v1::PulloutSpec& stored, const PulloutSpec<D>& spec,
                        const StageFidelity& fidelity, const Limits& limits) {
    auto started = startOrResume<D>(ctx, stored, spec, fidelity);
    if (!started) return {Outcome::kFailed, {}, started.status().toString()};
    PullJob<D>& p = *started;
    PulloutSample latest{0.0, 0.0, 0.0, 0};
    double fraction = 0.0;
    const PulloutProgress onSample = [&](const PulloutSample& sample, double f) {
        latest = sample;
        fraction = f;
    };
    const auto progress = [&](const PullJob<D>& job) {
        return ProgressSample{
            fraction,
            job.world.state().step,
            job.world.state().time,
            -1.0,
            {{"pull_force", latest.force}, {"displacement_m", latest.displacement}}};
    };
    const SliceSettings settings{kPullCheckpointRole, ctx.checkpointEverySteps, std::nullopt, ""};
    if (auto stopped = runInSlices(ctx, p, settings, progress, onSample)) {
        return std::move(*stopped);
    }
    const PulloutResult<D> r = p.run.result();
    JobOutput out = pulloutOutput(r, limits.maxSeriesPoints);
    out.metrics.push_back({"resumed_from_step", static_cast<double>(p.resumedFrom), "1"});
    for (Metric& m : fidelityMetrics(fidelity, p.world)) out.metrics.push_back(std::move(m));
    out.warnings = pulloutWarnings(r, spec);  // a warning, never the error (issue 19)
    // The pulled state, as the specimen and growth runners keep theirs (StreamState, export).
    auto state = ctx.finalArtefact("world", p.world.state().step, p.world.saveCheckpoint());
    if (!state)
        return {Outcome::kFailed, {}, "writing the pulled state: " + state.status().message()};
    out.artefacts.push_back(*state);
    // The roots as the pull leaves them (export's polylines), the pulled one among them.
    auto roots = rootsIn<D>(ctx, ctx.job.inputs[0], p.world);
    if (!roots) return {Outcome::kFailed, {}, "the pulled roots: " + roots.status().message()};
    out.trajectories = std::move(*roots);
    return {Outcome::kSucceeded, std::move(out), ""};
}

template <int D>
RunResult convertAndRun(RunContext& ctx, const v1::PulloutSpec& stored, const Limits& limits) {
    auto spec = pulloutToCore<D>(stored, "pullout", limits);
    if (!spec) return {Outcome::kFailed, {}, spec.status().message()};
    auto fidelity = fidelityToCore(stored.fidelity(), stored.fidelity_knobs(), "pullout");
    if (!fidelity) return {Outcome::kFailed, {}, fidelity.status().message()};
    return runPulloutJob<D>(ctx, stored, *spec, *fidelity, limits);
}

class PulloutRunner final : public JobRunner {
  public:
    explicit PulloutRunner(const Limits& limits) : limits_(limits) {}
    RunResult run(RunContext& ctx) override {
        auto spec = storedSpec(ctx.job);
        if (!spec) return {Outcome::kFailed, {}, spec.status().message()};
        if (ctx.job.inputs.empty())
            return {Outcome::kFailed, {}, "pullout job has no growth input"};
        return specimenDimension(ctx, ctx.job.inputs[0]) == 3
                   ? convertAndRun<3>(ctx, spec->pullout(), limits_)
                   : convertAndRun<2>(ctx, spec->pullout(), limits_);
    }

  private:
    Limits limits_;
};

}  // namespace

std::unique_ptr<JobRunner> makePulloutRunner(const Limits& limits) {
    return std::make_unique<PulloutRunner>(limits);
}

}  // namespace rhizo::server
