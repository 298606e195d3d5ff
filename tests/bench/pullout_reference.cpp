// rhizo-pullout-reference: the lab-scale reference scene of issue 4 on a smaller box — 2D soil
// of 1.5–2.5 mm disks (density 1800 kg/m³, porosity 0.20, core/scenes/specimen defaults), a
// 10 mm root with σ̄_c = 10 MPa grown into it from the surface (core/scenes/root_growth), then
// pulled vertically at its anchored top node (core/scenes/pullout). Prints the pullout strength,
// the failure mode, the analytic estimates and the wall time of each phase. Not run in CI.
//
// Usage: rhizo-pullout-reference [width m] [height m] [root length m] [pull velocity m/s]
//                                [max displacement m] [threads] [seed] [elongation rate m/s]
//                                [lid stress Pa] [expansion strain per step]
// Defaults: 0.08 0.07 0.04 0.05 0.01 2 1 0.02 0 and the RootSpec default strain. The study's box is
// 0.6 m × 0.4 m and rigid; in a small rigid box the growing root compacts the whole specimen
// (stresses of 10⁵ Pa), so by default the lid is a servo at the given stress (0: a free surface); a
// negative lid stress keeps the lid rigid.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "core/scenes/pullout.hpp"
#include "core/scenes/root_growth.hpp"
#include "core/scenes/specimen.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point from) {
    return std::chrono::duration<double>(Clock::now() - from).count();
}

double arg(int argc, char** argv, int k, double fallback) {
    return argc > k ? std::atof(argv[k]) : fallback;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace rhizo;
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each phase's line as soon as it is done
    const double width = arg(argc, argv, 1, 0.08);
    const double height = arg(argc, argv, 2, 0.07);
    const double rootLength = arg(argc, argv, 3, 0.04);
    const double velocity = arg(argc, argv, 4, 0.05);
    const double maxDisplacement = arg(argc, argv, 5, 0.01);
    const int threads = static_cast<int>(arg(argc, argv, 6, 2));
    const auto seed = static_cast<std::uint64_t>(arg(argc, argv, 7, 1));
    const double elongation = arg(argc, argv, 8, 0.02);  // RootSpec default
    const double lidStress = arg(argc, argv, 9, 0.0);
    const double strain = arg(argc, argv, 10, 0.0);  // 0: the RootSpec default

    SpecimenSpec<2> soilSpec = smallSpecimenSpec();
    soilSpec.box = Vec2(width, height);
    soilSpec.threads = threads;
    soilSpec.seed = seed;
    auto t0 = Clock::now();
    auto soil = prepareSpecimen(soilSpec);
    if (!soil) {
        std::printf("specimen: %s\n", soil.status().toString().c_str());
        return 1;
    }
    std::printf("specimen: %lld disks, porosity %.4f, mean stress %.1f Pa, %.1f s\n",
                static_cast<long long>(soil->particles), soil->porosity, soil->meanStress,
                seconds(t0));
    World<2>& world = soil->world;
    if (lidStress >= 0.0) {
        ServoSettings lid;
        lid.enabled = true;
        lid.targetStress = lidStress;
        lid.area = width;
        lid.maxSpeed = 0.01;
        const Status s = world.setWallServo(3, lid);  // boxWalls: 3 is the high y wall
        if (!s) {
            std::printf("lid: %s\n", s.toString().c_str());
            return 1;
        }
    }

    GrowthSpec<2> growth;
    RootSpec<2> root;
    root.diameter = 0.01;
    root.segmentLength = 0.006;
    root.totalLength = rootLength;
    root.seed = Vec2(0.5 * width, soil->box.hi.y() - 0.5 * root.diameter - 1e-4);
    root.direction = Vec2(0.0, -1.0);
    root.elongationRate = elongation;
    root.material.bond.tensileStrength = 10e6;
    if (strain > 0.0) root.expansion.maxStrainPerStep = strain;
    growth.roots = {root};
    auto t1 = Clock::now();
    auto grower = RootGrower<2>::create(world, growth);
    if (!grower) {
        std::printf("growth: %s\n", grower.status().toString().c_str());
        return 1;
    }
    const Status grown = grower->growAll(world);
    if (!grown) {
        std::printf("growth: %s\n", grown.toString().c_str());
        return 1;
    }
    const auto roots = grower->trajectories(world);
    std::printf("growth: %zu nodes, length %.4f m, tortuosity %.4f, %lld steps so far, %.1f s\n",
                roots[0].nodes.size(), roots[0].length, roots[0].tortuosity,
                static_cast<long long>(world.state().step), seconds(t1));

    // The root leaves through the rigid lid: its materials do not touch the walls.
    const auto& ps = world.state().particles;
    const MaterialId wallMaterial = world.state().walls.spec[0].material;
    for (ParticleId id : {roots[0].nodes[1], roots[0].nodes.back()}) {
        const Status s =
            world.setContactParams(ps.material[world.indexOf(id)], wallMaterial, inertContact());
        if (!s) {
            std::printf("setup: %s\n", s.toString().c_str());
            return 1;
        }
    }
    PulloutSpec<2> pull;
    pull.directionMode = PullDirection::kVertical;
    pull.velocity = velocity;
    pull.maxDisplacement = maxDisplacement;
    pull.sampleInterval = 1e-4;
    auto t2 = Clock::now();
    const auto r = runPullout(world, roots, pull);
    if (!r) {
        std::printf("pullout: %s\n", r.status().toString().c_str());
        return 1;
    }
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
    std::printf("total wall time %.1f s\n", seconds(t0));
    return 0;
}
