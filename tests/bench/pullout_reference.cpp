// rhizo-pullout-reference: the reference pullout scene (core/scenes/reference/reference_scene.hpp)
// on a reduced box — 2D soil of 1.5–2.5 mm disks (1800 kg/m³, porosity 0.20), a 10 mm root with σ̄_c
// = 10 MPa grown into it from the surface, then pulled vertically at its anchored top node. Prints
// the pullout strength, the failure mode, the analytic estimates and the wall time of each phase;
// with a second width, runs the same root in a box of that width too and prints the peak force
// difference (the domain-size check). Not run in CI.
//
// Usage: rhizo-pullout-reference [scale] [width m] [threads] [seed] [compare width m]
//                                [pull velocity m/s] [surcharge Pa] [confining stress Pa]
//                                [root-soil friction] [crop from width m]
// Defaults: 0.2 (a 0.12 m × 0.08 m box) 0 (= scale × 0.6 m) 2 1 0 (no comparison), the
// scene's pull velocity, 0 (a free surface), 0 (prepared in the rigid box) and 0 (the scene's
// root–soil friction) and 0 (no crop: with a width W, the specimen is prepared W wide and the
// box cut out of its middle, so that every box width sees the same grains round the root).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "core/observe/soil_metrics.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/reference/reference_run.hpp"
#include "core/scenes/reference/reference_scene.hpp"
#include "core/scenes/specimen/specimen.hpp"

namespace {

using namespace rhizo;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point from) {
    return std::chrono::duration<double>(Clock::now() - from).count();
}

double arg(int argc, char** argv, int k, double fallback) {
    return argc > k ? std::atof(argv[k]) : fallback;
}

bool fail(const char* phase, const Status& s) {
    if (s) return false;
    std::printf("%s: %s\n", phase, s.toString().c_str());
    return true;
}

/// The window [c − w/2, c + w/2] × [0, lid] of a prepared specimen of width W, c = W/2, shifted
/// to start at x = 0: the grains wholly inside it (at rest), in new walls (the old lid height),
/// then `relax` steps with the scene's side and lid servos (the cut walls must take up the
/// stress the cut-away grains carried). Contact history starts afresh. For the domain-size
/// check on one realisation: every width sees the same grains around the root.
Result<World<2>> cropToWidth(const World<2>& wide, const ReferenceScene& scene, std::int64_t relax,
                             int threads) {
    const WorldState<2>& s = wide.state();
    const double width = scene.specimen.box.x();
    const double lidY = s.walls.spec[scene.lidWall].point.y();
    const double shift =
        0.5 * (s.walls.spec[1].point.x() + s.walls.spec[0].point.x()) - 0.5 * width;
    WorldSpec<2> ws;
    ws.settings = s.settings;
    ws.settings.timeStep = s.timeStep;
    ws.materials = s.materials;
    ws.walls = boxWalls<2>(Vec2(0.0, 0.0), Vec2(width, lidY), s.walls.spec[0].material);
    const auto& ps = s.particles;
    for (std::size_t k = 0; k < ps.size(); ++k) {
        const double x = ps.position[k].x() - shift;
        if (x - ps.radius[k] < 0.0 || x + ps.radius[k] > width) continue;
        ParticleSpec<2> p;
        p.position = Vec2(x, ps.position[k].y());
        p.radius = ps.radius[k];
        p.material = ps.material[k];
        ws.particles.push_back(p);
    }
    auto world = World<2>::create(std::move(ws), threads);
    if (!world) return world.status();
    RHIZO_RETURN_IF_ERROR(world->setWallServo(scene.lidWall, scene.lid));
    RHIZO_RETURN_IF_ERROR(world->setWallServo(scene.sideWall, scene.side));
    RHIZO_RETURN_IF_ERROR(world->run(relax));
    return world;
}

/// Specimen, growth, pull of one box; the pull's result, or nothing after printing the error.
std::optional<PulloutResult<2>> runScene(const ReferenceSceneOptions& options, double velocity,
                                         double rootSoilFriction, double cropFrom) {
    if (fail("scene", validateReferenceScene(options))) return std::nullopt;
    ReferenceScene scene = referenceScene(options);
    if (rootSoilFriction > 0.0) scene.growth.roots[0].material.soilFriction = rootSoilFriction;
    if (velocity > 0.0) {
        scene.pullout.velocity = velocity;
        scene.pullLid.maxSpeed = 2.0 * velocity;
    }
    std::printf("surcharge %.0f Pa, prepared under %.0f Pa\n", options.surcharge,
                options.confiningStress);
    std::printf("box %.4f m x %.4f m, root %.1f mm x %.0f mm, pull %.3g m/s to %.1f mm\n",
                scene.specimen.box.x(), scene.specimen.box.y(),
                1e3 * scene.growth.roots[0].diameter, 1e3 * scene.growth.roots[0].totalLength,
                scene.pullout.velocity, 1e3 * scene.pullout.maxDisplacement);
    auto t0 = Clock::now();
    SpecimenSpec<2> specimen = scene.specimen;
    if (cropFrom > 0.0) specimen.box.x() = cropFrom;
    auto soil = prepareSpecimen(specimen);
    if (!soil) {
        fail("specimen", soil.status());
        return std::nullopt;
    }
    std::printf("specimen: %lld disks, porosity %.4f, mean stress %.1f Pa, %.1f s\n",
                static_cast<long long>(soil->particles), soil->porosity, soil->meanStress,
                seconds(t0));
    if (cropFrom > 0.0) {
        auto cropped = cropToWidth(soil->world, scene, 50'000, options.threads);
        if (!cropped) {
            fail("crop", cropped.status());
            return std::nullopt;
        }
        soil->world = std::move(*cropped);
        std::printf("cropped from %.3f m to %.3f m: %zu disks, mean stress %.1f Pa\n", cropFrom,
                    scene.specimen.box.x(), soil->world.state().particles.size(),
                    meanStress(soil->world.state(), wallBox(soil->world.state())));
    }
    World<2>& world = soil->world;
    {  // the seed's clearance: distance from the seed point to the nearest grain surface
        const Vec2 seed = *scene.growth.roots[0].seed;
        const auto& ps = world.state().particles;
        double gap = 1.0;
        for (std::size_t k = 0; k < ps.size(); ++k) {
            gap = std::fmin(gap, (ps.position[k] - seed).norm() - ps.radius[k]);
        }
        std::printf("seed (%.4f, %.4f) m: nearest grain surface %.3f mm away%s\n", seed.x(),
                    seed.y(), 1e3 * gap, gap < 0.0 ? " (inside a grain)" : "");
    }
    auto t1 = Clock::now();
    auto grown = growReferenceRoot(world, scene, 0.0);  // every grain active
    if (!grown) {
        fail("growth", grown.status());
        return std::nullopt;
    }
    const auto& roots = grown->roots;
    std::printf("growth: %zu nodes, length %.4f m, tortuosity %.4f, %lld steps so far, %.1f s\n",
                roots[0].nodes.size(), roots[0].length, roots[0].tortuosity,
                static_cast<long long>(world.state().step), seconds(t1));
    auto t2 = Clock::now();
    auto pulled = pullReferenceRoot(world, scene, roots, 0.0);
    if (!pulled) {
        fail("pullout", pulled.status());
        return std::nullopt;
    }
    const PulloutResult<2>* r = &pulled->result;
    std::printf("pullout: %lld steps, %.1f s, stop: %s\n", static_cast<long long>(r->steps),
                seconds(t2), pulloutStopName(r->stop));
    std::printf("  peak force %.1f N/m at %.2f mm; pullout strength %.4f MPa (study: 9.21 MPa)\n",
                r->peakForce, 1e3 * r->displacementAtPeak, 1e-6 * r->strength);
    std::printf("  failure mode: %s; bonds broken %d", failureModeName(r->mode), r->brokenBonds);
    if (r->firstBreak.happened) {
        std::printf("; first break at segment %d, depth %.1f mm, force %.1f N/m",
                    r->firstBreak.segment, 1e3 * r->firstBreak.depth, r->firstBreak.force);
    }
    std::printf("\n  energy %.4f J/m, initial stiffness %.3g N/m/m, residual %.1f N/m\n", r->energy,
                r->initialStiffness, r->residualForce);
    std::printf("  inertial number %.3g%s%s\n", r->inertialNumber, r->warning.empty() ? "" : ": ",
                r->warning.c_str());
    const PulloutEstimates& e = r->estimates;
    std::printf(
        "  estimates: p %.0f Pa, mu %.2f, tau_i %.0f Pa, L %.1f mm, slip %.1f N/m, break %.0f "
        "N/m, L_c %.3f m, predicted %s\n",
        e.normalStress, e.friction, e.interfaceShear, 1e3 * e.embeddedLength, e.slipCapacity,
        e.breakCapacity, e.criticalLength, failureModeName(e.predicted));
    std::printf("wall time %.1f s\n", seconds(t0));
    return std::move(pulled->result);
}

}  // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each phase's line as soon as it is done
    ReferenceSceneOptions options;
    options.scale = arg(argc, argv, 1, 0.2);
    options.width = arg(argc, argv, 2, 0.0);
    options.threads = static_cast<int>(arg(argc, argv, 3, 2));
    options.seed = static_cast<std::uint64_t>(arg(argc, argv, 4, 1));
    const double compareWidth = arg(argc, argv, 5, 0.0);
    const double velocity = arg(argc, argv, 6, 0.0);
    options.surcharge = arg(argc, argv, 7, 0.0);
    options.confiningStress = arg(argc, argv, 8, 0.0);
    const double friction = arg(argc, argv, 9, 0.0);
    const double cropFrom = arg(argc, argv, 10, 0.0);
    const auto first = runScene(options, velocity, friction, cropFrom);
    if (!first) return 1;
    if (compareWidth <= 0.0) return 0;
    options.width = compareWidth;
    const auto second = runScene(options, velocity, friction, cropFrom);
    if (!second) return 1;
    const double diff = second->peakForce - first->peakForce;
    std::printf("domain-size check: peak %.1f N/m vs %.1f N/m at width %.4f m: %+.1f %%\n",
                first->peakForce, second->peakForce, compareWidth, 100.0 * diff / first->peakForce);
    return 0;
}
