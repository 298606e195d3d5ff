#include "client/demo/reference_demo.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>

#include "core/scenes/reference/reference_run.hpp"
#include "core/scenes/reference/reference_scene.hpp"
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
        "number %.2g%s\n",
        r.peakForce, 1e3 * r.displacementAtPeak, failureModeName(r.mode), r.brokenBonds,
        r.residualForce, r.energy, r.initialStiffness, r.inertialNumber,
        r.quasiStatic ? " (quasi-static)" : " (not quasi-static)");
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
}

}  // namespace

int runReferenceDemo(const ReferenceDemoOptions& o) {
    const auto t0 = Clock::now();
    ReferenceSceneOptions sceneOptions;
    sceneOptions.threads = o.threads;
    sceneOptions.rootLength = o.rootLength;
    sceneOptions.growthPressure = o.growthPressure;
    if (Status s = validateReferenceScene(sceneOptions); !s) return fail("scene", s);
    const ReferenceScene scene = referenceScene(sceneOptions);
    auto world = specimen(scene, o);
    if (!world) return fail("specimen", world.status());

    auto t1 = Clock::now();
    auto grown = growReferenceRoot(*world, scene, o.margin);
    if (!grown) return fail("growth", grown.status());
    const RootTrajectory<2>& root = grown->roots[0];
    std::printf(
        "growth: root of %.0f mm grown %.1f mm of %.1f mm (p_g %.2g MPa%s) in %zu nodes, tip "
        "%.1f mm deep, tortuosity %.4f, %zu of %zu disks active (margin %.2f m), %lld steps, "
        "%.1f s\n",
        1e3 * scene.growth.roots[0].diameter, 1e3 * root.length,
        1e3 * scene.growth.roots[0].totalLength, 1e-6 * scene.growth.roots[0].rule.growthPressure,
        root.stoppedBySoil ? ", stopped by the soil" : "", root.nodes.size(),
        1e3 * (scene.specimen.box.y() - root.positions.back().y()), root.tortuosity,
        grown->activeBodies, world->state().particles.size() - root.nodes.size(), o.margin,
        static_cast<long long>(grown->steps), secondsSince(t1));

    auto t2 = Clock::now();
    auto pulled = pullReferenceRoot(*world, scene, grown->roots, o.margin);
    if (!pulled) return fail("pullout", pulled.status());
    std::printf("pullout: %zu bodies active, %lld steps, %.1f s, stopped by %s\n",
                pulled->activeBodies, static_cast<long long>(pulled->result.steps),
                secondsSince(t2), pulloutStopName(pulled->result.stop));
    printPull(pulled->result);
    std::printf("reference scene wall time %.1f s on %d thread(s)\n", secondsSince(t0), o.threads);
    return 0;
}

}  // namespace rhizo::demo
