// rhizo-pullout-domain: the reference pullout scene (core/scenes/reference/reference_scene.hpp) in
// the study's whole box (0.6 m × 0.4 m), with the soil far from the root dormant
// (core/scenes/specimen/dormant_soil.hpp), and the domain-size check of that reduction: the root is
// grown once with the soil beyond `growth margin` of its path frozen, then pulled from that grown
// state once per `pull margin`, each time with the soil beyond that margin frozen. Same grains,
// same root, same grown state: the pulls differ only in how much soil is simulated. Usage:
//   rhizo-pullout-domain <specimen file> [threads] [growth margin m] [pull margin m]...
// The specimen file is read if it exists, else prepared (the scene's specimen) and written.
// Environment:
//   RHIZO_GROWN_FILE=<path>  the grown state (world checkpoint, and the grower in <path>.grower):
//                            read if it exists (no growth), else grown and written.
//   RHIZO_REPLICAS="0 1 2"   replicas per margin (default "0"): replica 0 is the grown state as
//                            it is; replica r > 0 adds to every free body's velocity a random
//                            vector of at most RHIZO_KICK m/s per component (default 1e-6,
//                            seeded by r), a disturbance with no physical meaning that measures
//                            how far the pull's chaos alone moves the peak (the noise floor of
//                            the domain-size check).
// Besides the peak, each pull reports two smoother measures of the same curve: the mean force
// over the whole pull (pullout energy / displacement reached) and the mean of the samples after
// 3 mm (the slip phase).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "core/scenes/replica.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/reference/reference_run.hpp"
#include "core/scenes/reference/reference_scene.hpp"
#include "core/scenes/specimen/dormant_soil.hpp"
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

/// The samples' mean force beyond `from` m of clamp displacement [N/m]; 0 when there are none.
double meanForceBeyond(const std::vector<PulloutSample>& series, double from) {
    double sum = 0.0;
    int count = 0;
    for (const PulloutSample& s : series) {
        if (s.displacement <= from) continue;
        sum += s.force;
        ++count;
    }
    return count > 0 ? sum / count : 0.0;
}

std::vector<std::uint64_t> replicasFromEnvironment() {
    std::vector<std::uint64_t> replicas;
    if (const char* text = std::getenv("RHIZO_REPLICAS")) {
        std::istringstream in(text);
        for (std::uint64_t r; in >> r;) replicas.push_back(r);
    }
    if (replicas.empty()) replicas.push_back(0);
    return replicas;
}

struct PullRecord {
    double margin;
    std::uint64_t replica;
    double peak;
    double meanForce;  ///< energy / displacement reached [N/m]
    double slipForce;  ///< mean of the samples beyond 3 mm [N/m]
};

/// Mean and sample standard deviation of `values`.
std::pair<double, double> meanAndSpread(const std::vector<double>& values) {
    double mean = 0.0;
    for (double v : values) mean += v;
    mean /= static_cast<double>(values.size());
    double var = 0.0;
    for (double v : values) var += (v - mean) * (v - mean);
    const double n = static_cast<double>(values.size());
    return {mean, n > 1 ? std::sqrt(var / (n - 1)) : 0.0};
}

/// The grown root–soil state every pull starts from, and its root.
struct Grown {
    std::vector<std::byte> world;
    std::vector<std::byte> grower;  ///< GrowthRun::save
    std::vector<RootTrajectory<2>> roots;
};

/// Grows the root in `world` with the soil beyond `margin` of its path frozen, and prints it.
Result<Grown> grow(World<2>& world, const ReferenceScene& scene, double margin) {
    const std::size_t n = world.state().particles.size();
    auto t1 = Clock::now();
    auto g = growReferenceRoot(world, scene, margin);
    if (!g) return g.status();
    const double wall = seconds(t1);
    std::printf(
        "growth (margin %.3f m, %zu active of %zu): %lld steps, %.1f s, %.2f M active "
        "particle-steps/s; %zu nodes, length %.4f m, tortuosity %.4f\n",
        margin, g->activeBodies, n, static_cast<long long>(g->steps), wall,
        static_cast<double>(g->activeBodies) * static_cast<double>(g->steps) / wall * 1e-6,
        g->roots[0].nodes.size(), g->roots[0].length, g->roots[0].tortuosity);
    return Grown{world.saveCheckpoint(), std::move(g->grower), std::move(g->roots)};
}

/// The grown state from RHIZO_GROWN_FILE when it exists, else grown from the specimen (and
/// written there when the variable is set).
Result<Grown> grownState(const std::string& specimenFile, const ReferenceScene& scene, int threads,
                         double margin) {
    const char* grownFile = std::getenv("RHIZO_GROWN_FILE");
    const std::string growerFile = grownFile ? std::string(grownFile) + ".grower" : "";
    if (grownFile != nullptr) {
        auto bytes = readCheckpointBytes(grownFile);
        if (bytes) {
            auto world = World<2>::loadCheckpoint(*bytes, threads);
            if (!world) return world.status();
            auto growerBytes = readCheckpointBytes(growerFile);
            if (!growerBytes) return growerBytes.status();
            auto grower = GrowthRun<2>::load(*growerBytes);
            if (!grower) return grower.status();
            std::printf("grown state read from %s\n", grownFile);
            return Grown{std::move(*bytes), std::move(*growerBytes), grower->trajectories(*world)};
        }
    }
    auto world = readCheckpointFile<2>(specimenFile, threads);
    if (!world) {
        auto soil = prepareSpecimen(scene.specimen);
        if (!soil) return soil.status();
        std::printf("specimen prepared: %lld disks, porosity %.4f, %lld steps, %.1f s\n",
                    static_cast<long long>(soil->particles), soil->porosity,
                    static_cast<long long>(soil->steps), soil->wallTime);
        if (Status s = writeCheckpointFile(soil->world, specimenFile); !s) return s;
        world = std::move(soil->world);
    }
    auto grown = grow(*world, scene, margin);
    if (!grown) return grown.status();
    if (grownFile != nullptr) {
        RHIZO_RETURN_IF_ERROR(writeCheckpointBytes(grown->world, grownFile));
        RHIZO_RETURN_IF_ERROR(writeCheckpointBytes(grown->grower, growerFile));
    }
    return grown;
}

/// One pull from the grown state with the soil beyond `margin` of the root frozen.
Result<PullRecord> pull(const Grown& grown, const ReferenceScene& scene, int threads, double margin,
                        std::uint64_t replica, double kick) {
    auto w = World<2>::loadCheckpoint(grown.world, threads);
    if (!w) return w.status();
    auto frozen = freezeAroundPull(*w, scene, grown.roots[0], margin);
    if (!frozen) return frozen.status();
    if (replica > 0) {
        if (Status s = disturbIntoReplica(*w, replica, kick); !s) return s;
    }
    auto t0 = Clock::now();
    auto p = pullReferenceRoot(*w, scene, grown.roots, margin);
    if (!p) return p.status();
    const double wall = seconds(t0);
    const std::size_t active = p->activeBodies;
    const PulloutResult<2>* r = &p->result;
    const double reached = r->series.empty() ? 0.0 : r->series.back().displacement;
    PullRecord record{margin, replica, r->peakForce, reached > 0.0 ? r->energy / reached : 0.0,
                      meanForceBeyond(r->series, 3e-3)};
    std::printf(
        "pull (margin %.3f m, replica %llu, %zu active): %lld steps, %.1f s, %.2f M active "
        "particle-steps/s, stop %s; peak %.1f N/m at %.2f mm, strength %.4f MPa, mean force "
        "%.1f N/m, slip-phase force %.1f N/m, residual %.1f N/m, %s, bonds broken %d, inertial "
        "number %.3g%s%s\n",
        margin, static_cast<unsigned long long>(replica), active, static_cast<long long>(r->steps),
        wall, static_cast<double>(active) * static_cast<double>(r->steps) / wall * 1e-6,
        pulloutStopName(r->stop), r->peakForce, 1e3 * r->displacementAtPeak, 1e-6 * r->strength,
        record.meanForce, record.slipForce, r->residualForce, failureModeName(r->mode),
        r->brokenBonds, r->inertialNumber, r->warning.empty() ? "" : ": ", r->warning.c_str());
    return record;
}

/// Per margin: mean ± spread (sample standard deviation over the replicas) of each measure,
/// and the mean's difference from the widest margin's.
void summarise(const std::vector<PullRecord>& records, const std::vector<double>& margins) {
    auto column = [&](double margin, double PullRecord::*field) {
        std::vector<double> values;
        for (const PullRecord& r : records) {
            if (r.margin == margin) values.push_back(r.*field);
        }
        return meanAndSpread(values);
    };
    const double widest = margins.back();
    for (double margin : margins) {
        std::printf("domain-size check: pull margin %.3f m", margin);
        for (auto [name, field] :
             {std::pair{"peak", &PullRecord::peak}, std::pair{"mean force", &PullRecord::meanForce},
              std::pair{"slip-phase force", &PullRecord::slipForce}}) {
            const auto [mean, spread] = column(margin, field);
            const double reference = column(widest, field).first;
            std::printf("; %s %.1f ± %.1f N/m (%+.1f %% of margin %.3f m)", name, mean, spread,
                        100.0 * (mean / reference - 1.0), widest);
        }
        std::printf("\n");
    }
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
    const std::vector<std::uint64_t> replicas = replicasFromEnvironment();
    const double kick = std::getenv("RHIZO_KICK") ? std::atof(std::getenv("RHIZO_KICK")) : 1e-6;
    if (Status s = validateReferenceScene(options); !s) return fail("scene", s);
    const ReferenceScene scene = referenceScene(options);

    auto t0 = Clock::now();
    auto grown = grownState(file, scene, options.threads, growthMargin);
    if (!grown) return fail("grown state", grown.status());
    std::printf("root %.0f mm x %.1f mm, %zu nodes\n", 1e3 * scene.growth.roots[0].diameter,
                1e3 * grown->roots[0].length, grown->roots[0].nodes.size());
    std::vector<PullRecord> records;
    for (double margin : pullMargins) {
        for (std::uint64_t replica : replicas) {
            auto r = pull(*grown, scene, options.threads, margin, replica, kick);
            if (!r) return fail("pullout", r.status());
            records.push_back(*r);
        }
    }
    summarise(records, pullMargins);
    std::printf("wall time %.1f s\n", seconds(t0));
    return 0;
}
