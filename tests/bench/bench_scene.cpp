/// rhizo-bench-scene: runs one of the peer benchmark's scenes (/work/shared/peers/scenes) in
/// rhizo exactly as the LAMMPS input scripts do (in.settle3d / in.settle2d), times the stepping
/// and prints one JSON line with the speed and the end state in analyze.py's terms.
///
///   rhizo-bench-scene --scene FILE.data --steps N [--threads T] [--dump FILE]
///
/// Scene: the data file's atoms and box, the JSON's dimension. 3D: World<3>, walls at the box
/// faces x lo/hi, y lo/hi, z lo (open top), gravity −z. 2D: World<2> (true 2D), walls x lo/hi,
/// y lo, gravity −y; a disk gets the mass of the sphere of its diameter and the disk inertia
/// ½mR², as LAMMPS `nve/sphere disc` with a per-volume density does.
/// Law: linear spring–dashpot, k_n = 1e5 N/m, k_s = 2/7 k_n, absolute c_n = 0.32101 N·s/m,
/// c_s = 0, μ = 0.5 (particle–particle and particle–wall), no tension; Δt = 1.4e-6 s,
/// skin 0.5 mm. Velocities come from the data file (rest when it has none).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/world/world.hpp"
#include "tests/bench/lammps_data.hpp"

namespace rhizo::bench {

namespace {

/// CPU time of the whole process [s] (all threads).
double processCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

constexpr double kNormalStiffness = 1.0e5;             ///< k_n [N/m]
constexpr double kShearStiffness = 1.0e5 * 2.0 / 7.0;  ///< k_s [N/m]
constexpr double kNormalDamping = 0.32101;             ///< absolute c_n [N·s/m]
constexpr double kFriction = 0.5;                      ///< μ [-]
constexpr double kTimeStep = 1.4e-6;                   ///< Δt [s]
constexpr double kSkin = 0.5e-3;                       ///< Verlet skin [m]
constexpr double kGravity = 9.81;                      ///< [m/s²]

struct Options {
    std::string scene;
    std::int64_t steps = -1;
    int threads = 1;
    std::string dump;
};

[[noreturn]] void usage(const std::string& error) {
    std::fprintf(stderr,
                 "rhizo-bench-scene: %s\n"
                 "usage: rhizo-bench-scene --scene FILE.data --steps N [--threads T] "
                 "[--dump FILE]\n",
                 error.c_str());
    std::exit(2);
}

std::int64_t parseCount(const std::string& flag, const std::string& text, std::int64_t min) {
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || v < min) {
        usage(flag + " '" + text + "': must be an integer >= " + std::to_string(min));
    }
    return v;
}

Options parseArgs(int argc, char** argv) {
    Options o;
    for (int k = 1; k < argc; ++k) {
        const std::string flag = argv[k];
        if (flag == "--help" || flag == "-h") usage("runs a peer benchmark scene");
        if (flag != "--scene" && flag != "--steps" && flag != "--threads" && flag != "--dump") {
            usage("unknown argument '" + flag + "'");
        }
        if (k + 1 >= argc) usage(flag + " needs a value");
        const std::string value = argv[++k];
        if (flag == "--scene") {
            o.scene = value;
        } else if (flag == "--steps") {
            o.steps = parseCount(flag, value, 0);
        } else if (flag == "--threads") {
            o.threads = static_cast<int>(parseCount(flag, value, 1));
        } else {
            o.dump = value;
        }
    }
    if (o.scene.empty()) usage("--scene is required");
    if (o.steps < 0) usage("--steps is required");
    return o;
}

/// The end state in the terms of /work/shared/peers/analyze.py.
struct EndState {
    double translationalEnergy = 0.0;  ///< Σ ½mv² [J] (LAMMPS thermo `ke`, analyze.py ke_J)
    double rotationalEnergy = 0.0;     ///< Σ ½Iω² [J]
    std::int64_t contacts = 0;         ///< particle–particle pairs with gap < 0
    double meanRelOverlap = 0.0;       ///< mean δ/(Ri + Rj) over the contacts [-]
    double maxRelOverlap = 0.0;
    double bedHeight = 0.0;      ///< 2 × volume-weighted mean height above the floor [m]
    double solidFraction = 0.0;  ///< solid volume / (footprint × bed height) [-]
};

/// Calls f(i, j) once for every particle pair closer than `reach`, via a hashed cell grid.
template <int D, class F>
void forEachClosePair(const WorldState<D>& w, double reach, const F& f) {
    const auto& ps = w.particles;
    const std::size_t n = ps.size();
    auto cellOf = [&](const Vec<D>& x, int axis) {
        return static_cast<std::int64_t>(std::floor(x[axis] / reach));
    };
    auto key = [](const std::array<std::int64_t, 3>& c) {
        return (c[0] * 73856093) ^ (c[1] * 19349663) ^ (c[2] * 83492791);
    };
    std::unordered_map<std::int64_t, std::vector<std::int32_t>> cells;
    for (std::size_t p = 0; p < n; ++p) {
        std::array<std::int64_t, 3> c{0, 0, 0};
        for (int a = 0; a < D; ++a) c[a] = cellOf(ps.position[p], a);
        cells[key(c)].push_back(static_cast<std::int32_t>(p));
    }
    for (std::size_t p = 0; p < n; ++p) {
        std::array<std::int64_t, 3> c{0, 0, 0};
        for (int a = 0; a < D; ++a) c[a] = cellOf(ps.position[p], a);
        std::array<std::int64_t, 3> o{0, 0, 0};
        const int zr = D == 3 ? 1 : 0;
        for (o[0] = -1; o[0] <= 1; ++o[0]) {
            for (o[1] = -1; o[1] <= 1; ++o[1]) {
                for (o[2] = -zr; o[2] <= zr; ++o[2]) {
                    const auto it = cells.find(key({c[0] + o[0], c[1] + o[1], c[2] + o[2]}));
                    if (it == cells.end()) continue;
                    for (const std::int32_t q : it->second) {
                        if (static_cast<std::size_t>(q) > p) f(static_cast<std::int32_t>(p), q);
                    }
                }
            }
        }
    }
}

template <int D>
EndState endState(const WorldState<D>& w, const LammpsScene& scene) {
    const auto& ps = w.particles;
    EndState e;
    double rmax = 0.0;
    double weight = 0.0, weightedHeight = 0.0, solid = 0.0;
    constexpr int kUp = D - 1;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        const double r = ps.radius[p];
        rmax = std::max(rmax, r);
        e.translationalEnergy += 0.5 * ps.mass[p] * ps.velocity[p].squaredNorm();
        e.rotationalEnergy += 0.5 * ps.inertia[p] * spinNorm2(ps.spin[p]);
        const double wgt = D == 3 ? r * r * r : r * r;
        weight += wgt;
        weightedHeight += wgt * (ps.position[p][kUp] - scene.metaLo[kUp]);
        solid += D == 3 ? 4.0 / 3.0 * M_PI * r * r * r : M_PI * r * r;
    }
    e.bedHeight = weight > 0.0 ? 2.0 * weightedHeight / weight : 0.0;
    double footprint = scene.metaHi[0] - scene.metaLo[0];
    if (D == 3) footprint *= scene.metaHi[1] - scene.metaLo[1];
    e.solidFraction = e.bedHeight > 0.0 ? solid / (footprint * e.bedHeight) : 0.0;
    double overlapSum = 0.0;
    forEachClosePair<D>(w, 2.0 * rmax, [&](std::int32_t i, std::int32_t j) {
        const double sum = ps.radius[i] + ps.radius[j];
        const double overlap = sum - (ps.position[j] - ps.position[i]).norm();
        if (overlap <= 0.0) return;
        ++e.contacts;
        overlapSum += overlap / sum;
        e.maxRelOverlap = std::max(e.maxRelOverlap, overlap / sum);
    });
    e.meanRelOverlap = e.contacts > 0 ? overlapSum / static_cast<double>(e.contacts) : 0.0;
    return e;
}

/// Writes `id radius x y z vx vy vz` per particle in data-file ids (analyze.py's YADE format).
template <int D>
bool writeDump(const std::string& path, const World<D>& world, const LammpsScene& scene) {
    std::FILE* out = std::fopen(path.c_str(), "w");
    if (out == nullptr) return false;
    std::vector<std::size_t> order(scene.atoms.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return scene.atoms[a].id < scene.atoms[b].id; });
    const auto& ps = world.state().particles;
    std::fprintf(out, "id radius x y z vx vy vz\n");
    for (const std::size_t k : order) {
        const std::int32_t p = world.indexOf(static_cast<ParticleId>(k));
        double x[3] = {0.0, 0.0, scene.atoms[k].position[2]};
        double v[3] = {0.0, 0.0, 0.0};
        for (int a = 0; a < D; ++a) {
            x[a] = ps.position[p][a];
            v[a] = ps.velocity[p][a];
        }
        std::fprintf(out, "%lld %.12g %.12g %.12g %.12g %.12g %.12g %.12g\n",
                     static_cast<long long>(scene.atoms[k].id), ps.radius[p], x[0], x[1], x[2],
                     v[0], v[1], v[2]);
    }
    return std::fclose(out) == 0;
}

template <int D>
WorldSpec<D> makeSpec(const LammpsScene& scene) {
    WorldSpec<D> spec;
    spec.settings.timeStep = kTimeStep;
    spec.settings.gravity = Vec<D>::Zero();
    spec.settings.gravity[D - 1] = -kGravity;
    spec.settings.skin = kSkin;
    spec.settings.contactModel = ContactModel::kLinear;
    ContactParams c;
    c.normalStiffness = kNormalStiffness;
    c.shearStiffness = kShearStiffness;
    c.normalDampingCoeff = kNormalDamping;
    c.friction = kFriction;
    c.noTension = true;
    spec.materials.density = {scene.atoms.front().density};
    spec.materials.contact = {c};
    for (const DataAtom& a : scene.atoms) {
        ParticleSpec<D> p;
        p.radius = 0.5 * a.diameter;
        for (int k = 0; k < D; ++k) {
            p.position[k] = a.position[k];
            p.velocity[k] = a.velocity[k];
        }
        if constexpr (D == 2) {
            p.spin = a.angularVelocity[2];
        } else {
            p.spin = Vec3(a.angularVelocity[0], a.angularVelocity[1], a.angularVelocity[2]);
        }
        // LAMMPS: mass = density × sphere volume in 2D and 3D; inertia ½mR² (disc) or 2/5 mR².
        p.mass = a.density * 4.0 / 3.0 * M_PI * p.radius * p.radius * p.radius;
        p.inertia = kInertiaFactor<D> * p.mass * p.radius * p.radius;
        spec.particles.push_back(p);
    }
    // Planes at the box faces, open top (in.settle3d: x, y, z lo; in.settle2d: x, y lo).
    for (int axis = 0; axis < D; ++axis) {
        WallSpec<D> lo;
        lo.point = Vec<D>::Zero();
        lo.point[axis] = scene.boxLo[axis];
        lo.normal = Vec<D>::Unit(axis);
        spec.walls.push_back(lo);
        if (axis == D - 1) break;
        WallSpec<D> hi;
        hi.point = Vec<D>::Zero();
        hi.point[axis] = scene.boxHi[axis];
        hi.normal = -Vec<D>::Unit(axis);
        spec.walls.push_back(hi);
    }
    return spec;
}

template <int D>
int runScene(const Options& o, const LammpsScene& scene) {
    const auto setupStart = std::chrono::steady_clock::now();
    auto created = World<D>::create(makeSpec<D>(scene), o.threads);
    if (!created) {
        std::fprintf(stderr, "rhizo-bench-scene: %s\n", created.status().toString().c_str());
        return 1;
    }
    World<D>& world = *created;
    const double cpuStart = processCpuSeconds();
    const auto start = std::chrono::steady_clock::now();
    const Status ran = world.run(o.steps);
    const auto stop = std::chrono::steady_clock::now();
    const double cpu = processCpuSeconds() - cpuStart;
    if (!ran) {
        std::fprintf(stderr, "rhizo-bench-scene: %s\n", ran.toString().c_str());
        return 1;
    }
    const double setup = std::chrono::duration<double>(start - setupStart).count();
    const double wall = std::chrono::duration<double>(stop - start).count();
    const auto& st = world.state();
    const auto n = static_cast<double>(st.particles.size());
    const EndState e = endState<D>(st, scene);
    if (!o.dump.empty() && !writeDump<D>(o.dump, world, scene)) {
        std::fprintf(stderr, "rhizo-bench-scene: cannot write --dump %s\n", o.dump.c_str());
        return 1;
    }
    std::printf(
        "{\"code\": \"rhizo\", \"scene\": \"%s\", \"dim\": %d, \"particles\": %zu, "
        "\"steps\": %lld, \"threads\": %d, \"setup_s\": %.4f, \"wall_s\": %.4f, "
        "\"cpu_s\": %.4f, \"particle_steps_per_s\": %.6g, \"state_hash\": \"%016llx\", "
        "\"rebuilds\": %lld, "
        "\"pair_list\": %zu, \"kinetic_energy_J\": %.6g, \"rotational_energy_J\": %.6g, "
        "\"Z_pp\": %.4f, \"contacts_pp\": %lld, \"mean_rel_overlap\": %.4g, "
        "\"max_rel_overlap\": %.4g, \"bed_height_mm\": %.4f, \"solid_fraction\": %.4f}\n",
        o.scene.c_str(), D, st.particles.size(), static_cast<long long>(o.steps), o.threads, setup,
        wall, cpu, wall > 0.0 ? n * static_cast<double>(o.steps) / wall : 0.0,
        static_cast<unsigned long long>(world.stateHash()), static_cast<long long>(st.rebuilds),
        st.pairs.size(), e.translationalEnergy, e.rotationalEnergy,
        2.0 * static_cast<double>(e.contacts) / n, static_cast<long long>(e.contacts),
        e.meanRelOverlap, e.maxRelOverlap, e.bedHeight * 1e3, e.solidFraction);
    return 0;
}

}  // namespace

}  // namespace rhizo::bench

int main(int argc, char** argv) {
    using namespace rhizo::bench;
    const Options o = parseArgs(argc, argv);
    auto scene = readLammpsScene(o.scene);
    if (!scene) {
        std::fprintf(stderr, "rhizo-bench-scene: %s\n", scene.status().toString().c_str());
        return 1;
    }
    return scene->dimension == 2 ? runScene<2>(o, *scene) : runScene<3>(o, *scene);
}
