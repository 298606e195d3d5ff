/// rhizo-bench-dormant: the cost of dormant soil. A bed of `--bodies` disks (2D, a jittered
/// triangular lattice under gravity between walls) of which only the `--awake` nearest the top
/// centre are free — the rest frozen (Motion::kFrozen), as the growth and pullout scenes leave
/// the soil far from the root — and a prescribed disk ploughs down into the free patch, so the
/// neighbour lists are rebuilt every few tens of steps, as a growing root makes them. Prints one
/// JSON line: the awake count, steps, rebuilds, wall time, active particle-steps per second
/// (awake × steps / wall time) and the state hash (the same hash before and after a change to the
/// neighbour build proves it changed no result).
///
/// Sleeping (core/world/sleep.hpp, issue 17 §3): `--settle S` first settles the bed with the
/// plough free to settle onto it (S steps, Cundall damping 0.7 for the first 80 %, none after; not
/// timed),
/// then ploughs at `--plough-speed` mm/s (500 unless given), and `--sleep 1` lets grains farther
/// than `--margin` mm from the plough fall asleep on their own (the default SleepSettings
/// otherwise). The line then also gives the mean live count (the active particle-steps are Σ live
/// bodies over the steps), the plough's mean vertical contact force over the last 10 % of the steps
/// and the grains' mean height: the result to compare.
///
///   rhizo-bench-dormant [--bodies N] [--awake A] [--steps S] [--threads T]
///                       [--settle S] [--sleep 0|1] [--margin MM] [--plough-speed MM_PER_S]
///                       [--calm-checks N] [--wake-force-permille N]
///
/// `--calm-checks N` sets SleepSettings::calmChecks: a large N runs the sleep checks and lets
/// nobody fall asleep, which measures the cost of the checks alone; `--wake-force-permille N`
/// sets SleepSettings::wakeForceRatio to N/1000.
///
/// Not a pass/fail test: compare the rate across builds on the same machine in one sitting.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/world/sleep.hpp"
#include "core/world/world.hpp"

namespace rhizo::bench {

namespace {

constexpr double kRadius = 1.0e-3;          ///< largest grain radius [m]
constexpr double kSpacing = 2.0 * kRadius;  ///< lattice spacing [m]
constexpr double kTimeStep = 1.0e-5;        ///< Δt [s]
constexpr double kSkin = 0.1e-3;            ///< Verlet skin [m]
constexpr double kPloughRadius = 5.0e-3;    ///< [m]
constexpr double kPloughSpeed = 0.5;        ///< downward [m/s]

struct Options {
    std::int64_t bodies = 60000;
    std::int64_t awake = 1500;
    std::int64_t steps = 2000;
    int threads = 1;
    std::int64_t settle = 0;          ///< settling steps before the timed run
    bool sleep = false;               ///< grains far from the plough fall asleep
    std::int64_t margin = 10;         ///< SleepSettings::rootMargin [mm]
    std::int64_t ploughMmPerS = 500;  ///< the plough's speed after settling [mm/s]
    std::int64_t calmChecks = 0;      ///< SleepSettings::calmChecks (0: the default)
    std::int64_t wakePermille = 0;    ///< SleepSettings::wakeForceRatio × 1000 (0: the default)
};

[[noreturn]] void usage(const std::string& error) {
    std::fprintf(stderr,
                 "rhizo-bench-dormant: %s\n"
                 "usage: rhizo-bench-dormant [--bodies N] [--awake A] [--steps S] "
                 "[--threads T] [--settle S] [--sleep 0|1] [--margin MM] "
                 "[--plough-speed MM_PER_S] [--calm-checks N] [--wake-force-permille N]\n",
                 error.c_str());
    std::exit(2);
}

Options parseArgs(int argc, char** argv) {
    Options o;
    for (int k = 1; k < argc; ++k) {
        const std::string flag = argv[k];
        if (k + 1 >= argc) usage(flag + " needs a value");
        char* end = nullptr;
        const long long v = std::strtoll(argv[++k], &end, 10);
        const bool zeroAllowed = flag == "--settle" || flag == "--sleep" || flag == "--margin" ||
                                 flag == "--plough-speed";
        if (*end != '\0' || v < (zeroAllowed ? 0 : 1))
            usage(flag + (zeroAllowed ? ": must be an integer >= 0" : ": must be an integer >= 1"));
        if (flag == "--bodies") {
            o.bodies = v;
        } else if (flag == "--awake") {
            o.awake = v;
        } else if (flag == "--steps") {
            o.steps = v;
        } else if (flag == "--threads") {
            o.threads = static_cast<int>(v);
        } else if (flag == "--settle") {
            o.settle = v;
        } else if (flag == "--sleep") {
            o.sleep = v != 0;
        } else if (flag == "--margin") {
            o.margin = v;
        } else if (flag == "--plough-speed") {
            o.ploughMmPerS = v;
        } else if (flag == "--calm-checks") {
            o.calmChecks = v;
        } else if (flag == "--wake-force-permille") {
            o.wakePermille = v;
        } else {
            usage("unknown argument '" + flag + "'");
        }
    }
    return o;
}

/// The bed: rows of a triangular lattice, radii 0.8–1.0 × kRadius from a fixed LCG; 3 walls.
WorldSpec<2> makeSpec(std::int64_t bodies) {
    WorldSpec<2> spec;
    spec.settings.timeStep = kTimeStep;
    spec.settings.gravity = Vec2(0.0, -9.81);
    spec.settings.skin = kSkin;
    spec.settings.contactModel = ContactModel::kLinear;
    ContactParams c;
    c.normalStiffness = 1.0e5;
    c.shearStiffness = 1.0e5 * 2.0 / 7.0;
    c.normalDampingCoeff = 5.0;
    c.friction = 0.5;
    c.noTension = true;
    spec.materials.density = {2650.0};
    spec.materials.contact = {c};
    const auto columns = static_cast<std::int64_t>(std::sqrt(static_cast<double>(bodies) * 1.5));
    const double width = static_cast<double>(columns) * kSpacing + kSpacing;
    const double pitch = kSpacing * std::sqrt(3.0) / 2.0;
    std::uint64_t lcg = 12345;
    auto uniform = [&lcg] {
        lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(lcg >> 11) / 9007199254740992.0;
    };
    for (std::int64_t k = 0; k < bodies; ++k) {
        const std::int64_t row = k / columns, col = k % columns;
        ParticleSpec<2> p;
        p.radius = kRadius * (0.8 + 0.2 * uniform());
        p.position =
            Vec2(kSpacing * (static_cast<double>(col) + 0.5 * static_cast<double>(row % 2) + 0.75),
                 kRadius + pitch * static_cast<double>(row));
        spec.particles.push_back(p);
    }
    const double top = spec.particles.back().position.y();
    ParticleSpec<2> plough;
    plough.radius = kPloughRadius;
    plough.position = Vec2(0.5 * width, top + kPloughRadius + kRadius);
    plough.velocity = Vec2(0.0, -kPloughSpeed);
    plough.motion = Motion::kPrescribed;
    spec.particles.push_back(plough);
    WallSpec<2> floor, left, right;
    floor.point = Vec2(0.0, 0.0);
    floor.normal = Vec2(0.0, 1.0);
    left.point = Vec2(0.0, 0.0);
    left.normal = Vec2(1.0, 0.0);
    right.point = Vec2(width, 0.0);
    right.normal = Vec2(-1.0, 0.0);
    spec.walls = {floor, left, right};
    return spec;
}

/// Freezes every grain but the `awake` nearest the plough (ties by id).
void freezeFar(World<2>& world, std::int64_t awake) {
    const auto& ps = world.state().particles;
    const Vec2 centre = ps.position[ps.size() - 1];
    std::vector<std::pair<double, ParticleId>> byDistance;
    for (std::size_t p = 0; p + 1 < ps.size(); ++p) {
        byDistance.emplace_back((ps.position[p] - centre).squaredNorm(), ps.id[p]);
    }
    std::sort(byDistance.begin(), byDistance.end());
    for (std::size_t k = static_cast<std::size_t>(awake); k < byDistance.size(); ++k) {
        const Status s =
            world.setMotion(byDistance[k].second, Motion::kFrozen, Vec2::Zero(), zeroSpin<2>());
        if (!s) usage(s.toString());
    }
}

/// Settles the bed with the plough free, so that it comes to rest on the bed's surface: 80 % of
/// `steps` with Cundall damping 0.7, the rest without (the bed's last motion is its own, as the
/// timed run's is). The plough is then prescribed to move down at `ploughSpeed` [m/s].
void settle(World<2>& world, std::int64_t steps, double ploughSpeed) {
    const auto plough = static_cast<ParticleId>(world.state().particles.size() - 1);
    auto check = [](const Status& s) {
        if (!s) usage(s.toString());
    };
    check(world.setMotion(plough, Motion::kFree, Vec2::Zero(), 0.0));
    check(world.setLocalDamping(0.7));
    check(world.run(steps * 4 / 5));
    check(world.setLocalDamping(0.0));
    check(world.run(steps - steps * 4 / 5));
    check(world.setMotion(plough, Motion::kPrescribed, Vec2(0.0, -ploughSpeed), 0.0));
}

std::int64_t liveCount(const World<2>& world) {
    std::int64_t n = 0;
    for (Motion m : world.state().particles.motion) n += m != Motion::kFrozen;
    return n;
}

}  // namespace

}  // namespace rhizo::bench

int main(int argc, char** argv) {
    using namespace rhizo;
    using namespace rhizo::bench;
    const Options o = parseArgs(argc, argv);
    auto world = World<2>::create(makeSpec(o.bodies), o.threads);
    if (!world) usage(world.status().toString());
    freezeFar(*world, std::min(o.awake, o.bodies));
    if (o.settle > 0) settle(*world, o.settle, 1e-3 * static_cast<double>(o.ploughMmPerS));
    if (o.sleep) {
        SleepSettings sleep;
        sleep.enabled = true;
        sleep.rootMargin = 1e-3 * static_cast<double>(o.margin);
        if (o.calmChecks > 0) sleep.calmChecks = static_cast<std::int32_t>(o.calmChecks);
        if (o.wakePermille > 0) sleep.wakeForceRatio = 1e-3 * static_cast<double>(o.wakePermille);
        const Status s = world->setSleep(sleep);
        if (!s) usage(s.toString());
    }
    const Status first = world->step();  // the regrouping build, not timed
    if (!first) usage(first.toString());
    const std::int64_t rebuilds0 = world->state().rebuilds;
    const auto plough = static_cast<ParticleId>(o.bodies);
    const std::int64_t tail = std::max<std::int64_t>(1, o.steps / 10);
    double wall = 0.0, liveSteps = 0.0, ploughForce = 0.0;
    for (std::int64_t k = 0; k < o.steps; ++k) {
        liveSteps += static_cast<double>(liveCount(*world));
        const auto t0 = std::chrono::steady_clock::now();
        const Status ran = world->step();
        wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!ran) usage(ran.toString());
        if (k >= o.steps - tail) {
            const Vec2& f = world->state().particles.force[world->indexOf(plough)];
            ploughForce += f.y() / static_cast<double>(tail);
        }
    }
    const auto& ps = world->state().particles;
    double height = 0.0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (ps.id[p] != plough) height += ps.position[p].y() / static_cast<double>(ps.size() - 1);
    }
    std::printf(
        "{\"bodies\": %zu, \"awake\": %lld, \"steps\": %lld, \"threads\": %d, \"rebuilds\": %lld, "
        "\"wall_s\": %.4f, \"active_particle_steps_per_s\": %.4g, \"live_mean\": %.1f, "
        "\"asleep\": %zu, \"plough_force_y_N_per_m\": %.6g, \"mean_height_m\": %.9g, "
        "\"hash\": \"%016llx\"}\n",
        ps.size(), static_cast<long long>(liveCount(*world)), static_cast<long long>(o.steps),
        o.threads, static_cast<long long>(world->state().rebuilds - rebuilds0), wall,
        liveSteps / wall, liveSteps / static_cast<double>(o.steps), sleeperCount(world->state()),
        ploughForce, height, static_cast<unsigned long long>(world->stateHash()));
    return 0;
}
