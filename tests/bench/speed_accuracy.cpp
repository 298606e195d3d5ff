// rhizo-speed-accuracy: the speed–accuracy chart of a pullout scene (issue 17 §1).
//
// Given a pullout spec file (the JSON `rhizo submit` takes, with its growth and specimen embedded;
// default: a small quick scene, kDefaultScene below), it prepares the specimen and grows the root
// once (at the spec's own growth settings), then pulls the grown state again and again:
//   - the converged reference: the spec's pull at the finest settings (time_step_fraction 0.5,
//     every other knob neutral), and K replicas of it whose grains' velocities are disturbed by
//     ≤ 1e-6 m/s per component (seeded), which measure the chaos floor (the replicas' scatter);
//   - each fidelity knob one at a time from the reference (time step fraction, mass scale,
//     stiffness scale, dormant margin, skin, pull velocity);
//   - the presets (reference, balanced, draft: server/convert/fidelity_convert.cpp) as they are.
// For each pull it records the wall time (threads: --threads, default 2) and the error against
// the reference (peak force relative error, failure mode equality), and writes <out>.csv and
// <out>.svg (error against wall time, log–log, the Pareto front, the chaos floor as a band).
// The growth's knobs are not swept here (the growth runs once); see tests/bench/README.md.
//
//   rhizo-speed-accuracy [--spec pullout.json] [--out tests/bench/figures/speed_accuracy_small]
//                        [--replicas 3] [--threads 2] [--quick]
// --quick sweeps one value per knob (a smoke run).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/scenes/replica.hpp"
#include "core/scenes/fidelity/stage_fidelity.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/specimen/specimen.hpp"
#include "core/walls/lid.hpp"
#include "server/convert/fidelity_convert.hpp"
#include "server/convert/growth_convert.hpp"
#include "server/convert/pullout_convert.hpp"
#include "server/convert/spec_json.hpp"
#include "server/convert/specimen_convert.hpp"
#include "server/convert/trial_convert.hpp"
#include "server/run/fidelity_stage.hpp"
#include "tests/bench/speed_accuracy_chart.hpp"

namespace rhizo::bench {
namespace {

using server::Limits;

/// ~400 disks in a 40 mm box, a 3 mm root grown 20 mm, pulled 3 mm at 1 cm/s.
const char* kDefaultScene = R"({"pullout": {
  "growth": {"spec": {
    "specimen": {"spec": {"dimension": 2, "box_m": [0.04, 0.04], "porosity": 0.22, "seed": 3}},
    "roots": [{"diameter_m": 0.003, "total_length_m": 0.02, "elongation_rate_m_per_s": 0.1,
               "expansion": {"max_strain_per_step": 2e-5}}]}},
  "pull_velocity_m_per_s": 0.01, "max_displacement_m": 0.003}})";

struct Options {
    std::string spec;
    std::string out = "speed_accuracy";
    int replicas = 3;
    int threads = 2;
    bool quick = false;
};

/// The grown state every pull starts from, and what the pulls need of the spec.
struct Grown {
    std::vector<std::byte> world, grower;
    v1::PulloutSpec pull;  ///< resolved
    double rootDiameter = 0.0;
    double minRadius = 0.0;
};

/// One pull: the knobs, the velocity and the replica seed (0: undisturbed).
struct PullCase {
    std::string knob, value;
    StageFidelity knobs;
    double velocityFactor = 1.0;
    std::uint64_t replica = 0;
};

/// Prepares the specimen and grows the root of the resolved spec (the growth's own knobs apply
/// and are undone, as the service's growth runner does).
template <int D>
Result<Grown> grow(const v1::SpecimenSpec& sp, const v1::GrowthSpec& gs, const v1::PulloutSpec& ps,
                   int threads) {
    const Limits limits;
    auto specimenSpec = server::specimenToCore<D>(sp, "specimen", limits, threads);
    if (!specimenSpec) return specimenSpec.status();
    auto specimen = prepareSpecimen(*specimenSpec);
    if (!specimen) return specimen.status();
    World<D>& world = specimen->world;
    std::printf("specimen: %zu grains, porosity %.3f\n", world.state().particles.size(),
                specimen->porosity);
    auto growth = server::growthToCore<D>(gs, server::specimenBox(sp), "growth", limits);
    if (!growth) return growth.status();
    GrowthSpec<D> core = growth->spec;
    if (growth->surchargeFromLid) {
        const AxisBox<D> box = wallBox(world.state());
        core.surcharge = lidStress(world.state().walls, box.lo, box.hi);
    }
    auto grower = GrowthRun<D>::start(world, core);
    if (!grower) return grower.status();
    auto applied = applyStageFidelity(
        world, growth->fidelity, server::growthRegion(world, core, grower->trajectories(world)));
    if (!applied) return applied.status();
    RHIZO_RETURN_IF_ERROR(grower->growAll(world));
    RHIZO_RETURN_IF_ERROR(undoStageFidelity(world, growth->fidelity));
    Grown g;
    g.world = world.saveCheckpoint();
    g.grower = grower->save();
    g.pull = ps;
    g.rootDiameter = core.roots.front().diameter;
    g.minRadius = INFINITY;
    for (double r : world.state().particles.radius) g.minRadius = std::fmin(g.minRadius, r);
    std::printf("grown: root %.4f m, %lld steps\n", grower->trajectories(world).front().length,
                static_cast<long long>(world.state().step));
    return g;
}

template <int D>
ChartPoint pull(const Grown& g, const PullCase& c, int threads) {
    ChartPoint row;
    row.knob = c.knob;
    row.value = c.value;
    auto fail = [&](const Status& s) {
        row.failed = true;
        row.mode = s.toString();
        return row;
    };
    v1::PulloutSpec ps = g.pull;
    ps.set_pull_velocity_m_per_s(ps.pull_velocity_m_per_s() * c.velocityFactor);
    auto spec = server::pulloutToCore<D>(ps, "pullout", Limits{});
    if (!spec) return fail(spec.status());
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    auto world = World<D>::loadCheckpoint(g.world, threads);
    if (!world) return fail(world.status());
    auto grower = GrowthRun<D>::load(g.grower);
    if (!grower) return fail(grower.status());
    const auto roots = grower->trajectories(*world);
    if (c.replica > 0) {
        if (Status s = disturbIntoReplica(*world, c.replica); !s) return fail(s);
    }
    const auto& clamped = roots.at(static_cast<std::size_t>(spec->clamp.root)).nodes;
    auto applied =
        applyStageFidelity(*world, c.knobs, pullRegion(*world, clamped, spec->maxDisplacement));
    if (!applied) return fail(applied.status());
    row.activeBodies = static_cast<long long>(applied->activeBodies);
    auto r = runPullout(*world, roots, *spec);
    row.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    row.cpuSeconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    if (!r) return fail(r.status());
    row.peakForce = r->peakForce;
    row.mode = failureModeName(r->mode);
    row.steps = r->steps;
    return row;
}

StageFidelity finest() {
    StageFidelity k;
    k.timeStepFraction = 0.5;
    return k;
}

/// The chart's pulls: the reference, its replicas, each knob one at a time, the presets.
std::vector<PullCase> cases(const Grown& g, const Options& o) {
    std::vector<PullCase> out{{"reference", "finest", finest(), 1.0, 0}};
    for (int r = 1; r <= o.replicas; ++r)
        out.push_back({"replica", std::to_string(r), finest(), 1.0, static_cast<std::uint64_t>(r)});
    auto sweep = [&](const char* knob, std::vector<double> values,
                     const std::function<void(PullCase&, double)>& set) {
        if (o.quick) values.resize(1);
        for (double v : values) {
            PullCase c{knob, server::fmtValue(v), finest(), 1.0, 0};
            set(c, v);
            out.push_back(c);
        }
    };
    sweep("time_step_fraction", {1.0, 0.75, 0.25},
          [](PullCase& c, double v) { c.knobs.timeStepFraction = v; });
    sweep("mass_scale", {16.0, 4.0, 64.0}, [](PullCase& c, double v) { c.knobs.massScale = v; });
    sweep("stiffness_scale", {0.25, 0.5, 0.1},
          [](PullCase& c, double v) { c.knobs.stiffnessScale = v; });
    const double d = g.rootDiameter;
    sweep("dormant_margin_m", {3 * d, 6 * d},
          [](PullCase& c, double v) { c.knobs.dormantMargin = v; });
    const double r = g.minRadius;
    sweep("skin_m", {r, 0.25 * r}, [](PullCase& c, double v) { c.knobs.skin = v; });
    const double v0 = g.pull.pull_velocity_m_per_s();
    sweep("pull_velocity_m_per_s", {4 * v0, 2 * v0},
          [v0](PullCase& c, double v) { c.velocityFactor = v / v0; });
    for (auto preset : {v1::FIDELITY_REFERENCE, v1::FIDELITY_BALANCED, v1::FIDELITY_DRAFT})
        out.push_back(
            {"preset", server::fidelityName(preset), server::presetKnobs(preset), 1.0, 0});
    return out;
}

template <int D>
int runChart(const Grown& g, const Options& o) {
    std::vector<ChartPoint> rows;
    for (const PullCase& c : cases(g, o)) {
        rows.push_back(pull<D>(g, c, o.threads));
        const ChartPoint& r = rows.back();
        std::printf("%-22s %-10s %8.2f s (cpu %.2f s)  peak %.5g  %s  active %lld\n",
                    r.knob.c_str(), r.value.c_str(), r.wallSeconds, r.cpuSeconds, r.peakForce,
                    r.mode.c_str(), r.activeBodies);
        std::fflush(stdout);
    }
    if (rows.front().failed) {
        std::fprintf(stderr, "the reference pull failed: %s\n", rows.front().mode.c_str());
        return 1;
    }
    const ChartPoint ref = rows.front();
    for (auto& r : rows) {
        r.error = std::fabs(r.peakForce - ref.peakForce) / std::fabs(ref.peakForce);
        r.sameMode = r.mode == ref.mode;
    }
    const double floor = chaosFloor(rows);
    std::ofstream(o.out + ".csv") << chartCsv(rows, floor);
    std::ofstream(o.out + ".svg") << chartSvg(rows, floor, "speed against accuracy: " + o.out);
    std::printf("chaos floor %.3g; wrote %s.csv and %s.svg\n", floor, o.out.c_str(), o.out.c_str());
    return 0;
}

bool parse(int argc, char** argv, Options& o) {
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        const bool more = k + 1 < argc;
        if (a == "--spec" && more)
            o.spec = argv[++k];
        else if (a == "--out" && more)
            o.out = argv[++k];
        else if (a == "--replicas" && more)
            o.replicas = std::atoi(argv[++k]);
        else if (a == "--threads" && more)
            o.threads = std::atoi(argv[++k]);
        else if (a == "--quick")
            o.quick = true;
        else
            return false;
    }
    return o.threads >= 1 && o.replicas >= 0;
}

int run(const Options& o) {
    std::string text = kDefaultScene;
    if (!o.spec.empty()) {
        std::ifstream in(o.spec);
        std::stringstream s;
        s << in.rdbuf();
        text = s.str();
    }
    v1::JobSpec spec;
    const Limits limits;
    Status s = server::fromJson(text, spec, "spec");
    const bool embedded = spec.has_pullout() && spec.pullout().growth().has_spec() &&
                          spec.pullout().growth().spec().specimen().has_spec();
    if (s && !embedded) {
        s = invalidArgument("the spec must be a pullout with its growth and specimen embedded");
    }
    v1::PulloutSpec& ps = *spec.mutable_pullout();
    v1::GrowthSpec& gs = *ps.mutable_growth()->mutable_spec();
    v1::SpecimenSpec& sp = *gs.mutable_specimen()->mutable_spec();
    if (s) s = server::resolveSpecimen(sp, "pullout.growth.spec.specimen.spec", limits);
    if (s) s = server::resolveGrowth(gs, server::specimenBox(sp), "pullout.growth.spec", limits);
    if (s) s = server::resolvePullout(ps, gs.roots_size(), "pullout", limits);
    if (!s) {
        std::fprintf(stderr, "%s\n", s.toString().c_str());
        return 2;
    }
    const bool threeD = sp.dimension() == 3;
    auto grown = threeD ? grow<3>(sp, gs, ps, o.threads) : grow<2>(sp, gs, ps, o.threads);
    if (!grown) {
        std::fprintf(stderr, "%s\n", grown.status().toString().c_str());
        return 1;
    }
    return threeD ? runChart<3>(*grown, o) : runChart<2>(*grown, o);
}

}  // namespace
}  // namespace rhizo::bench

int main(int argc, char** argv) {
    rhizo::bench::Options o;
    if (!rhizo::bench::parse(argc, argv, o)) {
        std::fprintf(stderr,
                     "usage: rhizo-speed-accuracy [--spec pullout.json] [--out prefix] "
                     "[--replicas K] [--threads N] [--quick]\n");
        return 2;
    }
    return rhizo::bench::run(o);
}
