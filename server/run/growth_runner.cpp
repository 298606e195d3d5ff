#include <algorithm>
#include <cmath>

#include "core/observe/soil_metrics.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/growth/soil_response.hpp"
#include "core/scenes/pullout/pullout_analysis.hpp"
#include "core/walls/lid.hpp"
#include "server/convert/growth_convert.hpp"
#include "server/run/fidelity_stage.hpp"
#include "server/run/root_polylines.hpp"
#include "server/run/run_warnings.hpp"
#include "server/run/runners.hpp"
#include "server/run/slice_loop.hpp"
#include "server/run/soil_response_output.hpp"

namespace rhizo::server {

namespace {

constexpr const char* kGrowerCheckpointRole = "ckpt-grower";

template <int D>
using GrowthJob = SceneJob<D, GrowthRun<D>>;

/// The job's latest checkpoint when it has a readable one, else a new growth in the input
/// specimen's final state: the lid and side walls the spec names set (stage_boundary.hpp; a
/// resumed growth has them in its world), unseeded roots start in the widest pore near the top
/// centre, an unset surcharge (and lid) is the stress the specimen's lid carries.
template <int D>
Result<GrowthJob<D>> startOrResume(RunContext& ctx, const CoreGrowth<D>& spec,
                                   std::span<const std::byte> specimen) {
    if (auto resumed = resumeFromCheckpoint<D, GrowthRun<D>>(ctx, kGrowerCheckpointRole)) {
        return std::move(*resumed);
    }
    auto world = World<D>::loadCheckpoint(specimen, ctx.threads);
    if (!world) return world.status();
    RHIZO_RETURN_IF_ERROR(applyStageBoundary(*world, spec.boundary));
    GrowthSpec<D> core = spec.spec;
    if (spec.surchargeFromLid) {
        const AxisBox<D> box = wallBox(world->state());
        core.surcharge = lidStress(world->state().walls, box.lo, box.hi);  // core/walls/lid.hpp
    }
    auto grower = GrowthRun<D>::start(*world, core);
    if (!grower) return grower.status();
    // The growth's fidelity knobs, after start has placed the roots and set the adaptive Δt
    // (fidelity_stage.hpp); runGrowth undoes them at the end.
    auto applied = applyStageFidelity(*world, spec.fidelity,
                                      growthRegion(*world, core, grower->trajectories(*world)));
    if (!applied) return applied.status();
    return GrowthJob<D>{std::move(*world), std::move(*grower), 0};
}

template <int D>
double grownLength(const GrowthJob<D>& g) {
    double sum = 0.0;
    for (const auto& t : g.run.trajectories(g.world)) sum += t.length;
    return sum;
}

/// A root_short warning for each primary root that ended more than half a segment short of its
/// total_length_m (roots end on whole segments, the count nearest total_length_m, so up to half
/// a segment either way is by design). `budgetSpent`: the growth stopped at its step budget;
/// otherwise a short root was stopped by the soil or by the box. Primary roots are the first
/// trajectories, in the order of the spec's roots.
template <int D>
std::vector<JobWarning> shortRootWarnings(const GrowthJob<D>& g, const GrowthSpec<D>& spec,
                                          bool budgetSpent) {
    using warnings::fmt;
    std::vector<JobWarning> out;
    const auto trajectories = g.run.trajectories(g.world);
    for (std::size_t k = 0; k < spec.roots.size() && k < trajectories.size(); ++k) {
        const auto& t = trajectories[k];
        const RootSpec<D>& r = spec.roots[k];
        const double limit = r.totalLength - 0.5 * r.segmentLength;
        if (t.parent >= 0 || !(t.length < limit - 1e-9 * r.segmentLength)) continue;
        const char* reason = budgetSpent       ? warnings::kStepBudget
                             : t.stoppedBySoil ? warnings::kStoppedBySoil
                                               : warnings::kBox;
        const std::string why =
            budgetSpent
                ? "growth.max_steps = " + std::to_string(spec.maxSteps) + " steps were spent"
            : t.stoppedBySoil
                ? "the soil stopped its tip (rule.deflect_limit = " +
                      std::to_string(r.rule.deflectLimit) +
                      " re-choices without the cap moving, or no heading left untried)"
                : "its next node would have left the box";
        out.push_back({warnings::kRootShort, reason,
                       "root " + std::to_string(k) + " grew " + fmt(t.length) + " m of its " +
                           fmt(r.totalLength) + " m: " + why,
                       t.length, limit, "m"});
    }
    return out;
}

/// A not_quasi_static warning when a primary root's inertial number, its elongation rate over
/// the specimen's soil (run_warnings.hpp, kGrowthQuasiStaticLimit), exceeds the limit; it names
/// the root of the largest I.
template <int D>
std::vector<JobWarning> growthRateWarnings(const GrowthSpec<D>& spec,
                                           std::span<const std::byte> specimen) {
    auto soilWorld = World<D>::loadCheckpoint(specimen, 1);
    if (!soilWorld) return {};
    const SoilState soil = measureSoilState(soilWorld->state(), BodySet{});
    double worst = 0.0;
    std::size_t which = 0;
    for (std::size_t k = 0; k < spec.roots.size(); ++k) {
        const RootSpec<D>& r = spec.roots[k];
        const double i = pullInertialNumber(r.elongationRate, r.diameter, soil);
        if (i > worst) {
            worst = i;
            which = k;
        }
    }
    if (!(worst > warnings::kGrowthQuasiStaticLimit)) return {};
    using warnings::fmt;
    const RootSpec<D>& r = spec.roots[which];
    return {
        {warnings::kNotQuasiStatic, "",
         "root " + std::to_string(which) + " grew too fast to be quasi-static: inertial number " +
             fmt(worst) + " > " + fmt(warnings::kGrowthQuasiStaticLimit) +
             " at elongation_rate_m_per_s = " + fmt(r.elongationRate) + " (diameter " +
             fmt(r.diameter) + " m, grains " + fmt(soil.grainDiameter) + " m, soil stress " +
             fmt(soil.meanStress) + " Pa); the soil's resistance depends on the rate, grow slower",
         worst, warnings::kGrowthQuasiStaticLimit, "1"}};
}

SeriesData tipSeries(const std::vector<TipSample>& tips, std::int64_t maxPoints) {
    SeriesData s{"tip_axial_force", "root_length", "m", "axial_force", "N/m (2D) or N", {}};
    const std::size_t stride = std::max<std::size_t>(
        1, tips.size() / static_cast<std::size_t>(std::max<std::int64_t>(1, maxPoints)) + 1);
    for (std::size_t k = 0; k < tips.size(); k += stride) {
        s.points.emplace_back(tips[k].length, tips[k].axial);
    }
    return s;
}

/// The soil's response against the specimen's final state `specimen` (the growth's input, read
/// again at the end: a resumed growth needs nothing of its start): metrics, series and the
/// "displacement" artefact (soil_response_output.hpp).
template <int D>
Status addSoilResponse(RunContext& ctx, const GrowthJob<D>& g, const GrowthSpec<D>& spec,
                       std::span<const std::byte> specimen,
                       const std::vector<RootTrajectory<D>>& trajectories, JobOutput& out) {
    auto before = World<D>::loadCheckpoint(specimen, 1);
    if (!before) return before.status();
    SoilResponseOptions options;
    options.rootRadius = 0.5 * spec.roots.front().diameter;
    auto response = measureSoilResponse<D>(before->state(), g.world.state(), trajectories, options);
    if (!response) return response.status();
    appendSoilResponse<D>(*response, out.metrics, out.series);
    const std::int64_t step = g.world.state().step;
    auto art = ctx.finalArtefact("displacement", step, displacementArtefact<D>(*response, step));
    if (!art) return art.status();
    out.artefacts.push_back(*art);
    return Status::ok();
}

template <int D>
JobOutput growthOutput(RunContext& ctx, const GrowthJob<D>& g, const GrowthSpec<D>& spec,
                       std::span<const std::byte> specimen, std::int64_t startStep,
                       std::int64_t maxPoints, Status& error) {
    JobOutput out;
    const auto trajectories = g.run.trajectories(g.world);
    double length = 0.0, work = 0.0, stopped = 0.0;
    for (const auto& t : trajectories) {
        length += t.length;
        work += t.growthWork;
        stopped += t.stoppedBySoil ? 1.0 : 0.0;
    }
    out.trajectories = toTrajectoryData<D>(trajectories);
    const auto& primary = trajectories.front();
    out.metrics = {{"root_length_m", length, "m"},
                   {"roots", static_cast<double>(trajectories.size()), "1"},
                   // roots the soil stopped short of their total length (rule.deflect_limit)
                   {"roots_stopped_by_soil", stopped, "1"},
                   {"primary_length_m", primary.length, "m"},
                   {"primary_tortuosity", primary.tortuosity, "1"},
                   {"primary_max_curvature_per_m", primary.maxCurvature, "1/m"},
                   {"growth_work", work, D == 2 ? "J/m" : "J"},
                   {"root_diameter_m", spec.roots.front().diameter, "m"},
                   {"steps", static_cast<double>(g.world.state().step - startStep), "1"},
                   {"simulated_time_s", g.world.state().time, "s"},
                   {"resumed_from_step", static_cast<double>(g.resumedFrom), "1"}};
    out.series.push_back(tipSeries(primary.tipHistory, maxPoints));
    if (Status s = addSoilResponse(ctx, g, spec, specimen, trajectories, out); !s) {
        error = Status(s.code(), "measuring the soil's response: " + s.message());
        return out;
    }
    for (auto [role, bytes] :
         {std::pair{"world", g.world.saveCheckpoint()}, std::pair{"grower", g.run.save()}}) {
        auto art = ctx.finalArtefact(role, g.world.state().step, bytes);
        if (!art)
            error = art.status();
        else
            out.artefacts.push_back(*art);
    }
    return out;
}

/// Grows in slices of GrowthRun::advance (slice_loop.hpp) within the growth's step budget,
/// counted from the specimen's last step.
template <int D>
RunResult runGrowth(RunContext& ctx, const CoreGrowth<D>& spec, const Limits& limits) {
    auto specimen = ctx.artefact(ctx.job.inputs[0], "world");
    if (!specimen) {
        const Status missing = failedPrecondition("specimen " + formatJobId(ctx.job.inputs[0]) +
                                                  " has no readable final state");
        return {Outcome::kFailed, {}, missing.toString()};
    }
    const std::int64_t startStep = specimen->first.step;  // growth steps count from here
    auto started = startOrResume<D>(ctx, spec, specimen->second);
    if (!started) return {Outcome::kFailed, {}, started.status().toString()};
    GrowthJob<D>& g = *started;
    double target = 0.0;
    for (const auto& r : spec.spec.roots) target += r.totalLength;
    const auto progress = [&](const GrowthJob<D>& job) {
        const double fraction = std::min(1.0, grownLength(job) / target);
        return ProgressSample{
            fraction,
            job.world.state().step - startStep,
            job.world.state().time,
            -1.0,
            {{"root_length_m", fraction * target},
             {"particles", static_cast<double>(job.world.state().particles.size())}}};
    };
    const std::int64_t maxSteps = spec.spec.maxSteps;
    const SliceSettings settings{
        kGrowerCheckpointRole,
        spec.checkpointEverySteps > 0 ? spec.checkpointEverySteps : ctx.checkpointEverySteps,
        startStep + maxSteps,
        "growth did not complete within growth.max_steps = " + std::to_string(maxSteps) + " steps"};
    if (auto stopped = runInSlices(ctx, g, settings, progress)) {
        // A spent budget fails the job (its grown state is mid-growth) and says how far it got.
        if (stopped->outcome == Outcome::kFailed && g.world.state().step >= startStep + maxSteps) {
            stopped->output.warnings = shortRootWarnings(g, spec.spec, true);
            for (auto& w : growthRateWarnings(spec.spec, specimen->second))
                stopped->output.warnings.push_back(std::move(w));
        }
        return std::move(*stopped);
    }
    // The knobs held for the growth only: the grown state a pull starts from is unscaled.
    const std::vector<Metric> fidelity = fidelityMetrics(spec.fidelity, g.world);
    if (Status undone = undoStageFidelity(g.world, spec.fidelity); !undone)
        return {Outcome::kFailed, {}, "after growth: " + undone.message()};
    Status error;
    JobOutput out =
        growthOutput(ctx, g, spec.spec, specimen->second, startStep, limits.maxSeriesPoints, error);
    out.metrics.insert(out.metrics.end(), fidelity.begin(), fidelity.end());
    if (!error) return {Outcome::kFailed, {}, "after growth: " + error.message()};
    out.warnings = shortRootWarnings(g, spec.spec, false);
    for (auto& w : growthRateWarnings(spec.spec, specimen->second))
        out.warnings.push_back(std::move(w));
    return {Outcome::kSucceeded, std::move(out), ""};
}

/// The stored spec converted in the specimen's dimension and box (growth_convert.hpp).
template <int D>
RunResult convertAndRun(RunContext& ctx, const v1::GrowthSpec& stored,
                        const std::vector<double>& box, const Limits& limits) {
    auto spec = growthToCore<D>(stored, box, "growth", limits);
    if (!spec) return {Outcome::kFailed, {}, spec.status().message()};
    return runGrowth<D>(ctx, *spec, limits);
}

class GrowthRunner final : public JobRunner {
  public:
    explicit GrowthRunner(const Limits& limits) : limits_(limits) {}
    RunResult run(RunContext& ctx) override {
        auto spec = storedSpec(ctx.job);
        if (!spec) return {Outcome::kFailed, {}, spec.status().message()};
        if (ctx.job.inputs.empty())
            return {Outcome::kFailed, {}, "growth job has no specimen input"};
        // The dimension and the box are the specimen's (an unseeded root says neither).
        const std::vector<double> box = specimenBoxOf(ctx, ctx.job.inputs[0]);
        if (box.size() != 2 && box.size() != 3) {
            return {Outcome::kFailed,
                    {},
                    "growth job's specimen " + formatJobId(ctx.job.inputs[0]) +
                        " has no readable stored spec"};
        }
        return box.size() == 3 ? convertAndRun<3>(ctx, spec->growth(), box, limits_)
                               : convertAndRun<2>(ctx, spec->growth(), box, limits_);
    }

  private:
    Limits limits_;
};

}  // namespace

std::unique_ptr<JobRunner> makeGrowthRunner(const Limits& limits) {
    return std::make_unique<GrowthRunner>(limits);
}

}  // namespace rhizo::server
