// physics.md §8 V2: oblique impact of a non-spinning ball on a flat wall, in the gross-sliding
// branch tan θ = v_t/v_n ≥ 3.5·μ·(1+e_n) (sphere; disk: 3·μ·(1+e_n)), where the ball slides
// through the whole contact and the rigid-body impulse result holds for any k_s/k_n:
//   v_t' = v_t − μ(1+e_n)·v_n,   |ω'|·R = 2.5·μ(1+e_n)·v_n (sphere), 2·μ(1+e_n)·v_n (disk).
// (Below the threshold the answer depends on k_s/k_n; physics.md says not to test it.)
//
// Set-up: R = 5 mm, ρ = 2500 kg/m³, k_n = m·ω₀² with ω₀ = 1e4 rad/s, k_s = k_n/2.5, β = 0
// (e_n = 1), no gravity, v_n = 1 m/s, v_t = 2 m/s (tan θ = 2), μ = 0.1 and 0.2, 2000 steps per
// contact. The impulse is integrated with an O(Δt) error ≈ 1e-4 m/s; tolerance 1e-3 m/s on
// velocity changes of 0.2–0.4 m/s.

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

template <int D>
Rebound impact(double friction) {
    const double m = test::bodyMass<D>(kDensity, kRadius);  // [kg]
    const double kn = m * kOmega0 * kOmega0;                // [N/m]
    const double dt = M_PI / kOmega0 / 2000.0;              // [s]
    test::BallOnFloor ball{kRadius, kDensity, 0.0, kTangentSpeed, -kNormalSpeed};
    WorldSpec<D> spec =
        test::oneBallOnFloor<D>(ball, test::springContact(kn, kn / 2.5, friction), dt);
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

template <int D>
void expectSlidingImpulse() {
    // ω'R = (1/(I/mR²))·μ(1+e_n)v_n: 2.5 for a sphere, 2 for a disk.
    const double spinFactor = 1.0 / test::kInertiaRatio<D>;
    for (double mu : {0.1, 0.2}) {
        const Rebound r = impact<D>(mu);
        const double en = r.normalSpeed / kNormalSpeed;  // e_n, ≈ 1 at β = 0
        EXPECT_NEAR(en, 1.0, 1e-3);
        ASSERT_GE(kTangentSpeed / kNormalSpeed, (D == 3 ? 3.5 : 3.0) * mu * (1.0 + en));
        const double impulse = mu * (1.0 + en) * kNormalSpeed;  // tangential Δv [m/s]
        EXPECT_NEAR(r.tangentSpeed, kTangentSpeed - impulse, 1e-3) << "mu = " << mu;
        // The friction force acts in −x at the contact point below the centre: ω < 0. Its
        // lever is R − δ/2, not R: with δ(t) = δ_max·sin(ω₀t), δ_max = v_n/ω₀ (= 2% of R
        // here), the F_n-weighted mean lever is R·(1 − (π/8)·δ_max/R), a 0.8% correction to
        // the rigid-body formula that the engine resolves (without it the error is 8e-3 m/s).
        const double lever = 1.0 - M_PI / 8.0 * (kNormalSpeed / kOmega0) / kRadius;
        EXPECT_NEAR(-r.spinTimesR, spinFactor * impulse * lever, 1e-3) << "mu = " << mu;
    }
}

TEST(ObliqueImpact, SlidingBranchTangentialVelocityAndSpinMatchImpulseFormulas2D) {
    expectSlidingImpulse<2>();
}
TEST(ObliqueImpact, SlidingBranchTangentialVelocityAndSpinMatchImpulseFormulas3D) {
    expectSlidingImpulse<3>();
}

}  // namespace
}  // namespace rhizo
