// rhizo-grow-in-specimen: grows one vertical root in a prepared 2D specimen and prints the
// growth's wall time, particle-steps/s, the trajectory's length and tortuosity, and the soil's
// response (porosity reduction and stress increase ratios) in bands around the root axis and in
// the far field. Usage:
//   rhizo-grow-in-specimen [small|reference] [diameter m] [length m] [elongation m/s]
//                          [bond modulus Pa] [threads] [porosity] [box width m] [box height m]
//                          [confining stress Pa]
// The specimen is prepared first (small: ~30 s; reference: ~40 min) and the root seeded just
// below the surface at the box centre; the surface is held at the stress the lid carried.
// Environment: RHIZO_SPECIMEN_FILE=path reuses the specimen checkpoint there (written by the
// first run that prepares it); RHIZO_GROWTH_MAX_STEPS=n stops growth after n steps and prints
// how far it got (a partial run of a long growth, for its rate).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "core/observe/growth_response.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/specimen/dormant_soil.hpp"
#include "core/scenes/specimen/specimen.hpp"
#include "core/world/checkpoint_file.hpp"

namespace {

using namespace rhizo;

struct Args {
    std::string specimen = "small";
    double diameter = 0.008;  // [m]
    double length = 0.035;    // [m]
    double rate = 0.1;        // [m/s]
    double modulus = 100e6;   // [Pa]
    int threads = 2;
    double porosity = 0.0;    // [-]; 0 = the preset's
    double boxWidth = 0.0;    // [m]; 0 = the preset's
    double boxHeight = 0.0;   // [m]; 0 = the preset's
    double confining = -1.0;  // [Pa]; < 0 = the preset's
};

Args parse(int argc, char** argv) {
    Args a;
    if (argc > 1) a.specimen = argv[1];
    if (argc > 2) a.diameter = std::atof(argv[2]);
    if (argc > 3) a.length = std::atof(argv[3]);
    if (argc > 4) a.rate = std::atof(argv[4]);
    if (argc > 5) a.modulus = std::atof(argv[5]);
    if (argc > 6) a.threads = std::atoi(argv[6]);
    if (argc > 7) a.porosity = std::atof(argv[7]);
    if (argc > 8) a.boxWidth = std::atof(argv[8]);
    if (argc > 9) a.boxHeight = std::atof(argv[9]);
    if (argc > 10) a.confining = std::atof(argv[10]);
    return a;
}

void printResponse(const SoilSnapshot<2>& before, const World<2>& world,
                   const RootTrajectory<2>& root, const AxisBox<2>& box, double radius) {
    std::vector<std::uint8_t> soil(world.state().materials.count(), 0);
    soil[0] = 1;
    const SoilSnapshot<2> after = takeSoilSnapshot(world.state(), soil);
    AxisBox<2> inner = box;
    inner.lo += Vec2::Constant(0.006);
    inner.hi -= Vec2::Constant(0.006);
    const double r = radius;
    std::vector<std::pair<double, double>> extra;         // RHIZO_BANDS="a:b,c:d" [m], e.g. the
    if (const char* spec = std::getenv("RHIZO_BANDS")) {  // active part of a frozen specimen
        for (const char* at = spec; *at;) {
            char* end = nullptr;
            const double lo = std::strtod(at, &end);
            const double hi = std::strtod(end + 1, &end);
            extra.emplace_back(lo, hi);
            at = *end ? end + 1 : end;
        }
    }
    std::vector<std::pair<double, double>> all = {{r, 2 * r},
                                                  {1.5 * r, 2.5 * r},
                                                  {2 * r, 3 * r},
                                                  {3 * r, 5 * r},
                                                  {r + 0.002, r + 0.006},
                                                  {r + 0.006, r + 0.012},
                                                  {0.03, 1.0},
                                                  {0.05, 1.0},
                                                  {0.08, 1.0},
                                                  {0.12, 1.0}};
    all.insert(all.end(), extra.begin(), extra.end());
    std::vector<ResponseBand> bandList;
    for (const auto& [lo, hi] : all) bandList.push_back({lo, hi});
    const auto bands =
        measureGrowthResponse<2>(before, after, {root.positions}, inner, bandList, 2e-4);
    for (const RegionResponse& b : bands) {
        std::printf(
            "band [%.4f, %.4f) m: porosity %.4f -> %.4f (reduction ratio %+.4f), mean stress "
            "%.1f -> %.1f Pa (increase ratio %.3f), %lld grains\n",
            b.inner, b.outer, b.porosityBefore, b.porosityAfter, b.porosityReductionRatio,
            b.meanStressBefore, b.meanStressAfter, b.stressIncreaseRatio,
            static_cast<long long>(b.grains));
    }
}

void printWalls(const World<2>& world, const char* when) {
    const auto& walls = world.state().walls;
    for (std::size_t k = 0; k < walls.size(); ++k) {
        const auto& w = walls.spec[k];
        std::printf(
            "%s wall %zu: normal (%+.0f, %+.0f) at (%.5f, %.5f) m, force (%.1f, %.1f) N/m%s\n",
            when, k, w.normal.x(), w.normal.y(), w.point.x(), w.point.y(), walls.force[k].x(),
            walls.force[k].y(), w.servo.enabled ? ", servo" : "");
    }
}

/// The soil's contact force on the root bodies (material ≠ 0) [N/m], and on the base node.
void printRootLoad(const World<2>& world, ParticleId base) {
    const auto& ps = world.state().particles;
    const auto& pl = world.state().pairs;
    Vec2 total = Vec2::Zero(), onBase = Vec2::Zero();
    const std::int32_t b = ps.indexOf(base);
    for (std::size_t c = 0; c < pl.size(); ++c) {
        const bool ri = ps.material[pl.i[c]] != 0, rj = ps.material[pl.j[c]] != 0;
        if (ri == rj) continue;
        const Vec2 onRoot = rj ? Vec2(pl.forceOnJ[c]) : Vec2(-pl.forceOnJ[c]);
        total += onRoot;
        if (pl.i[c] == b || pl.j[c] == b) onBase += onRoot;
    }
    std::printf("soil force on the root (%.1f, %.1f) N/m, on its base node (%.1f, %.1f) N/m\n",
                total.x(), total.y(), onBase.x(), onBase.y());
}

}  // namespace

/// The active column around a vertical root: half width [m] (0: nothing frozen) and the wake
/// margin below the tip [m] (0: the whole column is active from the start).
struct ActiveColumn {
    double axisX;      // [m]
    double halfWidth;  // [m]
    double ahead;      // [m]
};

/// Grows in slices of 20,000 steps, printing progress every 10 slices (and waking the column
/// down to `ahead` below the tip when that is set); accumulates active bodies × steps.
Status growWithProgress(World<2>& world, GrowthRun<2>& grower, std::int64_t maxSteps,
                        const ActiveColumn& column, std::chrono::steady_clock::time_point t0,
                        double& activeSteps) {
    constexpr std::int64_t kSlice = 20'000;
    const std::int64_t s0 = world.state().step;
    for (int slice = 0; !grower.finished(); ++slice) {
        const std::int64_t done = world.state().step - s0;
        if (done >= maxSteps) {
            return failedPrecondition("growth did not complete within " + std::to_string(maxSteps) +
                                      " steps");
        }
        const std::int64_t before = world.state().step;
        const std::size_t active = world.state().active.count();
        RHIZO_RETURN_IF_ERROR(grower.advance(world, std::min(kSlice, maxSteps - done)));
        activeSteps += static_cast<double>(active) * (world.state().step - before);
        const auto roots = grower.trajectories(world);
        // The root's extent so far; the base node exists from the start.
        double tipY = roots[0].positions.front().y();
        double minX = column.axisX, maxX = column.axisX;
        for (const Vec2& x : roots[0].positions) {
            tipY = std::fmin(tipY, x.y());
            minX = std::fmin(minX, x.x());
            maxX = std::fmax(maxX, x.x());
        }
        if (column.halfWidth > 0.0 && column.ahead > 0.0) {  // follows the root sideways too
            const AxisBox<2> wake{Vec2(minX - column.halfWidth, tipY - column.ahead),
                                  Vec2(maxX + column.halfWidth, 1e3)};
            auto woken = wakeInside(world, wake);
            if (!woken) return woken.status();
        }
        if (slice % 10 == 0) {
            const double wall =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::size_t stalls = 0;
            for (const TipSample& t : roots[0].tipHistory) stalls += t.stalled;
            const TipSample last =
                roots[0].tipHistory.empty() ? TipSample{} : roots[0].tipHistory.back();
            std::printf(
                "tip: %zu decisions, %zu stalled; last at step %lld: axial %.1f N/m, lateral %.1f "
                "N/m%s\n",
                roots[0].tipHistory.size(), stalls, static_cast<long long>(last.step), last.axial,
                last.lateral, last.stalled ? ", stalled" : "");
            std::printf(
                "progress: step %lld, t %.4f s, wall %.0f s, %zu nodes, length %.4f m, tip y "
                "%.4f m, active %zu, dt %.3g s\n",
                static_cast<long long>(world.state().step - s0), world.state().time, wall,
                roots[0].nodes.size(), roots[0].length, tipY, world.state().active.count(),
                world.state().timeStep);
        }
    }
    return Status::ok();
}

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines reach a log file as they come
    const Args a = parse(argc, argv);
    SpecimenSpec<2> spec =
        a.specimen == "reference" ? referenceSpecimenSpec() : smallSpecimenSpec();
    spec.threads = a.threads;
    if (a.porosity > 0.0) spec.porosity = a.porosity;
    if (a.boxWidth > 0.0) spec.box.x() = a.boxWidth;
    if (a.boxHeight > 0.0) spec.box.y() = a.boxHeight;
    if (a.confining >= 0.0) spec.confiningStress = a.confining;
    const char* file = std::getenv("RHIZO_SPECIMEN_FILE");
    auto loaded = file ? readCheckpointFile<2>(file, a.threads)
                       : Result<World<2>>(dataLoss("no specimen file"));
    if (!loaded) {
        auto prepared = prepareSpecimen(spec);
        if (!prepared) {
            std::printf("specimen: %s\n", prepared.status().toString().c_str());
            return 1;
        }
        std::printf(
            "specimen %s: %lld disks, porosity %.4f (preparation friction %.3f), %lld steps, "
            "prepared in %.1f s\n",
            a.specimen.c_str(), static_cast<long long>(prepared->particles), prepared->porosity,
            prepared->preparationFriction, static_cast<long long>(prepared->steps),
            prepared->wallTime);
        if (file) {
            if (Status s = writeCheckpointFile(prepared->world, file); !s)
                return std::printf("%s\n", s.toString().c_str()), 1;
        }
        loaded = std::move(prepared->world);
    } else {
        std::printf("specimen from %s: %zu disks\n", file, loaded->state().particles.size());
    }
    World<2>& world = *loaded;
    if (Status s = world.step(); !s) return std::printf("%s\n", s.toString().c_str()), 1;
    const AxisBox<2> box = wallBox(world.state());
    // RHIZO_UNLOAD_TO=Pa: the servo walls (the far side and the lid) unload the specimen to this
    // stress and hold it for RHIZO_UNLOAD_STEPS (default 100,000): an overconsolidated specimen,
    // elastic under stresses below the one it was prepared at.
    if (const char* unload = std::getenv("RHIZO_UNLOAD_TO")) {
        for (std::size_t k = 0; k < world.state().walls.size(); ++k) {
            ServoSettings servo = world.state().walls.spec[k].servo;
            if (!servo.enabled) continue;
            servo.targetStress = std::atof(unload);
            if (Status s = world.setWallServo(k, servo); !s)
                return std::printf("%s\n", s.toString().c_str()), 1;
        }
        const char* n = std::getenv("RHIZO_UNLOAD_STEPS");
        if (Status s = world.run(n ? std::atoll(n) : 100'000); !s)
            return std::printf("%s\n", s.toString().c_str()), 1;
        std::printf("unloaded to %s Pa\n", unload);
    }
    const double surcharge =
        std::fabs(world.state().walls.force.back().y()) / (box.hi.x() - box.lo.x());
    // RHIZO_PRERELAX_STEPS=n: hold the surface at the surcharge for n steps before the "before"
    // snapshot; RHIZO_CONTROL_STEPS=n: grow nothing, run n steps and measure around the axis the
    // root would have had (the control for drift of the specimen itself).
    const char* prerelax = std::getenv("RHIZO_PRERELAX_STEPS");
    const char* control = std::getenv("RHIZO_CONTROL_STEPS");
    if (prerelax || control) {
        ServoSettings servo;
        servo.enabled = true;
        servo.targetStress = surcharge;
        servo.area = box.hi.x() - box.lo.x();
        if (Status s = world.setWallServo(world.state().walls.size() - 1, servo); !s)
            return std::printf("%s\n", s.toString().c_str()), 1;
    }
    if (std::getenv("RHIZO_RIGID_SIDES")) {  // the side servo (wall 1) stops where it is
        if (Status s = world.setWallServo(1, ServoSettings{}); !s)
            return std::printf("%s\n", s.toString().c_str()), 1;
    }
    if (prerelax) {
        if (Status s = world.run(std::atoll(prerelax)); !s)
            return std::printf("%s\n", s.toString().c_str()), 1;
    }
    printWalls(world, "before");
    const SoilSnapshot<2> before = takeSoilSnapshot(world.state(), std::vector<std::uint8_t>(1, 1));
    GrowthSpec<2> g;
    RootSpec<2> r;
    // RHIZO_SEED_DEPTH=m: the root's base node that far below the lid (default 0.6 d).
    const char* depth = std::getenv("RHIZO_SEED_DEPTH");
    const Vec2 seed(0.5 * (box.lo.x() + box.hi.x()) + 0.002,
                    box.hi.y() - (depth ? std::atof(depth) : 0.6 * a.diameter));
    r.seed = seed;
    r.diameter = a.diameter;
    r.segmentLength = 0.6 * a.diameter;
    r.totalLength = a.length;
    r.elongationRate = a.rate;
    r.material.bond.modulus = a.modulus;
    // RHIZO_GROWTH_PRESSURE=Pa: the tip's growth pressure p_g (default 0.8 MPa).
    if (const char* pg = std::getenv("RHIZO_GROWTH_PRESSURE"))
        r.rule.growthPressure = std::atof(pg);
    // RHIZO_MAX_STRAIN=ε: the expansion's radial strain cap per step (default 1e-5).
    if (const char* strain = std::getenv("RHIZO_MAX_STRAIN"))
        r.expansion.maxStrainPerStep = std::atof(strain);
    g.roots = {r};
    g.maxSteps = 50'000'000;
    if (const char* cap = std::getenv("RHIZO_GROWTH_MAX_STEPS")) g.maxSteps = std::atoll(cap);
    g.surcharge = surcharge;
    if (control) {
        if (std::getenv("RHIZO_CONTROL_ADAPTIVE")) {  // the time step growth would use
            if (Status s = world.setAdaptiveTimeStep(g.maxTimeStep); !s)
                return std::printf("%s\n", s.toString().c_str()), 1;
        }
        if (Status s = world.run(std::atoll(control) + 20'000); !s)
            return std::printf("%s\n", s.toString().c_str()), 1;
        RootTrajectory<2> axis{};
        axis.positions = {seed, seed - Vec2(0.0, a.length)};
        printWalls(world, "after");
        std::printf("control: no root, %s steps, surcharge %.1f Pa\n", control, surcharge);
        printResponse(before, world, axis, box, 0.5 * a.diameter);
        return 0;
    }
    // RHIZO_ACTIVE_HALF_WIDTH=m: freeze the soil farther than m from the root's vertical axis
    // (core/scenes/specimen/dormant_soil.hpp); particle-steps then count the active bodies only.
    // RHIZO_WAKE_AHEAD=m (with the half width): the column also sleeps more than m below the
    // tip, and wakes slice by slice as the tip comes within m (and sideways, within the half
    // width of every node, when the root turns).
    const char* half = std::getenv("RHIZO_ACTIVE_HALF_WIDTH");
    const char* ahead = std::getenv("RHIZO_WAKE_AHEAD");
    ActiveColumn column{seed.x(), half ? std::atof(half) : 0.0, ahead ? std::atof(ahead) : 0.0};
    if (half) {
        const Vec2 up(0.0, 1.0);  // the column all the way down and up
        AxisBox<2> active = boxAround<2>(seed - up, seed + up, column.halfWidth);
        if (column.ahead > 0.0) active.lo.y() = seed.y() - column.ahead;
        auto n = freezeOutside(world, active);
        if (!n) return std::printf("%s\n", n.status().toString().c_str()), 1;
        std::printf("frozen: %zu of %zu bodies beyond %s m of the axis%s\n", *n,
                    world.state().particles.size(), half,
                    column.ahead > 0.0 ? " or below the tip's wake margin" : "");
    }
    auto grower = GrowthRun<2>::start(world, g);
    if (!grower) return std::printf("%s\n", grower.status().toString().c_str()), 1;
    if (const char* relax = std::getenv("RHIZO_SERVO_RELAX")) {  // gentler servo walls
        for (std::size_t k = 0; k < world.state().walls.size(); ++k) {
            ServoSettings servo = world.state().walls.spec[k].servo;
            if (!servo.enabled) continue;
            servo.relaxation = std::atof(relax);
            servo.maxSpeed = 0.01;
            if (Status s = world.setWallServo(k, servo); !s)
                return std::printf("%s\n", s.toString().c_str()), 1;
        }
    }
    if (const char* alpha = std::getenv("RHIZO_GROWTH_DAMPING")) {  // quasi-static growth
        if (Status s = world.setLocalDamping(std::atof(alpha)); !s)
            return std::printf("%s\n", s.toString().c_str()), 1;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::int64_t s0 = world.state().step;
    double activeSteps = 0.0;  // Σ active bodies × steps
    const Status grown = growWithProgress(world, *grower, g.maxSteps, column, t0, activeSteps);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::int64_t steps = world.state().step - s0;
    const auto roots = grower->trajectories(world);
    const double particleSteps = activeSteps;
    std::printf(
        "growth: %s; %lld steps, wall %.1f s, %.2f M particle-steps/s; length %.4f m, "
        "tortuosity %.4f, %zu nodes, bond breaks %zu, surcharge %.1f Pa, final time step %.3g "
        "s%s\n",
        grown ? "complete" : grown.toString().c_str(), static_cast<long long>(steps), wall,
        particleSteps / wall * 1e-6, roots[0].length, roots[0].tortuosity, roots[0].nodes.size(),
        world.state().bonds.breaks.size(), g.surcharge, world.state().timeStep,
        roots[0].stoppedBySoil ? "; stopped by the soil" : "");
    if (!grown) return 1;
    for (int k = 0; k < 20; ++k) {  // relaxation, with the walls' forces sampled
        if (Status s = world.run(1'000); !s) return std::printf("%s\n", s.toString().c_str()), 1;
        if (std::getenv("RHIZO_PRINT_WALLS")) {
            const auto& f = world.state().walls.force;
            const auto& v = world.state().particles.velocity;
            double vmax = 0.0;
            for (const Vec2& u : v) vmax = std::fmax(vmax, u.norm());
            std::printf(
                "relax %d: bottom %.1f, lid %.1f, left %.1f, right %.1f N/m; bond breaks %zu, "
                "kinetic %.3g J/m, fastest body %.3g m/s\n",
                k, f[2].y(), f[3].y(), f[0].x(), f[1].x(), world.state().bonds.breaks.size(),
                world.energy().kinetic, vmax);
        }
    }
    printWalls(world, "after");
    printRootLoad(world, roots[0].nodes.front());
    printResponse(before, world, roots[0], box, 0.5 * a.diameter);
    return 0;
}
