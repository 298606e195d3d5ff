// physics.md §8 V2: oblique impact of a non-spinning ball on a flat wall, in the gross-sliding
// branch tan θ = v_t/v_n ≥ 3.5·μ·(1+e_n) (sphere; disk: 3·μ·(1+e_n)), where the ball slides
// through the whole contact and the rigid-body impulse result holds for any k_s/k_n:
//   v_t' = v_t − μ(1+e_n)·v_n,   |ω'|·R = 2.5·μ(1+e_n)·v_n (sphere), 2·μ(1+e_n)·v_n (disk).
// (Below the threshold the answer depends on k_s/k_n; physics.md says not to test it.)
//
// Set-up: R = 5 mm, ρ = 2500 kg/m³, k_n = m·ω₀² with ω₀ = 1e4 rad/s, k_s = k_n/2.5, no
// gravity, v_n = 1 m/s, v_t = 2 m/s (tan θ = 2), μ = 0.1 and 0.2, 2000 steps per contact. The
// impulse is integrated with an O(Δt) error ≈ 1e-4 m/s; tolerance 1e-3 m/s on velocity changes
// of 0.2–0.6 m/s. Two restitutions:
//   e_n = 1:   β = 0;
//   e_n = 0.5: β from e_n, β = −ln e_n/√(π² + ln² e_n) = 0.2155 (V1's tension-capable dashpot,
//              e_n = exp(−πβ/√(1−β²))), so that the (1 + e_n) factor is exercised. The Coulomb
//              limit is μ·F_n^l (spring part, PFC); with a tension-capable dashpot the contact
//              starts and ends at δ = 0, so ∫c_n·δ̇ dt = 0 and ∫F_n^l dt = ∫F_n dt = m(1+e_n)v_n:
//              the impulse formulas hold with the dashpot too.

#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

constexpr double kRadius = 5e-3;       // [m]
constexpr double kDensity = 2500;      // [kg/m³]
constexpr double kOmega0 = 1e4;        // √(k_n/m) [rad/s]
constexpr double kNormalSpeed = 1.0;   // v_n [m/s]
constexpr double kTangentSpeed = 2.0;  // v_t [m/s]

struct Rebound {
    double normalSpeed;   ///< v_n' [m/s], away from the wall
    double tangentSpeed;  ///< v_t' [m/s]
    double spinTimesR;    ///< ω'·R [m/s], z component
};

/// β = −ln e/√(π² + ln² e): the damping ratio whose tension-capable dashpot rebounds at e.
double dampingRatioFor(double restitution) {
    const double l = std::log(restitution);
    return -l / std::sqrt(M_PI * M_PI + l * l);
}

/// The lever of the sliding friction force over R [-]. While sliding, F_s = μ·k_n·δ, so its
/// F_s-weighted mean lever is R − ⟨δ²⟩/(2⟨δ⟩) with δ(t) = A·e^(−at)·sin(ω_d t) on [0, T]:
/// a = βω₀, ω_d = ω₀√(1−β²), A = v_n/ω_d, T = π/ω_d. In closed form
///   ∫δ dt = A·ω_d(1 + e^(−aT))/(a² + ω_d²),  ∫δ² dt = A²·(g/2)·ω_d²/(a² + ω_d²),
///   g = (1 − e^(−2aT))/(2a) (→ T as a → 0),
/// so ⟨δ²⟩/⟨δ⟩ = A·(g/2)·ω_d/(1 + e^(−aT)); at β = 0 the lever is R·(1 − (π/8)·(v_n/ω₀)/R).
double slidingLeverOverRadius(double beta) {
    const double a = beta * kOmega0;                                       // [1/s]
    const double wd = kOmega0 * std::sqrt(1.0 - beta * beta);              // ω_d [rad/s]
    const double amplitude = kNormalSpeed / wd;                            // A [m]
    const double t = M_PI / wd;                                            // T [s]
    const double g = a > 0.0 ? -std::expm1(-2.0 * a * t) / (2.0 * a) : t;  // [s]
    const double meanDelta2OverDelta = amplitude * 0.5 * g * wd / (1.0 + std::exp(-a * t));
    return 1.0 - 0.5 * meanDelta2OverDelta / kRadius;
}

/// β = 0 with the default (no-tension) dashpot, else a tension-capable one.
template <int D>
Rebound impact(double friction, double beta) {
    const double m = test::bodyMass<D>(kDensity, kRadius);  // [kg]
    const double kn = m * kOmega0 * kOmega0;                // [N/m]
    const double dt = M_PI / kOmega0 / 2000.0;              // [s]
    test::BallOnFloor ball{kRadius, kDensity, 0.0, kTangentSpeed, -kNormalSpeed};
    ContactParams contact = test::springContact(kn, kn / 2.5, friction);
    contact.normalDampingRatio = beta;
    if (beta > 0.0) contact.noTension = false;
    WorldSpec<D> spec = test::oneBallOnFloor<D>(ball, contact, dt);
    spec.particles[0].position = test::vec<D>(0.0, kRadius * (1.0 + 1e-9));  // just apart
    auto world = World<D>::create(spec);
    EXPECT_TRUE(world) << world.status().toString();
    const auto height = [&] { return test::positionOf(*world, 0).y() - kRadius; };
    bool touched = false;
    for (int k = 0; k < 10000; ++k) {
        const Status s = world->step();
        EXPECT_TRUE(s) << s.toString();
        if (height() < 0.0) {
            touched = true;
        } else if (touched) {
            break;
        }
    }
    EXPECT_TRUE(touched);
    const Vec<D>& v = test::velocityOf(*world, 0);
    return {v.y(), v.x(), test::zOf<D>(test::spinOf(*world, 0)) * kRadius};
}

/// The sliding branch at restitution `restitution` (1: β = 0).
template <int D>
void expectSlidingImpulse(double restitution) {
    // ω'R = (1/(I/mR²))·μ(1+e_n)v_n: 2.5 for a sphere, 2 for a disk.
    const double spinFactor = 1.0 / test::kInertiaRatio<D>;
    const double beta = restitution < 1.0 ? dampingRatioFor(restitution) : 0.0;
    for (double mu : {0.1, 0.2}) {
        const Rebound r = impact<D>(mu, beta);
        const double en = r.normalSpeed / kNormalSpeed;  // measured e_n
        // V1's tolerance at 2000 steps per contact.
        EXPECT_NEAR(en, restitution, 1e-3) << "beta = " << beta;
        ASSERT_GE(kTangentSpeed / kNormalSpeed, (D == 3 ? 3.5 : 3.0) * mu * (1.0 + en));
        const double impulse = mu * (1.0 + en) * kNormalSpeed;  // tangential Δv [m/s]
        EXPECT_NEAR(r.tangentSpeed, kTangentSpeed - impulse, 1e-3)
            << "mu = " << mu << ", e_n = " << restitution;
        // The friction force acts in −x at the contact point below the centre: ω < 0. Its
        // lever is R − δ/2, not R: the F_s-weighted mean lever (slidingLeverOverRadius) is a
        // 0.8% correction to the rigid-body formula at e_n = 1 (δ_max = v_n/ω₀ = 2% of R) that
        // the engine resolves (without it the error is 8e-3 m/s).
        const double lever = slidingLeverOverRadius(beta);
        EXPECT_NEAR(-r.spinTimesR, spinFactor * impulse * lever, 1e-3)
            << "mu = " << mu << ", e_n = " << restitution;
    }
}

TEST(ObliqueImpact, SlidingBranchTangentialVelocityAndSpinMatchImpulseFormulas2D) {
    expectSlidingImpulse<2>(1.0);
}
TEST(ObliqueImpact, SlidingBranchTangentialVelocityAndSpinMatchImpulseFormulas3D) {
    expectSlidingImpulse<3>(1.0);
}
TEST(ObliqueImpact, SlidingBranchWithRestitutionHalfMatchesOnePlusEnFormulas2D) {
    expectSlidingImpulse<2>(0.5);
}
TEST(ObliqueImpact, SlidingBranchWithRestitutionHalfMatchesOnePlusEnFormulas3D) {
    expectSlidingImpulse<3>(0.5);
}

}  // namespace
}  // namespace rhizo
