// physics.md §8 V4: a ball on an incline with rolling resistance is at rest iff tan θ ≤ μ_r
// (μ_r = 0.1 → 5.71°, 0.2 → 11.31°) and tan θ ≤ μ.
//
// The incline is the flat floor of V3 with gravity tilted by θ (downhill is +x). Set-up:
// R = 5 mm, ρ = 2500 kg/m³, rolling-resistance law, k_n = m·ω₀² (ω₀ = 5000 rad/s),
// k_s = k_n/2.5, no dashpots, Δt = 1e-4 s. The ball starts at its static overlap under vertical
// gravity, and the tilt is ramped from 0 to θ over 0.1 s (≫ the contact periods ~1 ms, so the
// springs load quasi-statically: a sudden tilt would overshoot the static rolling moment by up
// to 2× and ratchet the ball down a slope it can hold), then held for 0.3 s.
//
// Just below the limit (tan θ = 0.95 μ_r) the ball stays put: it moves < 1 µm (elastic spring
// deflections are ~0.1 µm) and its speed stays < 1e-4 m/s. Just above (tan θ = 1.05 μ_r) it
// rolls with a = g(sin θ − μ_r cos θ)/(1 + I/mR²) (the moment balance about the contact point),
// checked to 3% from window-mean speeds 0.2 s apart. With tan θ ≤ μ_r but tan θ > μ it slides
// without turning at a = g(sin θ − μ cos θ), to 3%.

#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

constexpr double kRadius = 5e-3;   // [m]
constexpr double kDensity = 2500;  // [kg/m³]
constexpr double kOmega0 = 5000;   // √(k_n/m) [rad/s]
constexpr double kDt = 1e-4;       // [s]
constexpr double kRamp = 0.1;      // tilt ramp time [s]
constexpr double kHold = 0.3;      // time at the final tilt [s]

struct InclineRun {
    double moved;         ///< downhill displacement during the hold [m]
    double finalSpeed;    ///< |v| at the end [m/s]
    double acceleration;  ///< mean downhill acceleration over the hold, from window means [m/s²]
    double maxSpin;       ///< largest |ω| during the hold [rad/s]
};

template <int D>
InclineRun tiltAndHold(double tanTheta, double friction, double rollingFriction) {
    const double m = test::bodyMass<D>(kDensity, kRadius);  // [kg]
    const double kn = m * kOmega0 * kOmega0;                // [N/m]
    ContactParams c = test::springContact(kn, kn / 2.5, friction);
    c.rollingFriction = rollingFriction;
    const double overlap = m * test::kGravity / kn;  // [m]
    WorldSpec<D> spec = test::oneBallOnFloor<D>({kRadius, kDensity, overlap, 0.0, 0.0}, c, kDt);
    spec.settings.gravity = test::vec<D>(0.0, -test::kGravity);
    spec.settings.contactModel = ContactModel::kRollingResistance;
    auto world = World<D>::create(spec);
    EXPECT_TRUE(world) << world.status().toString();
    const double theta = std::atan(tanTheta);  // [rad]
    const auto rampSteps = static_cast<int>(std::lround(kRamp / kDt));
    const auto holdSteps = static_cast<int>(std::lround(kHold / kDt));
    InclineRun out{0.0, 0.0, 0.0, 0.0};
    double xStart = 0.0, vEarly = 0.0, vLate = 0.0;
    for (int k = 0; k < rampSteps + holdSteps; ++k) {
        const double phi = theta * std::fmin(1.0, static_cast<double>(k) / rampSteps);
        EXPECT_TRUE(world->setGravity(
            test::vec<D>(test::kGravity * std::sin(phi), -test::kGravity * std::cos(phi))));
        const Status s = world->step();
        EXPECT_TRUE(s) << s.toString();
        if (!s) break;
        const int h = k - rampSteps;  // steps into the hold
        const double v = test::velocityOf(*world, 0).x();
        if (h == 0) xStart = test::positionOf(*world, 0).x();
        // Window means over 0.05 s centred 0.05 s and 0.25 s into the hold.
        if (h >= 250 && h < 750) vEarly += v / 500.0;
        if (h >= 2250 && h < 2750) vLate += v / 500.0;
        if (h >= 0)
            out.maxSpin = std::fmax(out.maxSpin, std::fabs(test::zOf<D>(test::spinOf(*world, 0))));
    }
    out.moved = test::positionOf(*world, 0).x() - xStart;
    out.finalSpeed = test::velocityOf(*world, 0).norm();
    out.acceleration = (vLate - vEarly) / 0.2;
    return out;
}

template <int D>
void expectRestIffTanThetaBelowMuR() {
    for (double muR : {0.1, 0.2}) {
        // The limit angles physics.md quotes: atan 0.1 = 5.71°, atan 0.2 = 11.31°.
        EXPECT_NEAR(std::atan(muR) * 180.0 / M_PI, muR == 0.1 ? 5.71 : 11.31, 5e-3);
        const InclineRun below = tiltAndHold<D>(0.95 * muR, 0.5, muR);
        EXPECT_LT(std::fabs(below.moved), 1e-6) << "mu_r = " << muR;
        EXPECT_LT(below.finalSpeed, 1e-4) << "mu_r = " << muR;
        const InclineRun above = tiltAndHold<D>(1.05 * muR, 0.5, muR);
        const double theta = std::atan(1.05 * muR);
        const double expected = test::kGravity * (std::sin(theta) - muR * std::cos(theta)) /
                                (1.0 + test::kInertiaRatio<D>);
        EXPECT_GT(above.moved, 1e-4) << "mu_r = " << muR;
        EXPECT_NEAR(above.acceleration, expected, 0.03 * expected) << "mu_r = " << muR;
    }
}

TEST(BallOnIncline, DiskRestsIffTanThetaAtMostRollingFriction) {
    expectRestIffTanThetaBelowMuR<2>();
}
TEST(BallOnIncline, SphereRestsIffTanThetaAtMostRollingFriction) {
    expectRestIffTanThetaBelowMuR<3>();
}

template <int D>
void expectSlidesWhenTanThetaAboveFriction() {
    // μ = 0.08 < tan θ = 0.1 < μ_r = 0.2: friction cannot hold it, and its torque μmgR stays
    // below the rolling limit μ_r·R·mg, so the ball slides without turning.
    constexpr double kMu = 0.08, kMuR = 0.2, kTan = 0.1;
    const InclineRun r = tiltAndHold<D>(kTan, kMu, kMuR);
    const double theta = std::atan(kTan);
    const double expected = test::kGravity * (std::sin(theta) - kMu * std::cos(theta));
    EXPECT_NEAR(r.acceleration, expected, 0.03 * expected);
    // Not rolling: ω·R stays far below the sliding speed (≥ 0.05 m/s by the end).
    EXPECT_LT(r.maxSpin * kRadius, 1e-3);
}

TEST(BallOnIncline, DiskSlidesWhenTanThetaExceedsFrictionEvenBelowRollingFriction) {
    expectSlidesWhenTanThetaAboveFriction<2>();
}
TEST(BallOnIncline, SphereSlidesWhenTanThetaExceedsFrictionEvenBelowRollingFriction) {
    expectSlidesWhenTanThetaAboveFriction<3>();
}

}  // namespace
}  // namespace rhizo
