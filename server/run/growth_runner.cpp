#include <algorithm>
#include <cmath>

#include "core/observe/soil_metrics.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "server/convert/growth_convert.hpp"
#include "server/convert/spec_json.hpp"
#include "core/scenes/growth/root_seed.hpp"
#include "server/run/runners.hpp"
#include "server/run/slice_loop.hpp"

namespace rhizo::server {

namespace {

template <int D>
struct GrowthState {
    World<D> world;
    GrowthRun<D> grower;
    std::int64_t startStep;  ///< the specimen's last step: growth steps count from here
    std::int64_t resumedFrom = 0;
};

/// The stress the top wall (the specimen's lid) carries [Pa]: its force over the box's top area
/// (2D: width × 1 m).
template <int D>
double lidStress(const WorldState<D>& s, const AxisBox<D>& box) {
    if (s.walls.force.empty()) return 0.0;
    double area = 1.0;
    for (int a = 0; a < D - 1; ++a) area *= box.hi[a] - box.lo[a];
    return std::fabs(s.walls.force.back()[D - 1]) / area;
}

template <int D>
Result<GrowthState<D>> startOrResume(RunContext& ctx, const v1::GrowthSpec& spec) {
    if (ctx.job.inputs.empty()) return failedPrecondition("growth job has no specimen input");
    auto specimen = ctx.artefact(ctx.job.inputs[0], "world");
    if (!specimen) {
        return failedPrecondition("specimen " + formatJobId(ctx.job.inputs[0]) +
                                  " has no readable final state");
    }
    const std::int64_t start = specimen->first.step;
    auto ckWorld = ctx.artefact(ctx.job.id, "ckpt-world");
    auto ckGrower = ctx.artefact(ctx.job.id, "ckpt-grower");
    if (ckWorld && ckGrower && ckWorld->first.step == ckGrower->first.step) {
        auto world = World<D>::loadCheckpoint(ckWorld->second, ctx.threads);
        auto grower = GrowthRun<D>::load(ckGrower->second);
        if (world && grower) {
            return GrowthState<D>{std::move(*world), std::move(*grower), start,
                                  ckWorld->first.step};
        }
    }
    auto world = World<D>::loadCheckpoint(specimen->second, ctx.threads);
    if (!world) return world.status();
    const AxisBox<D> box = wallBox(world->state());
    std::vector<double> size;
    for (int a = 0; a < D; ++a) size.push_back(box.hi[a] - box.lo[a]);
    GrowthSpec<D> core = toCoreGrowth<D>(spec, size);
    for (int k = 0; k < spec.roots_size(); ++k) {
        if (spec.roots(k).seed_m_size() == 0) {
            core.roots[static_cast<std::size_t>(k)].seed =
                rootSeedNear(*world, spec.roots(k).diameter_m());
        }
    }
    if (!spec.has_surcharge_pa()) core.surcharge = lidStress(world->state(), box);
    auto grower = GrowthRun<D>::start(*world, core);
    if (!grower) return grower.status();
    return GrowthState<D>{std::move(*world), std::move(*grower), start, 0};
}

template <int D>
double grownLength(const GrowthState<D>& g) {
    double sum = 0.0;
    for (const auto& t : g.grower.trajectories(g.world)) sum += t.length;
    return sum;
}

template <int D>
Status checkpoint(RunContext& ctx, GrowthState<D>& g) {
    std::vector<std::pair<std::string, std::vector<std::byte>>> files;
    files.emplace_back("ckpt-world", g.world.saveCheckpoint());
    files.emplace_back("ckpt-grower", g.grower.save());
    return ctx.checkpoint(g.world.state().step, std::move(files));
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

template <int D>
JobOutput growthOutput(RunContext& ctx, GrowthState<D>& g, const v1::GrowthSpec& spec,
                       std::int64_t maxPoints, Status& error) {
    JobOutput out;
    const auto trajectories = g.grower.trajectories(g.world);
    double length = 0.0, work = 0.0, stopped = 0.0;
    for (const auto& t : trajectories) {
        length += t.length;
        work += t.growthWork;
        stopped += t.stoppedBySoil ? 1.0 : 0.0;
        TrajectoryData d{t.root, t.parent, t.attachNode, t.order, t.length, t.tortuosity, {}};
        for (std::size_t k = 0; k < t.positions.size(); ++k) {
            d.nodes.push_back({t.positions[k][0], t.positions[k][1],
                               D == 3 ? t.positions[k][D - 1] : 0.0, t.radii[k]});
        }
        out.trajectories.push_back(std::move(d));
    }
    const auto& primary = trajectories.front();
    out.metrics = {{"root_length_m", length, "m"},
                   {"roots", static_cast<double>(trajectories.size()), "1"},
                   // roots the soil stopped short of their total length (rule.deflect_limit)
                   {"roots_stopped_by_soil", stopped, "1"},
                   {"primary_length_m", primary.length, "m"},
                   {"primary_tortuosity", primary.tortuosity, "1"},
                   {"primary_max_curvature_per_m", primary.maxCurvature, "1/m"},
                   {"growth_work", work, D == 2 ? "J/m" : "J"},
                   {"root_diameter_m", spec.roots(0).diameter_m(), "m"},
                   {"steps", static_cast<double>(g.world.state().step - g.startStep), "1"},
                   {"simulated_time_s", g.world.state().time, "s"},
                   {"resumed_from_step", static_cast<double>(g.resumedFrom), "1"}};
    out.series.push_back(tipSeries(primary.tipHistory, maxPoints));
    for (auto [role, bytes] :
         {std::pair{"world", g.world.saveCheckpoint()}, std::pair{"grower", g.grower.save()}}) {
        auto art = ctx.finalArtefact(role, g.world.state().step, bytes);
        if (!art)
            error = art.status();
        else
            out.artefacts.push_back(*art);
    }
    return out;
}

template <int D>
RunResult runGrowth(RunContext& ctx, const v1::GrowthSpec& spec, const Limits& limits) {
    auto started = startOrResume<D>(ctx, spec);
    if (!started) return {Outcome::kFailed, {}, started.status().toString()};
    GrowthState<D>& g = *started;
    double target = 0.0;
    for (const auto& r : spec.roots()) target += r.total_length_m();
    SliceHooks hooks;
    hooks.finished = [&] { return g.grower.finished(); };
    hooks.advance = [&](std::int64_t steps) { return g.grower.advance(g.world, steps); };
    hooks.step = [&] { return g.world.state().step; };
    hooks.sample = [&] {
        const double fraction = std::min(1.0, grownLength(g) / target);
        return ProgressSample{
            fraction,
            g.world.state().step - g.startStep,
            g.world.state().time,
            -1.0,
            {{"root_length_m", fraction * target},
             {"particles", static_cast<double>(g.world.state().particles.size())}}};
    };
    hooks.checkpoint = [&] { return checkpoint(ctx, g); };
    hooks.checkpointEverySteps = spec.checkpoint_every_steps() > 0 ? spec.checkpoint_every_steps()
                                                                   : ctx.checkpointEverySteps;
    hooks.remaining = [&] { return spec.max_steps() - (g.world.state().step - g.startStep); };
    hooks.exhausted =
        "growth did not complete within growth.max_steps = " + std::to_string(spec.max_steps()) +
        " steps";
    if (auto stopped = runInSlices(ctx, hooks)) return std::move(*stopped);
    Status error;
    JobOutput out = growthOutput(ctx, g, spec, limits.maxSeriesPoints, error);
    if (!error) return {Outcome::kFailed, {}, "writing the grown state: " + error.message()};
    return {Outcome::kSucceeded, std::move(out), ""};
}

class GrowthRunner final : public JobRunner {
  public:
    explicit GrowthRunner(const Limits& limits) : limits_(limits) {}
    RunResult run(RunContext& ctx) override {
        v1::JobSpec spec;
        if (Status s = fromJson(ctx.job.specJson, spec, "stored spec"); !s) {
            return {Outcome::kFailed, {}, s.message()};
        }
        const auto& g = spec.growth();
        if (g.roots_size() == 0) return {Outcome::kFailed, {}, "stored growth spec has no roots"};
        return g.roots(0).seed_m_size() == 3 ? runGrowth<3>(ctx, g, limits_)
                                             : runGrowth<2>(ctx, g, limits_);
    }

  private:
    Limits limits_;
};

class SweepRunner final : public JobRunner {
  public:
    RunResult run(RunContext& ctx) override {
        RunResult r{Outcome::kSucceeded, {}, ""};
        r.output.metrics = {{"children", static_cast<double>(ctx.job.inputs.size()), "1"}};
        return r;
    }
};

}  // namespace

std::unique_ptr<JobRunner> makeGrowthRunner(const Limits& limits) {
    return std::make_unique<GrowthRunner>(limits);
}
std::unique_ptr<JobRunner> makeSweepRunner() { return std::make_unique<SweepRunner>(); }

}  // namespace rhizo::server
