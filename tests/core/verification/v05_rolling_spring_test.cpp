// physics.md §8 V5: the rolling spring of the rolling-resistance law between two fixed balls
// under an imposed relative rotation θ: M = k_s·R̄²·θ up to μ_r·R̄·F_n, then constant; on
// reversal it unloads elastically with the same stiffness down to the opposite limit.
//
// Set-up: two prescribed balls, R = 5 mm (R̄ = R/2), pre-overlap δ₀ = 10 µm, k_n = 1e5 N/m
// (F_n = k_n·δ₀ = 1 N), k_s = k_n/2.5, μ = 0.5, μ_r = 0.2: k_r = k_s·R̄² = 0.25 N·m/rad, limit
// 5e-4 N·m, yield rotation θ_y = 2 mrad. The balls spin in opposite senses (−Ω/2, +Ω/2,
// Ω = 1 rad/s): they roll on each other without slip at the contact point (no shear force), so
// the torque on a ball is the rolling moment alone. In 3D an extra relative twist about n̂ is
// imposed; the law must not resist it. Δt = 1e-5 s, θ loads to 3θ_y and unloads by 4θ_y.
// The law is incremental and the bodies do not move, so the moment is exact to round-off;
// tolerance 1e-6 of the limit.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

constexpr double kRadius = 5e-3;            // [m]
constexpr double kOverlap = 1e-5;           // δ₀ [m]
constexpr double kNormalK = 1e5;            // k_n [N/m]
constexpr double kShearK = kNormalK / 2.5;  // k_s [N/m]
constexpr double kMuR = 0.2;                // μ_r [-]
constexpr double kOmega = 1.0;              // relative spin Ω [rad/s]
constexpr double kTwist = 3.0;              // relative twist rate about n̂ (3D) [rad/s]
constexpr double kDt = 1e-5;                // [s]

template <int D>
Spin<D> ballSpin(double half, double twistHalf) {
    if constexpr (D == 2) {
        (void)twistHalf;
        return half;
    } else {
        return Vec3(twistHalf, 0.0, half);
    }
}

template <int D>
void expectElasticPlasticRollingSpring() {
    const double rbar = 0.5 * kRadius;                       // R̄ [m]
    const double kr = kShearK * rbar * rbar;                 // [N·m/rad]
    const double limit = kMuR * rbar * kNormalK * kOverlap;  // μ_r·R̄·F_n [N·m]
    const double thetaY = limit / kr;                        // [rad]
    EXPECT_NEAR(kr, 0.25, 1e-12);
    EXPECT_NEAR(limit, 5e-4, 1e-12);

    ContactParams c = test::springContact(kNormalK, kShearK, 0.5);
    c.rollingFriction = kMuR;
    WorldSpec<D> spec = test::twoBallsOnX<D>(kRadius, 2500, c, kDt, -kOverlap);
    spec.settings.contactModel = ContactModel::kRollingResistance;
    for (auto& p : spec.particles) p.motion = Motion::kPrescribed;
    auto world = World<D>::create(spec);
    ASSERT_TRUE(world) << world.status().toString();

    // Expected moment on ball 1 for relative rotation θ (ball 1 minus ball 0): the closed
    // form of loading to θ_max and unloading from it.
    double theta = 0.0, thetaMax = 0.0;
    bool unloading = false;
    auto expected = [&]() {
        if (!unloading) return -std::min(kr * theta, limit);
        return std::min(-limit + kr * (thetaMax - theta), limit);
    };
    const int loadSteps = static_cast<int>(std::lround(3.0 * thetaY / (kOmega * kDt)));
    const int unloadSteps = static_cast<int>(std::lround(4.0 * thetaY / (kOmega * kDt)));
    int checked = 0;
    for (int phase = 0; phase < 2; ++phase) {
        const double sign = phase == 0 ? 1.0 : -1.0;
        for (ParticleId id : {0, 1}) {
            const double half = (id == 0 ? -0.5 : 0.5) * sign;
            ASSERT_TRUE(world->setMotion(id, Motion::kPrescribed, Vec<D>::Zero(),
                                         ballSpin<D>(half * kOmega, half * kTwist)));
        }
        if (phase == 1) {
            unloading = true;
            thetaMax = theta;
        }
        for (int k = 0; k < (phase == 0 ? loadSteps : unloadSteps); ++k) {
            ASSERT_TRUE(world->step());
            theta += sign * kOmega * kDt;
            const double torque = test::zOf<D>(test::torqueOf(*world, 1));
            EXPECT_NEAR(torque, expected(), 1e-6 * limit) << "theta = " << theta;
            EXPECT_NEAR(test::zOf<D>(test::torqueOf(*world, 0)), -expected(), 1e-6 * limit);
            // The stored moment is the same, on j (sign by pair orientation); no shear force.
            const ContactHistory<D>& h = world->state().pairs.history[0];
            EXPECT_NEAR(std::fabs(test::zOf<D>(h.rollingMoment)), std::fabs(expected()),
                        1e-6 * limit);
            EXPECT_NEAR(spinNorm(h.shearForce), 0.0, 1e-12);
            if constexpr (D == 3) {
                // Twist about n̂ = x is projected out: no moment about x.
                EXPECT_NEAR(test::torqueOf(*world, 1).x(), 0.0, 1e-12);
                EXPECT_NEAR(h.rollingMoment.x(), 0.0, 1e-12);
            }
            ++checked;
        }
    }
    EXPECT_EQ(checked, loadSteps + unloadSteps);
    // The end state is on the opposite plateau: θ went 3θ_y up, then 4θ_y down.
    EXPECT_NEAR(test::zOf<D>(test::torqueOf(*world, 1)), limit, 1e-6 * limit);
}

TEST(RollingSpring, DiskMomentIsKsRbarSquaredThetaUpToMuRRbarFnThenConstantAndUnloadsElastically) {
    expectElasticPlasticRollingSpring<2>();
}
TEST(RollingSpring, SphereMomentIsKsRbarSquaredThetaUpToMuRRbarFnAndIgnoresTwist) {
    expectElasticPlasticRollingSpring<3>();
}

}  // namespace
}  // namespace rhizo
