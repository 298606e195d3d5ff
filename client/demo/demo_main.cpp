// rhizo-demo: the README's main job while the service is being built. It runs a small 2D scene
// on the core alone — soil disks with the reference study's size range (1.5–2.5 mm) settling
// under gravity in a rigid box with rolling resistance, with a short bonded chain (a "root" of
// 10 mm nodes) hanging into it — and prints what it simulated.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "core/world/world.hpp"

namespace {

using rhizo::Vec2;

rhizo::WorldSpec<2> demoScene() {
    rhizo::WorldSpec<2> spec;
    auto& s = spec.settings;
    s.gravity = {0.0, -9.81};
    s.contactModel = rhizo::ContactModel::kRollingResistance;
    s.localDamping = 0.0;
    s.seed = 7;
    spec.materials.density = {1800.0, 1000.0};  // soil, root [kg/m³]
    rhizo::ContactParams soil;
    soil.effectiveModulus = 20e6;  // E* [Pa]
    soil.stiffnessRatio = 2.0;
    soil.friction = 0.5;
    soil.rollingFriction = 0.2;
    soil.normalDampingRatio = 0.2;
    rhizo::ContactParams rootSoil = soil;
    rootSoil.friction = 0.4;
    spec.materials.contact = {soil, rootSoil, rootSoil, rootSoil};
    rhizo::BondParams root;
    root.modulus = 100e6;
    root.tensileStrength = 10e6;
    root.cohesion = 10e6;
    spec.materials.bond = {root};

    const double width = 0.1, height = 0.12;  // box [m]
    spec.walls = rhizo::boxWalls<2>(Vec2(0.0, 0.0), Vec2(width, height), 0);
    rhizo::Rng rng(s.seed);
    const double pitch = 2.6e-3;  // lattice spacing [m]
    for (double y = 2e-3; y < 0.07; y += pitch) {
        for (double x = 2e-3; x < width - 2e-3; x += pitch) {
            rhizo::ParticleSpec<2> p;
            p.position = {x + rng.uniform(-1e-4, 1e-4), y};
            p.radius = 0.5 * rng.uniform(1.5e-3, 2.5e-3);
            spec.particles.push_back(p);
        }
    }
    // A vertical chain of 10 mm root nodes, 5 mm apart, fixed at the top, above the soil.
    const auto first = static_cast<rhizo::ParticleId>(spec.particles.size());
    for (int k = 0; k < 6; ++k) {
        rhizo::ParticleSpec<2> n;
        n.position = {0.5 * width, 0.11 - 0.005 * k};
        n.radius = 5e-3;
        n.material = 1;
        if (k == 0) n.motion = rhizo::Motion::kPrescribed;
        spec.particles.push_back(n);
        if (k > 0) spec.bonds.push_back({first + k - 1, first + k, 0});
    }
    // Δt: a fraction of √(m_min/k_max) for the smallest disk against the stiffest contact.
    const double mMin = 1800.0 * M_PI * 0.75e-3 * 0.75e-3;
    s.timeStep = 0.15 * std::sqrt(mMin / soil.effectiveModulus);
    return spec;
}

}  // namespace

int main() {
    const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    auto world = rhizo::World<2>::create(demoScene(), threads);
    if (!world) {
        std::fprintf(stderr, "rhizo-demo: %s\n", world.status().toString().c_str());
        return 1;
    }
    const auto& st = world->state();
    std::printf("rhizo-demo: 2D, %zu particles (%zu bonds), dt = %.3g s (critical estimate %.3g s), "
                "%d threads\n",
                st.particles.size(), st.bonds.size(), st.timeStep, world->criticalStep().timeStep,
                threads);
    const auto t0 = std::chrono::steady_clock::now();
    const std::int64_t total = 60000, chunk = 10000;
    for (std::int64_t done = 0; done < total; done += chunk) {
        if (auto s = world->run(chunk); !s) {
            std::fprintf(stderr, "rhizo-demo: %s\n", s.toString().c_str());
            return 1;
        }
        const auto e = world->energy();
        std::printf("  step %7lld  t = %.4f s  kinetic %.3e J/m  elastic %.3e J/m  pairs %zu\n",
                    static_cast<long long>(st.step), st.time, e.kinetic, e.contactElastic,
                    st.pairs.size());
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("simulated %.4f s in %lld steps, wall %.2f s, %.3g particle-steps/s; "
                "%zu neighbour rebuilds, %zu bond breaks, state hash %016llx\n",
                st.time, static_cast<long long>(st.step), wall,
                static_cast<double>(st.particles.size()) * static_cast<double>(st.step) / wall,
                static_cast<std::size_t>(st.rebuilds), st.bonds.breaks.size(),
                static_cast<unsigned long long>(world->stateHash()));
    return 0;
}
