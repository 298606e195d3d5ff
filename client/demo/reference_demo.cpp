#include "client/demo/reference_demo.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <vector>

#include "core/scenes/reference/reference_run.hpp"
#include "core/scenes/reference/reference_scene.hpp"
#include "core/scenes/replica.hpp"
#include "core/scenes/specimen/dormant_soil.hpp"
#include "core/scenes/specimen/specimen.hpp"
#include "core/world/checkpoint_file.hpp"

namespace rhizo::demo {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

int fail(const char* stage, const Status& s) {
    std::fprintf(stderr, "rhizo-demo: reference %s failed: %s\n", stage, s.toString().c_str());
    return 1;
}

/// The scene's specimen: read from `file` when it holds one, else prepared (and written there).
Result<World<2>> specimen(const ReferenceScene& scene, const ReferenceDemoOptions& o) {
    if (!o.specimenFile.empty()) {
        auto world = readCheckpointFile<2>(o.specimenFile, o.threads);
        if (world) {
            std::printf("specimen: %zu disks read from %s\n", world->state().particles.size(),
                        o.specimenFile.c_str());
            return world;
        }
        if (world.status().code() != StatusCode::kNotFound) return world.status();
        // Refuse an unwritable path now, not after minutes of preparation.
        if (!std::ofstream(o.specimenFile, std::ios::app)) {
            return failedPrecondition("--specimen " + o.specimenFile + ": cannot write there");
        }
        std::remove(o.specimenFile.c_str());
    }
    auto soil = prepareSpecimen(scene.specimen);
    if (!soil) return soil.status();
    std::printf(
        "specimen: %lld disks in %.2f m x %.2f m, porosity %.4f (target %.2f), %lld steps, "
        "%.1f s\n",
        static_cast<long long>(soil->particles), scene.specimen.box.x(), scene.specimen.box.y(),
        soil->porosity, scene.specimen.porosity, static_cast<long long>(soil->steps),
        soil->wallTime);
    if (!o.specimenFile.empty()) {
        RHIZO_RETURN_IF_ERROR(writeCheckpointFile(soil->world, o.specimenFile));
        std::printf("specimen written to %s\n", o.specimenFile.c_str());
    }
    return std::move(soil->world);
}

void printPull(const PulloutResult<2>& r) {
    std::printf(
        "pullout: peak %.1f N/m at %.2f mm; failure mode %s (the study: sliding out), %d bonds "
        "broken; residual %.1f N/m, energy %.3g J/m, initial stiffness %.3g N/m/m; inertial "
        "number %.2g (%.2g with the shaft's stress at the peak)%s\n",
        r.peakForce, 1e3 * r.displacementAtPeak, failureModeName(r.mode), r.brokenBonds,
        r.residualForce, r.energy, r.initialStiffness, r.inertialNumber, r.inertialNumberAtPeak,
        r.quasiStatic() ? " (quasi-static)" : " (not quasi-static)");
    if (!r.warning.empty()) std::printf("pullout warning: %s\n", r.warning.c_str());
    // The two readings of the study's 9.21 MPa (pullout.hpp, reference_scene.hpp).
    std::printf(
        "pullout strength (the study reports 9.21 MPa): (A) per width, peak / (d·t) = %.4g MPa; "
        "(B) per circular section, peak·t / (pi d^2/4) = %.4g MPa (the reading the scene "
        "header defends)\n",
        1e-6 * r.strengthWidth, 1e-6 * r.strengthSection);
    const PulloutEstimates& e = r.estimates;
    std::printf(
        "estimates (physics.md §7): mean stress %.0f Pa, slip capacity %.1f N/m, break capacity "
        "%.0f N/m, critical length %.2f m, predicted %s\n",
        e.normalStress, e.slipCapacity, e.breakCapacity, e.criticalLength,
        failureModeName(e.predicted));
    std::printf(
        "on the root at the start: normal stress %.0f Pa over the embedded %.1f mm, interface "
        "shear mu*sigma %.0f Pa, slip capacity 2L*tau %.1f N/m (peak / that = %.2f); at the peak "
        "%.0f Pa\n",
        e.rootNormalStress, 1e3 * e.embeddedLength, e.rootInterfaceShear, e.rootSlipCapacity,
        e.rootSlipCapacity > 0.0 ? r.peakForce / e.rootSlipCapacity : 0.0,
        r.rootNormalStressAtPeak);
    // The shaft's share (each contact's normal load across the axis; end bearing left out).
    const double shaftSlip = 2.0 * e.embeddedLength * e.friction * e.rootShaftNormalStress;
    const double shaftSlipAtPeak =
        2.0 * e.embeddedLength * e.friction * r.rootShaftNormalStressAtPeak;
    std::printf(
        "on the root's shaft (normals across the axis only): normal stress %.0f Pa at the start, "
        "2L*mu*sigma %.1f N/m (peak / that = %.2f); %.0f Pa at the peak, 2L*mu*sigma %.1f N/m "
        "(peak / that = %.2f)\n",
        e.rootShaftNormalStress, shaftSlip, shaftSlip > 0.0 ? r.peakForce / shaftSlip : 0.0,
        r.rootShaftNormalStressAtPeak, shaftSlipAtPeak,
        shaftSlipAtPeak > 0.0 ? r.peakForce / shaftSlipAtPeak : 0.0);
}

/// The pull's force–displacement series as CSV (displacement [m], force [N/m], slip of the
/// deepest node [m], broken bonds, the normal stress on the root's shaft [Pa]).
Status writeSeries(const PulloutResult<2>& r, const std::string& path) {
    std::ofstream out(path);
    if (!out) return failedPrecondition("--series " + path + ": cannot write there");
    out << "displacement_m,force_n_per_m,slip_m,broken_bonds,shaft_stress_pa\n";
    out.precision(9);
    for (const PulloutSample& p : r.series) {
        out << p.displacement << ',' << p.force << ',' << p.slip << ',' << p.brokenBonds << ','
            << p.shaftStress << '\n';
    }
    return out ? Status::ok() : failedPrecondition("--series " + path + ": write failed");
}

/// Sleeping grains on, with `margin` [m] around the root, when margin > 0.
Status setSleep(World<2>& world, double margin) {
    if (margin <= 0.0) return Status::ok();
    SleepSettings sleep;
    sleep.enabled = true;
    sleep.rootMargin = margin;
    return world.setSleep(sleep);
}

/// The grown state from `o.grownFile` (world and grower), or nothing when the files are absent.
Result<std::optional<World<2>>> readGrown(const ReferenceDemoOptions& o,
                                          std::vector<RootTrajectory<2>>& roots) {
    if (o.grownFile.empty()) return std::optional<World<2>>{};
    auto world = readCheckpointFile<2>(o.grownFile, o.threads);
    if (!world) {
        if (world.status().code() == StatusCode::kNotFound) return std::optional<World<2>>{};
        return world.status();
    }
    auto bytes = readCheckpointBytes(o.grownFile + ".grower");
    if (!bytes) return bytes.status();
    auto grower = GrowthRun<2>::load(*bytes);
    if (!grower) return grower.status();
    roots = grower->trajectories(*world);
    return std::optional<World<2>>(std::move(*world));
}

/// Grows the scene's root in a specimen and prints the growth (and writes the grown state to
/// `o.grownFile` when given).
Result<World<2>> grow(const ReferenceScene& scene, const ReferenceDemoOptions& o,
                      std::vector<RootTrajectory<2>>& roots) {
    auto world = specimen(scene, o);
    if (!world) return world.status();
    RHIZO_RETURN_IF_ERROR(setSleep(*world, o.sleepMargin));
    const auto t0 = Clock::now();
    double nextPrint = o.progressEvery;
    const GrowthProgress progress = [&](const GrowthSample& g) {
        if (o.progressEvery <= 0.0 || g.grownLength < nextPrint) return;
        nextPrint += o.progressEvery;
        std::printf("  growth: %.1f mm at step %lld, %.0f s\n", 1e3 * g.grownLength,
                    static_cast<long long>(g.step), secondsSince(t0));
        std::fflush(stdout);
    };
    auto grown = growReferenceRoot(*world, scene, o.margin, progress);
    if (!grown) return grown.status();
    roots = grown->roots;
    const RootTrajectory<2>& root = roots[0];
    const RootSpec<2>& spec = scene.growth.roots[0];
    std::printf(
        "growth: root of %.0f mm grown %.1f mm of %.1f mm (p_g %.2g MPa, %.3g m/s%s) in %zu "
        "nodes, tip %.1f mm deep, tortuosity %.4f, %zu of %zu disks active (margin %.2f m), %zu "
        "asleep or frozen at the end, %lld steps, %.1f s\n",
        1e3 * spec.diameter, 1e3 * root.length, 1e3 * spec.totalLength,
        1e-6 * spec.rule.growthPressure, spec.elongationRate,
        root.stoppedBySoil ? ", stopped by the soil" : "", root.nodes.size(),
        1e3 * (scene.specimen.box.y() - root.positions.back().y()), root.tortuosity,
        grown->activeBodies, world->state().particles.size() - root.nodes.size(), o.margin,
        frozenCount(world->state()), static_cast<long long>(grown->steps), secondsSince(t0));
    if (!o.grownFile.empty()) {
        RHIZO_RETURN_IF_ERROR(writeCheckpointFile(*world, o.grownFile));
        RHIZO_RETURN_IF_ERROR(writeCheckpointBytes(grown->grower, o.grownFile + ".grower"));
        std::printf("grown state written to %s (and .grower)\n", o.grownFile.c_str());
    }
    return std::move(*world);
}

/// Every pair of materials' dashpots at damping ratio `beta` (normal and shear) [-].
Status setDamping(World<2>& world, double beta) {
    const std::size_t n = world.state().materials.count();
    for (std::size_t a = 0; a < n; ++a) {
        for (std::size_t b = a; b < n; ++b) {
            const auto ma = static_cast<MaterialId>(a), mb = static_cast<MaterialId>(b);
            ContactParams c = world.state().materials.pair(ma, mb);
            c.normalDampingRatio = beta;
            c.shearDampingRatio = beta;
            if (Status s = world.setContactParams(ma, mb, c); !s) return s;
        }
    }
    return Status::ok();
}

}  // namespace

int runReferenceDemo(const ReferenceDemoOptions& o) {
    const auto t0 = Clock::now();
    ReferenceSceneOptions sceneOptions;
    sceneOptions.threads = o.threads;
    sceneOptions.seed = o.seed;
    sceneOptions.surcharge = o.surcharge;
    sceneOptions.rootLength = o.rootLength;
    sceneOptions.growthPressure = o.growthPressure;
    sceneOptions.elongationRate = o.elongationRate;
    sceneOptions.pullVelocity = o.pullVelocity;
    sceneOptions.pullDistance = o.pullDistance;
    if (Status s = validateReferenceScene(sceneOptions); !s) return fail("scene", s);
    const ReferenceScene scene = referenceScene(sceneOptions);
    std::printf(
        "scene: root %.3g m at p_g %.3g MPa, elongation %.3g m/s; lid %s (%.4g Pa); pull %.3g m/s "
        "to %.3g mm; dormant margin %.3g m; sleep margin %.3g m (0 = off); seed %llu\n",
        o.rootLength, 1e-6 * o.growthPressure, o.elongationRate,
        o.surcharge > 0.0 ? "servo" : "free surface", o.surcharge, o.pullVelocity,
        1e3 * o.pullDistance, o.margin, o.sleepMargin, static_cast<unsigned long long>(o.seed));

    std::vector<RootTrajectory<2>> roots;
    auto stored = readGrown(o, roots);
    if (!stored) return fail("grown state", stored.status());
    std::optional<World<2>> world = std::move(*stored);
    if (world) {
        std::printf("grown state read from %s: root %.1f mm in %zu nodes, tortuosity %.4f\n",
                    o.grownFile.c_str(), 1e3 * roots[0].length, roots[0].nodes.size(),
                    roots[0].tortuosity);
    } else {
        auto grown = grow(scene, o, roots);
        if (!grown) return fail("growth", grown.status());
        world.emplace(std::move(*grown));
    }

    if (Status s = setSleep(*world, o.sleepMargin); !s) return fail("pullout", s);
    if (o.replica > 0) {
        if (Status s = disturbIntoReplica(*world, o.replica); !s) return fail("pullout", s);
        std::printf("replica %llu: every free grain's velocity disturbed by <= %.0e m/s\n",
                    static_cast<unsigned long long>(o.replica), kReplicaKick);
    }
    if (o.pullDamping >= 0.0) {
        if (Status s = setDamping(*world, o.pullDamping); !s) return fail("pullout", s);
        std::printf("pull damping: every contact pair's dashpots at beta_n = beta_s = %.3g\n",
                    o.pullDamping);
    }
    if (o.restBeforePull > 0.0) {
        const auto t1 = Clock::now();
        const auto steps =
            static_cast<std::int64_t>(std::ceil(o.restBeforePull / world->state().timeStep));
        if (Status s = world->run(steps); !s) return fail("rest before the pull", s);
        std::printf("rest: %.3g s (%lld steps) before the pull, %.1f s\n", o.restBeforePull,
                    static_cast<long long>(steps), secondsSince(t1));
    }
    auto t2 = Clock::now();
    double nextPrint = o.progressEvery;
    const PulloutProgress progress = [&](const PulloutSample& p, double) {
        if (o.progressEvery <= 0.0 || p.displacement < nextPrint) return;
        nextPrint += o.progressEvery;
        std::printf("  pull: %.2f mm, force %.1f N/m, %.0f s\n", 1e3 * p.displacement, p.force,
                    secondsSince(t2));
        std::fflush(stdout);
    };
    auto pulled = pullReferenceRoot(*world, scene, roots, o.margin, progress);
    if (!pulled) return fail("pullout", pulled.status());
    std::printf(
        "pullout: %zu bodies active, %.3g m/s to %.1f mm, %lld steps, %.1f s, stopped by "
        "%s\n",
        pulled->activeBodies, scene.pullout.velocity, 1e3 * scene.pullout.maxDisplacement,
        static_cast<long long>(pulled->result.steps), secondsSince(t2),
        pulloutStopName(pulled->result.stop));
    printPull(pulled->result);
    if (!o.seriesFile.empty()) {
        if (Status s = writeSeries(pulled->result, o.seriesFile); !s) return fail("pullout", s);
        std::printf("pull series written to %s\n", o.seriesFile.c_str());
    }
    std::printf("reference scene wall time %.1f s on %d thread(s)\n", secondsSince(t0), o.threads);
    return 0;
}

}  // namespace rhizo::demo
