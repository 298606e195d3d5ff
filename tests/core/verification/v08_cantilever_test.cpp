// physics.md §8 V8: a bonded cantilever. A straight chain of N+1 touching balls (R = 5 mm,
// spacing ℓ = 2R, length L = N·ℓ between the clamped root centre and the tip centre), joined
// by N parallel bonds (Ē* = 100 MPa, κ̄* = 2.5, λ = 1, unbreakable), ball 0 clamped
// (prescribed, zero velocity and spin), a transverse tip load F (World::setExternalForce).
//
// Each bond is a rotational spring k̄_n·Ī = Ē*·Ī/ℓ and a shear spring k̄_s·Ā = Ē*·Ā/(κ̄*·ℓ)
// at the contact point x_k = (k − ½)ℓ. With rigid balls the tip deflection is the sum of the
// bond rotations M_k/(k̄_nĪ) times their lever L − x_k, M_k = F·(L − x_k), plus the shear slips:
//   δ_N = F·L³/(3·EI)·(1 − 1/(4N²)) + F·L·κ̄*/(Ē*·Ā),   EI = Ē*·Ī,
// which converges to the beam value F·L³/(3EI) + the shear term as N grows. The load keeps
// δ/L = 1e-3, so geometric nonlinearity is ~1e-6. Static equilibrium is reached with local
// damping α = 0.7 (run until the tip moves < 1e-9 of δ per 1000 steps).
// Tolerances: 1e-4 against δ_N (the equilibrium residual is ~1e-6, observed), and against
// the continuum value the error must shrink with N and stay within 1/(4N²) + 0.3%.

#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

constexpr double kRadius = 5e-3;    // [m]
constexpr double kModulus = 100e6;  // Ē* [Pa]
constexpr double kKappa = 2.5;      // κ̄* [-]

struct Deflection {
    double simulated;  ///< [m]
    double discrete;   ///< δ_N [m]
    double beam;       ///< F·L³/(3EI) + F·L·κ̄*/(Ē*·Ā) [m]
};

template <int D>
Deflection cantilever(int n) {
    BondParams bp;
    bp.modulus = kModulus;
    bp.stiffnessRatio = kKappa;
    bp.tensileStrength = 1e20;  // unbreakable [Pa]
    bp.cohesion = 1e20;         // [Pa]
    WorldSpec<D> spec = test::oneMaterialSpec<D>(1000, test::springContact(1e5, 4e4, 0.5), 1e-9);
    spec.settings.localDamping = 0.7;
    spec.materials.bond = {bp};
    for (int k = 0; k <= n; ++k) {
        ParticleSpec<D> p;
        p.radius = kRadius;
        p.position = test::vec<D>(2.0 * kRadius * k, 0.0);
        if (k == 0) p.motion = Motion::kPrescribed;
        spec.particles.push_back(p);
        if (k > 0) spec.bonds.push_back(BondSpec{k - 1, k, 0});
    }
    auto world = World<D>::create(spec);
    EXPECT_TRUE(world) << world.status().toString();
    EXPECT_TRUE(world->setTimeStep(0.8 * world->criticalStep().timeStep));

    const BondSection<D> s = bondSection<D>(bp, kRadius, kRadius);
    const double length = 2.0 * kRadius * n;                     // L [m]
    const double ei = kModulus * s.inertia;                      // EI [N·m²] (2D: per metre)
    const double shear = length * kKappa / (kModulus * s.area);  // shear compliance [m/N]
    const double force = 1e-3 * length / (length * length * length / (3 * ei) + shear);  // [N]
    EXPECT_TRUE(world->setExternalForce(n, test::vec<D>(0.0, -force)));

    double previous = 0.0, tip = 0.0;
    for (int chunk = 0; chunk < 500; ++chunk) {
        const Status st = world->run(1000);
        EXPECT_TRUE(st) << st.toString();
        if (!st) break;
        tip = -test::positionOf(*world, n).y();
        if (chunk > 5 && std::fabs(tip - previous) < 1e-9 * std::fabs(tip)) break;
        previous = tip;
    }
    const double bending = force * length * length * length / (3 * ei);
    return {tip, bending * (1.0 - 1.0 / (4.0 * n * n)) + force * shear, bending + force * shear};
}

template <int D>
void expectConvergenceToBeamDeflection() {
    double lastError = 1.0;
    for (int n : {4, 8, 16}) {
        const Deflection d = cantilever<D>(n);
        EXPECT_NEAR(d.simulated, d.discrete, 1e-4 * d.discrete) << "N = " << n;
        const double error = std::fabs(d.simulated / d.beam - 1.0);
        EXPECT_LT(error, 1.0 / (4.0 * n * n) + 3e-3) << "N = " << n;
        EXPECT_LT(error, lastError) << "N = " << n;
        lastError = error;
    }
    EXPECT_LT(lastError, 3e-3);  // N = 16: within 0.3% of F·L³/(3EI) + shear
}

TEST(BondedCantilever, DiskChainTipDeflectionConvergesToFL3Over3EIPlusShear) {
    expectConvergenceToBeamDeflection<2>();
}
TEST(BondedCantilever, SphereChainTipDeflectionConvergesToFL3Over3EIPlusShear) {
    expectConvergenceToBeamDeflection<3>();
}

}  // namespace
}  // namespace rhizo
