// Pullout jobs: the grown world and grower of the input growth job, the core's runPullout, and
// its result as metrics, series and the failure mode. Not checkpointed: an interrupted pull
// restarts from the grown state.
#include <chrono>

#include "core/scenes/pullout.hpp"
#include "server/convert/spec_json.hpp"
#include "server/run/cancel_watch.hpp"
#include "server/run/runners.hpp"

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
        {"peak_force_n", r.peakForce, force},
        {"displacement_at_peak_m", r.displacementAtPeak, "m"},
        {"pullout_strength_pa", r.strength, "Pa"},
        {"pullout_energy_j", r.energy, D == 2 ? "J/m" : "J"},
        {"initial_stiffness_n_per_m", r.initialStiffness, D == 2 ? "N/m per m" : "N/m"},
        {"residual_force_n", r.residualForce, force},
        {"broken_bonds", static_cast<double>(r.brokenBonds), "1"},
        {"first_break_depth_m", r.firstBreak.happened ? r.firstBreak.depth : -1.0, "m"},
        {"first_break_force_n", r.firstBreak.force, force},
        {"inertial_number", r.inertialNumber, "1"},
        {"quasi_static", r.quasiStatic ? 1.0 : 0.0, "1"},
        {"root_diameter_m", r.diameter, "m"},
        {"embedded_length_m", r.estimates.embeddedLength, "m"},
        {"interface_shear_pa", r.estimates.interfaceShear, "Pa"},
        {"slip_capacity_n", r.estimates.slipCapacity, force},
        {"break_capacity_n", r.estimates.breakCapacity, force},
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
RunResult runPulloutJob(RunContext& ctx, const v1::PulloutSpec& spec, const Limits& limits) {
    if (ctx.job.inputs.empty()) return {Outcome::kFailed, {}, "pullout job has no growth input"};
    const JobId input = ctx.job.inputs[0];
    auto worldBytes = ctx.artefact(input, "world");
    auto growerBytes = ctx.artefact(input, "grower");
    if (!worldBytes || !growerBytes) {
        return {
            Outcome::kFailed, {}, "growth " + formatJobId(input) + " has no readable grown state"};
    }
    auto world = World<D>::loadCheckpoint(worldBytes->second, ctx.threads);
    if (!world) return {Outcome::kFailed, {}, world.status().toString()};
    auto grower = RootGrower<D>::load(growerBytes->second);
    if (!grower) return {Outcome::kFailed, {}, grower.status().toString()};
    const auto roots = grower->trajectories(*world);
    const auto t0 = std::chrono::steady_clock::now();
    auto progress = [&](const PulloutSample& s, double fraction) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ctx.progress({fraction,
                      world->state().step,
                      world->state().time,
                      fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : -1.0,
                      {{"pull_force_n", s.force}, {"displacement_m", s.displacement}}});
    };
    Result<PulloutResult<D>> r = [&] {
        CancelWatch watch(ctx, world->exec());
        return runPullout(*world, roots, toCore<D>(spec), progress);
    }();
    if (!r && r.status().code() == StatusCode::kCancelled) {
        return ctx.stopRequested() == StopReason::kShutdown
                   ? RunResult{Outcome::kInterrupted, {}, ""}
                   : RunResult{Outcome::kCancelled, {}, "cancelled by request"};
    }
    if (!r) return {Outcome::kFailed, {}, r.status().toString()};
    return {Outcome::kSucceeded, pulloutOutput(*r, limits.maxSeriesPoints), r->warning};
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
