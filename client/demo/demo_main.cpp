// rhizo-demo: the README's main job on the core alone — the whole rhizo pipeline on a small 2D
// scene: prepare a soil specimen (disks of the reference study's 1.5–2.5 mm at porosity 0.20),
// grow a 6 mm root down into it from just below the surface, then pull it out, and print what
// each stage simulated and measured. The service (`rhizod`, `rhizo`) runs the same scenes as
// jobs. Usage: rhizo-demo [threads]  (default: every core).
//
// rhizo-demo --reference [threads] [--specimen FILE] [--margin M] ... runs the reference pullout
// scene instead (core/scenes/reference/reference_scene.hpp; the study's whole box with dormant soil
// beyond M = 0.08 m of the root, 25 min on 1 thread for the 40 mm root; FILE caches the prepared
// specimen, --grown G the grown state, so that a second pull velocity reuses the growth).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <string>
#include <thread>

#include "client/demo/reference_demo.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/specimen/specimen.hpp"
#include "core/walls/lid.hpp"

namespace {

using namespace rhizo;

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int fail(const char* stage, const Status& s) {
    std::fprintf(stderr, "rhizo-demo: %s failed: %s\n", stage, s.toString().c_str());
    return 1;
}

RootSpec<2> demoRoot(const AxisBox<2>& box) {
    RootSpec<2> r;
    r.diameter = 0.006;  // [m]
    r.segmentLength = 0.6 * r.diameter;
    r.totalLength = 0.025;  // [m]
    r.seed = {0.5 * (box.lo.x() + box.hi.x()), box.hi.y() - 0.6 * r.diameter};
    r.elongationRate = 0.1;               // [m/s]
    r.expansion.maxStrainPerStep = 2e-5;  // radial speed ≈ 0.04 m/s
    return r;
}

int usage(const char* problem) {
    std::fprintf(
        stderr,
        "rhizo-demo: %s\nusage: rhizo-demo [threads]\n"
        "       rhizo-demo --reference [threads] [--specimen FILE] [--margin M]\n"
        "                  [--root-length M] [--growth-pressure PA] [--elongation-rate V]\n"
        "                  [--pull-velocity V] [--pull-distance M] [--seed N] [--grown G]\n"
        "                  [--surcharge PA] [--sleep M] [--rest S] [--series CSV]\n"
        "                  [--progress M] [--replica R] [--pull-damping B]\n",
        problem);
    return 2;
}

/// A positive whole number of threads, or 0 when `text` is not one.
int parseThreads(const char* text) {
    char* end = nullptr;
    const long n = std::strtol(text, &end, 10);
    return (*end == '\0' && n > 0 && n <= 1024) ? static_cast<int>(n) : 0;
}

/// `text` as a finite number, or NaN when it is not one.
double parseNumber(const char* text) {
    char* end = nullptr;
    const double x = std::strtod(text, &end);
    return (end != text && *end == '\0' && std::isfinite(x)) ? x : std::nan("");
}

int referenceMain(int argc, char** argv, int threads) {
    demo::ReferenceDemoOptions o;
    o.threads = threads;
    // The numeric flags: the field each sets, whether 0 is allowed, and the rule it must meet.
    struct NumberFlag {
        const char* name;
        double* value;
        bool zeroAllowed;
        const char* rule;
    };
    const NumberFlag numbers[] = {
        {"--margin", &o.margin, true, "a distance >= 0 in metres (0 = no dormant soil)"},
        {"--root-length", &o.rootLength, false, "a length > 0 in metres"},
        {"--growth-pressure", &o.growthPressure, false, "a stress > 0 in pascals"},
        {"--elongation-rate", &o.elongationRate, false, "a speed > 0 in m/s"},
        {"--pull-velocity", &o.pullVelocity, false, "a speed > 0 in m/s"},
        {"--pull-distance", &o.pullDistance, false, "a length > 0 in metres"},
        {"--surcharge", &o.surcharge, true, "a stress >= 0 in pascals (0 = a free surface)"},
        {"--sleep", &o.sleepMargin, true, "a margin >= 0 in metres around the root (0 = off)"},
        {"--rest", &o.restBeforePull, true, "a time >= 0 in seconds (simulated)"},
        {"--progress", &o.progressEvery, true, "a length >= 0 in metres (0 = off)"},
        {"--pull-damping", &o.pullDamping, true, "a damping ratio in [0, 1]"},
    };
    for (int k = 2; k < argc; ++k) {
        const std::string a = argv[k];
        const bool hasValue = k + 1 < argc;
        const auto number = std::find_if(std::begin(numbers), std::end(numbers),
                                         [&](const NumberFlag& f) { return a == f.name; });
        if (number != std::end(numbers) && hasValue) {
            const double x = parseNumber(argv[++k]);
            if (!(number->zeroAllowed ? x >= 0.0 : x > 0.0)) {
                return usage((a + ": must be " + number->rule).c_str());
            }
            *number->value = x;
        } else if (a == "--specimen" && hasValue) {
            o.specimenFile = argv[++k];
        } else if (a == "--series" && hasValue) {
            o.seriesFile = argv[++k];
        } else if (a == "--grown" && hasValue) {
            o.grownFile = argv[++k];
        } else if ((a == "--seed" || a == "--replica") && hasValue) {
            char* end = nullptr;
            const long long n = std::strtoll(argv[++k], &end, 10);
            if (*end != '\0' || n < 0) return usage((a + ": must be a whole number >= 0").c_str());
            (a == "--seed" ? o.seed : o.replica) = static_cast<std::uint64_t>(n);
        } else if (parseThreads(argv[k]) > 0) {
            o.threads = parseThreads(argv[k]);
        } else {
            return usage(("unknown argument '" + a + "'").c_str());
        }
    }
    if (o.pullDamping > 1.0) return usage("--pull-damping: must be a damping ratio in [0, 1]");
    return demo::runReferenceDemo(o);
}

}  // namespace

int main(int argc, char** argv) {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    if (argc > 1 && std::strcmp(argv[1], "--reference") == 0) {
        return referenceMain(argc, argv, static_cast<int>(cores));
    }
    if (argc > 2) return usage("too many arguments");
    const int threads = argc > 1 ? parseThreads(argv[1]) : static_cast<int>(cores);
    if (threads == 0) return usage("threads: must be a whole number from 1 to 1024");

    SpecimenSpec<2> spec = smallSpecimenSpec();
    spec.box = {0.06, 0.05};  // [m]
    spec.threads = threads;
    auto specimen = prepareSpecimen(spec);
    if (!specimen) return fail("specimen", specimen.status());
    std::printf(
        "specimen: %lld disks in %.3f m x %.3f m, porosity %.4f (target %.2f), coordination "
        "%.2f, mean stress %.0f Pa, %lld steps, %.1f s\n",
        static_cast<long long>(specimen->particles), spec.box.x(), spec.box.y(), specimen->porosity,
        spec.porosity, specimen->coordination, specimen->meanStress,
        static_cast<long long>(specimen->steps), specimen->wallTime);

    World<2>& world = specimen->world;
    const AxisBox<2> box = specimen->box;
    GrowthSpec<2> growth;
    growth.roots = {demoRoot(box)};
    if (Status s = world.step(); !s) return fail("growth", s);
    growth.surcharge = lidStress(world.state().walls, box.lo, box.hi);
    auto grower = GrowthRun<2>::start(world, growth);
    if (!grower) return fail("growth", grower.status());
    auto t0 = std::chrono::steady_clock::now();
    std::int64_t step0 = world.state().step;
    if (Status s = grower->growAll(world); !s) return fail("growth", s);
    const auto roots = grower->trajectories(world);
    const RootTrajectory<2>& root = roots[0];
    std::printf(
        "growth: root of %.1f mm grown %.1f mm deep in %zu nodes, tortuosity %.4f, growth work "
        "%.3g J/m, surface held at %.0f Pa, %lld steps, %.1f s\n",
        1e3 * growth.roots[0].diameter, 1e3 * root.length, root.nodes.size(), root.tortuosity,
        root.growthWork, growth.surcharge, static_cast<long long>(world.state().step - step0),
        secondsSince(t0));
    if (root.stoppedBySoil) {
        std::printf("growth: the soil stopped the root at %.1f of %.1f mm\n", 1e3 * root.length,
                    1e3 * growth.roots[0].totalLength);
    }

    PulloutSpec<2> pull;
    pull.clamp.nodes = 1;
    pull.directionMode = PullDirection::kVertical;
    pull.velocity = 0.02;          // [m/s]
    pull.maxDisplacement = 0.008;  // [m]
    t0 = std::chrono::steady_clock::now();
    step0 = world.state().step;
    auto pulled = runPullout(world, roots, pull);
    if (!pulled) return fail("pullout", pulled.status());
    const PulloutResult<2>& p = *pulled;
    std::printf(
        "pullout: peak %.1f N/m at %.2f mm, strength %.3f MPa, residual %.1f N/m, energy %.3g "
        "J/m, failure mode %s, %d bonds broken, stopped by %s; inertial number %.1e%s; analytic "
        "slip capacity %.1f N/m, break capacity %.0f N/m (predicts %s); %lld steps, %.1f s\n",
        p.peakForce, 1e3 * p.displacementAtPeak, 1e-6 * p.strength, p.residualForce, p.energy,
        failureModeName(p.mode), p.brokenBonds, pulloutStopName(p.stop), p.inertialNumber,
        p.quasiStatic() ? "" : " (not quasi-static)", p.estimates.slipCapacity,
        p.estimates.breakCapacity, failureModeName(p.estimates.predicted),
        static_cast<long long>(world.state().step - step0), secondsSince(t0));
    return 0;
}
