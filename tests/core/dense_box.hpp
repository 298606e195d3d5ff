#pragma once
/// A dense, polydisperse box of grains under gravity with a bonded chain inside, for the
/// determinism and checkpoint tests: small enough to run thousands of steps in a second or two,
/// busy enough that contacts form and break, neighbour lists are rebuilt and particles are
/// re-sorted spatially during the run.
///
/// Layout: a jittered lattice of `perAxis` grains (spacing 2.1·R_max, so the grains start just
/// apart) in a box of `boxWalls` with one spacing of headroom above; gravity along −e_{D−1}.
/// The chain bonds `chainLength` consecutive grains of the middle row along x. Contact
/// stiffness is chosen so that τ = √(m/k_n) = 1e-4 s for the largest grain; Δt = 0.15·τ_min,
/// well below the critical estimate, and the grains fall a few millimetres in 3000 steps.

#include <array>
#include <cmath>
#include <cstdint>

#include "core/base/rng.hpp"
#include "core/world/world.hpp"

namespace rhizo::testing {

template <int D>
struct DenseBoxOptions {
    std::array<int, D> perAxis{};   ///< grains per axis
    double radius = 1e-3;           ///< largest radius R_max [m]
    double radiusSpread = 0.2;      ///< radii uniform in [(1 − spread)·R_max, R_max] [-]
    double density = 2650.0;        ///< [kg/m³]
    double rollingFriction = 0.1;   ///< μ_r [-]
    double initialSpeed = 0.1;      ///< initial velocity components uniform in ±this [m/s]
    int chainLength = 6;            ///< bonded grains (0: no chain)
    bool servoTop = false;          ///< the top wall holds `servoForce` by servo control
    double servoForce = 5.0;        ///< target force [N] (2D: N/m)
    double bondStrength = 1e9;      ///< bond tensile strength and cohesion [Pa]
    std::int32_t reorderEvery = 2;  ///< spatial re-sort every n-th rebuild; 0 = never
    std::uint64_t seed = 7;
};

/// The box's side lengths [m] for the options (x .. up).
template <int D>
Vec<D> denseBoxSize(const DenseBoxOptions<D>& o) {
    const double spacing = 2.1 * o.radius;
    Vec<D> size;
    for (int a = 0; a < D; ++a) size[a] = spacing * o.perAxis[a];
    size[D - 1] += spacing;  // headroom for the servo wall
    return size;
}

template <int D>
WorldSpec<D> denseBox(const DenseBoxOptions<D>& o) {
    WorldSpec<D> spec;
    const double rMin = (1.0 - o.radiusSpread) * o.radius;
    const double massMax = o.density * bodyVolume<D>(o.radius);
    const double massMin = o.density * bodyVolume<D>(rMin);
    constexpr double kTau = 1e-4;  // √(m_max/k_n) [s]
    const double kn = massMax / (kTau * kTau);
    const double tauMin = std::sqrt(massMin / kn);

    spec.settings.timeStep = 0.15 * tauMin;
    spec.settings.gravity = -9.81 * Vec<D>::Unit(D - 1);
    spec.settings.contactModel = ContactModel::kRollingResistance;
    spec.settings.reorderEvery = o.reorderEvery;
    spec.settings.seed = o.seed;

    spec.materials.density = {o.density};
    ContactParams c;
    c.normalStiffness = kn;
    c.shearStiffness = kn / 2.5;
    c.friction = 0.5;
    c.rollingFriction = o.rollingFriction;
    c.normalDampingRatio = 0.2;
    spec.materials.contact = {c};
    BondParams b;
    // Bond normal stiffness k̄_n·Ā equal to the contact's: Ē* = k_n (2D), 2·k_n/(π·R) (3D).
    b.modulus = D == 2 ? kn : 2.0 * kn / (M_PI * o.radius);
    b.tensileStrength = o.bondStrength;
    b.cohesion = o.bondStrength;
    spec.materials.bond = {b};

    const double spacing = 2.1 * o.radius;
    const Vec<D> size = denseBoxSize(o);
    spec.walls = boxWalls<D>(Vec<D>::Zero(), size, 0);
    if (o.servoTop) {
        ServoSettings& s = spec.walls[2 * (D - 1) + 1].servo;
        s.enabled = true;
        s.targetForce = o.servoForce;
        s.maxSpeed = 0.1;
    }

    Rng rng(o.seed);
    std::array<int, D> cell{};
    int total = 1;
    for (int a = 0; a < D; ++a) total *= o.perAxis[a];
    for (int k = 0; k < total; ++k) {
        int rest = k;
        for (int a = 0; a < D; ++a) {
            cell[a] = rest % o.perAxis[a];
            rest /= o.perAxis[a];
        }
        ParticleSpec<D> p;
        p.radius = rng.uniform(rMin, o.radius);
        const double room = 0.5 * spacing - p.radius;  // ≥ 0.05·R_max
        for (int a = 0; a < D; ++a) {
            p.position[a] = spacing * (cell[a] + 0.5) + rng.uniform(-0.9, 0.9) * room;
            p.velocity[a] = rng.uniform(-o.initialSpeed, o.initialSpeed);
        }
        spec.particles.push_back(p);
    }
    // The chain: consecutive grains along x in the middle row (ids differ by 1 along x).
    int first = 0;
    int stride = 1;
    for (int a = 1; a < D; ++a) {
        stride *= o.perAxis[a - 1];
        first += stride * (o.perAxis[a] / 2);
    }
    for (int k = 0; k + 1 < o.chainLength; ++k) {
        spec.bonds.push_back({first + k, first + k + 1, 0});
    }
    return spec;
}

/// 2D: 64 × 48 = 3072 disks; 3D: 16 × 16 × 12 = 3072 spheres. Big enough that the particle
/// and pair loops split into several chunks on more than one thread.
template <int D>
DenseBoxOptions<D> standardBox() {
    DenseBoxOptions<D> o;
    if constexpr (D == 2) {
        o.perAxis = {64, 48};
    } else {
        o.perAxis = {16, 16, 12};
    }
    return o;
}

}  // namespace rhizo::testing
