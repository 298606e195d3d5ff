// Pullout jobs: the grown world and grower of the input growth job, the core's Pullout run in
// slices with checkpoints, and its result as metrics, series and the failure mode. A re-queued
// job (after a shutdown or a crash) resumes from its latest checkpoint.
#include <algorithm>

#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "server/convert/spec_json.hpp"
#include "server/run/runners.hpp"
#include "server/run/slice_loop.hpp"

namespace rhizo::server {

namespace {

template <int D>
PulloutSpec<D> toCore(const v1::PulloutSpec& p) {
    PulloutSpec<D> c;
    c.clamp.root = p.root();
    c.clamp.nodes = p.clamp_nodes();
    if (p.pull_direction_size() == D) {
        c.directionMode = PullDirection::kGiven;
        for (int a = 0; a < D; ++a) c.direction[a] = p.pull_direction(a);
        c.direction.normalize();
    }
    c.velocity = p.pull_velocity_m_per_s();
    c.maxDisplacement = p.max_displacement_m();
    c.stopForceFraction = p.stop_force_fraction();
    c.maxSteps = p.max_steps();
    return c;
}

template <int D>
JobOutput pulloutOutput(const PulloutResult<D>& r, std::int64_t maxPoints) {
    const char* force = D == 2 ? "N/m" : "N";
    JobOutput out;
    out.failureMode = failureModeName(r.mode);
    out.metrics = {
        {"peak_force", r.peakForce, force},
        {"displacement_at_peak_m", r.displacementAtPeak, "m"},
        {"pullout_strength_pa", r.strength, "Pa"},
        {"pullout_energy", r.energy, D == 2 ? "J/m" : "J"},
        {"initial_stiffness", r.initialStiffness, D == 2 ? "N/m per m" : "N/m"},
        {"residual_force", r.residualForce, force},
        {"broken_bonds", static_cast<double>(r.brokenBonds), "1"},
        {"first_break_depth_m", r.firstBreak.happened ? r.firstBreak.depth : -1.0, "m"},
        {"first_break_force", r.firstBreak.force, force},
        {"inertial_number", r.inertialNumber, "1"},
        {"quasi_static", r.quasiStatic ? 1.0 : 0.0, "1"},
        {"root_diameter_m", r.diameter, "m"},
        {"embedded_length_m", r.estimates.embeddedLength, "m"},
        {"interface_shear_pa", r.estimates.interfaceShear, "Pa"},
        {"slip_capacity", r.estimates.slipCapacity, force},
        {"break_capacity", r.estimates.breakCapacity, force},
        {"critical_length_m", r.estimates.criticalLength, "m"},
        {"predicted_breakage", r.estimates.predicted == FailureMode::kBreakage ? 1.0 : 0.0, "1"},
        {"root_out", r.rootOut ? 1.0 : 0.0, "1"},
        {"steps", static_cast<double>(r.steps), "1"}};
    SeriesData f{"force_displacement", "displacement", "m", "pull_force", force, {}};
    SeriesData s{"slip_displacement", "displacement", "m", "slip", "m", {}};
    const std::size_t stride =
        r.series.size() / static_cast<std::size_t>(std::max<std::int64_t>(1, maxPoints)) + 1;
    for (std::size_t k = 0; k < r.series.size(); k += stride) {
        f.points.emplace_back(r.series[k].displacement, r.series[k].force);
        s.points.emplace_back(r.series[k].displacement, r.series[k].slip);
    }
    SeriesData t{"tension_at_peak", "arc_length", "m", "tension", force, {}};
    for (const auto& p : r.tensionAtPeak) t.points.emplace_back(p.arcLength, p.tension);
    out.series = {f, s, t};
    return out;
}

template <int D>
struct PullJob {
    World<D> world;
    PulloutRun<D> pull;
    std::int64_t resumedFrom = 0;  ///< world step of the checkpoint it resumed from, 0 = none
};

/// The job's latest checkpoint ("ckpt-world" + "ckpt-pull" of one step) when it has a readable
/// one, else a new pull of the input growth's final state.
template <int D>
Result<PullJob<D>> startOrResume(RunContext& ctx, const v1::PulloutSpec& spec) {
    auto ckWorld = ctx.artefact(ctx.job.id, "ckpt-world");
    auto ckPull = ctx.artefact(ctx.job.id, "ckpt-pull");
    if (ckWorld && ckPull && ckWorld->first.step == ckPull->first.step) {
        auto world = World<D>::loadCheckpoint(ckWorld->second, ctx.threads);
        auto pull = PulloutRun<D>::load(ckPull->second);
        if (world && pull) {
            return PullJob<D>{std::move(*world), std::move(*pull), ckWorld->first.step};
        }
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
    auto pull = PulloutRun<D>::start(*world, grower->trajectories(*world), toCore<D>(spec));
    if (!pull) return pull.status();
    return PullJob<D>{std::move(*world), std::move(*pull), 0};
}

template <int D>
Status checkpoint(RunContext& ctx, PullJob<D>& p) {
    std::vector<std::pair<std::string, std::vector<std::byte>>> files;
    files.emplace_back("ckpt-world", p.world.saveCheckpoint());
    files.emplace_back("ckpt-pull", p.pull.save());
    return ctx.checkpoint(p.world.state().step, std::move(files));
}

/// Runs the pull in slices (slice_loop.hpp); PulloutRun::advance is slice-independent, and a
/// loaded checkpoint continues bit for bit.
template <int D>
RunResult runPulloutJob(RunContext& ctx, const v1::PulloutSpec& spec, const Limits& limits) {
    auto started = startOrResume<D>(ctx, spec);
    if (!started) return {Outcome::kFailed, {}, started.status().toString()};
    PullJob<D>& p = *started;
    PulloutSample latest{0.0, 0.0, 0.0, 0};
    double fraction = 0.0;
    auto onSample = [&](const PulloutSample& sample, double f) {
        latest = sample;
        fraction = f;
    };
    SliceHooks hooks;
    hooks.finished = [&] { return p.pull.finished(); };
    hooks.advance = [&](std::int64_t steps) { return p.pull.advance(p.world, steps, onSample); };
    hooks.step = [&] { return p.world.state().step; };
    hooks.sample = [&] {
        return ProgressSample{
            fraction,
            p.world.state().step,
            p.world.state().time,
            -1.0,
            {{"pull_force", latest.force}, {"displacement_m", latest.displacement}}};
    };
    hooks.checkpoint = [&] { return checkpoint(ctx, p); };
    hooks.checkpointEverySteps = ctx.checkpointEverySteps;
    if (auto stopped = runInSlices(ctx, hooks)) return std::move(*stopped);
    const PulloutResult<D> r = p.pull.result();
    JobOutput out = pulloutOutput(r, limits.maxSeriesPoints);
    out.metrics.push_back({"resumed_from_step", static_cast<double>(p.resumedFrom), "1"});
    return {Outcome::kSucceeded, std::move(out), r.warning};
}

class PulloutRunner final : public JobRunner {
  public:
    explicit PulloutRunner(const Limits& limits) : limits_(limits) {}
    RunResult run(RunContext& ctx) override {
        v1::JobSpec spec;
        if (Status s = fromJson(ctx.job.specJson, spec, "stored spec"); !s) {
            return {Outcome::kFailed, {}, s.message()};
        }
        if (ctx.job.inputs.empty())
            return {Outcome::kFailed, {}, "pullout job has no growth input"};
        return specimenDimension(ctx, ctx.job.inputs[0]) == 3
                   ? runPulloutJob<3>(ctx, spec.pullout(), limits_)
                   : runPulloutJob<2>(ctx, spec.pullout(), limits_);
    }

  private:
    Limits limits_;
};

}  // namespace

int specimenDimension(RunContext& ctx, JobId id) {
    for (int depth = 0; depth < 8; ++depth) {
        auto job = ctx.record(id);
        if (!job) return 0;
        if (job->kind == JobKind::kSpecimen) {
            v1::JobSpec spec;
            if (!fromJson(job->specJson, spec, "stored spec")) return 0;
            return spec.specimen().dimension() == 3 ? 3 : 2;
        }
        if (job->inputs.empty()) return 0;
        id = job->inputs[0];
    }
    return 0;
}

std::unique_ptr<JobRunner> makePulloutRunner(const Limits& limits) {
    return std::make_unique<PulloutRunner>(limits);
}

}  // namespace rhizo::server
