// rhizo-pullout-domain: the reference pullout scene (core/scenes/reference_scene.hpp) in the
// study's whole box (0.6 m × 0.4 m), with the soil far from the root dormant
// (core/scenes/dormant_soil.hpp), and the domain-size check of that reduction: the root is grown
// once with the soil beyond `growth margin` of its path frozen, then pulled from that grown state
// once per `pull margin`, each time with the soil beyond that margin frozen. Same grains, same
// root, same grown state: the pulls differ only in how much soil is simulated. Usage:
//   rhizo-pullout-domain <specimen file> [threads] [growth margin m] [pull margin m]...
// The specimen file is read if it exists, else prepared (the scene's specimen) and written.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/scenes/dormant_soil.hpp"
#include "core/scenes/pullout.hpp"
#include "core/scenes/reference_scene.hpp"
#include "core/scenes/root_growth.hpp"
#include "core/world/checkpoint_file.hpp"

using namespace rhizo;

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

int fail(const char* phase, const Status& s) {
    std::printf("%s: %s\n", phase, s.toString().c_str());
    return 1;
}

/// The box around the root's path from its seed to `depth` below it, widened by `margin`.
AxisBox<2> activeBox(const RootSpec<2>& root, double depth, double margin) {
    return boxAround<2>(root.seed, root.seed + depth * root.direction.normalized(), margin);
}

}  // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    if (argc < 2) {
        std::printf(
            "usage: rhizo-pullout-domain <specimen file> [threads] [growth margin m] "
            "[pull margin m]...\n");
        return 2;
    }
    const std::string file = argv[1];
    ReferenceSceneOptions options;
    options.threads = argc > 2 ? std::atoi(argv[2]) : 2;
    const double growthMargin = argc > 3 ? std::atof(argv[3]) : 0.08;
    std::vector<double> pullMargins;
    for (int k = 4; k < argc; ++k) pullMargins.push_back(std::atof(argv[k]));
    if (pullMargins.empty()) pullMargins = {growthMargin};
    if (Status s = validateReferenceScene(options); !s) return fail("scene", s);
    const ReferenceScene scene = referenceScene(options);
    const RootSpec<2>& root = scene.growth.roots[0];

    auto t0 = Clock::now();
    auto world = readCheckpointFile<2>(file, options.threads);
    if (!world) {
        auto soil = prepareSpecimen(scene.specimen);
        if (!soil) return fail("specimen", soil.status());
        std::printf("specimen prepared: %lld disks, porosity %.4f, %lld steps, %.1f s\n",
                    static_cast<long long>(soil->particles), soil->porosity,
                    static_cast<long long>(soil->steps), soil->wallTime);
        if (Status s = writeCheckpointFile(soil->world, file); !s) return fail("write", s);
        world = std::move(soil->world);
    }
    const std::size_t n = world->state().particles.size();
    std::printf("specimen: %zu disks, box %.2f m x %.2f m; root %.0f mm x %.0f mm\n", n,
                scene.specimen.box.x(), scene.specimen.box.y(), 1e3 * root.diameter,
                1e3 * root.totalLength);
    if (Status s = world->setWallServo(scene.lidWall, scene.lid); !s) return fail("lid", s);
    if (Status s = world->setWallServo(scene.sideWall, scene.side); !s) return fail("side", s);
    auto frozen = freezeOutside(*world, activeBox(root, root.totalLength, growthMargin));
    if (!frozen) return fail("freeze", frozen.status());
    const std::size_t activeGrowth = n - *frozen;
    auto t1 = Clock::now();
    const std::int64_t s0 = world->state().step;
    auto grower = RootGrower<2>::create(*world, scene.growth);
    if (!grower) return fail("growth", grower.status());
    if (Status s = grower->growAll(*world); !s) return fail("growth", s);
    const double growthWall = seconds(t1);
    const auto roots = grower->trajectories(*world);
    const std::int64_t growthSteps = world->state().step - s0;
    std::printf(
        "growth (margin %.3f m, %zu active of %zu): %lld steps, %.1f s, %.2f M active "
        "particle-steps/s; %zu nodes, length %.4f m, tortuosity %.4f\n",
        growthMargin, activeGrowth, n, static_cast<long long>(growthSteps), growthWall,
        static_cast<double>(activeGrowth) * static_cast<double>(growthSteps) / growthWall * 1e-6,
        roots[0].nodes.size(), roots[0].length, roots[0].tortuosity);
    // The root leaves through the lid: its materials do not touch the walls.
    const auto& ps = world->state().particles;
    const MaterialId wallMaterial = world->state().walls.spec[0].material;
    for (ParticleId id : {roots[0].nodes[1], roots[0].nodes.back()}) {
        if (Status s = world->setContactParams(ps.material[world->indexOf(id)], wallMaterial,
                                               inertContact());
            !s) {
            return fail("setup", s);
        }
    }
    if (Status s = world->setWallServo(scene.lidWall, scene.pullLid); !s) return fail("lid", s);
    const std::vector<std::byte> grown = world->saveCheckpoint();

    std::vector<double> peaks;
    for (double margin : pullMargins) {
        auto w = World<2>::loadCheckpoint(grown, options.threads);
        if (!w) return fail("reload", w.status());
        const Vec2 top = w->state().particles.position[w->indexOf(roots[0].nodes.front())];
        const Vec2 tip = w->state().particles.position[w->indexOf(roots[0].nodes.back())];
        // The pull lifts the root by up to maxDisplacement: the active box reaches that far up.
        AxisBox<2> box = boxAround<2>(top, tip, margin);
        box.hi.y() += scene.pullout.maxDisplacement;
        auto more = freezeOutside(*w, box);
        if (!more) return fail("freeze", more.status());
        const std::size_t active = n + roots[0].nodes.size() - frozenCount(w->state());
        auto t2 = Clock::now();
        auto r = runPullout(*w, roots, scene.pullout);
        if (!r) return fail("pullout", r.status());
        const double wall = seconds(t2);
        std::printf(
            "pull (margin %.3f m, %zu active): %lld steps, %.1f s, %.2f M active "
            "particle-steps/s, stop %s; peak %.1f N/m at %.2f mm, strength %.4f MPa, residual "
            "%.1f N/m, %s, bonds broken %d, inertial number %.3g%s%s\n",
            margin, active, static_cast<long long>(r->steps), wall,
            static_cast<double>(active) * static_cast<double>(r->steps) / wall * 1e-6,
            pulloutStopName(r->stop), r->peakForce, 1e3 * r->displacementAtPeak, 1e-6 * r->strength,
            r->residualForce, failureModeName(r->mode), r->brokenBonds, r->inertialNumber,
            r->warning.empty() ? "" : ": ", r->warning.c_str());
        peaks.push_back(r->peakForce);
    }
    for (std::size_t k = 0; k < peaks.size(); ++k) {
        std::printf(
            "domain-size check: pull margin %.3f m, peak %.1f N/m, %+.1f %% of margin "
            "%.3f m\n",
            pullMargins[k], peaks[k], 100.0 * (peaks[k] / peaks.back() - 1.0), pullMargins.back());
    }
    std::printf("wall time %.1f s\n", seconds(t0));
    return 0;
}
