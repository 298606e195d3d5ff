// physics.md §8 V3: a ball launched without spin along a flat wall under gravity.
//
// Set-up (physics.md): R = 5 mm, ρ = 2500 kg/m³, v₀ = 1 m/s, μ = 0.8, g = 9.81 m/s². Contact:
// rolling-resistance law, k_n = m·ω₀² with ω₀ = 5000 rad/s (static overlap mg/k_n = 0.4 µm),
// k_s = k_n/2.5, no dashpots; Δt = 1e-4 s (the engine's limit is 1.7e-4 s). The ball starts
// at its static overlap.
//
// Expected: sliding with friction μmg until the contact point sticks at
//   t_s = (v₀ − v_r)/(μg),   v_r = v₀/(1 + I/mR²):
// disk 0.6667 m/s after 0.0425 s, sphere 0.7143 m/s after 0.0364 s. With rolling resistance the
// moment about the contact point is −μ_r·R·mg throughout, so the ball decelerates at
// μ_r·g/(1 + I/mR²) while rolling and stops at v₀/(μ_r g) = 1.019 s (μ_r = 0.1); μ_r = 0 rolls
// on at v_r. The stick transition leaves an undamped shear/rolling oscillation of amplitude
// ~μg/ω₀ ≈ 2 mm/s, so rolling speeds are averaged over windows of many periods.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

constexpr double kRadius = 5e-3;   // [m]
constexpr double kDensity = 2500;  // [kg/m³]
constexpr double kV0 = 1.0;        // [m/s]
constexpr double kFriction = 0.8;  // μ [-]
constexpr double kOmega0 = 5000;   // √(k_n/m) [rad/s]
constexpr double kDt = 1e-4;       // [s]

struct Sample {
    double time;      ///< [s]
    double velocity;  ///< v_x [m/s]
    double slip;      ///< contact-point slip speed v_x + ω_z·R [m/s]
};

template <int D>
std::vector<Sample> roll(double rollingFriction, double duration) {
    const double m = test::bodyMass<D>(kDensity, kRadius);  // [kg]
    const double kn = m * kOmega0 * kOmega0;                // [N/m]
    ContactParams c = test::springContact(kn, kn / 2.5, kFriction);
    c.rollingFriction = rollingFriction;
    const double overlap = m * test::kGravity / kn;  // static overlap [m]
    WorldSpec<D> spec = test::oneBallOnFloor<D>({kRadius, kDensity, overlap, kV0, 0.0}, c, kDt);
    spec.settings.gravity = test::vec<D>(0.0, -test::kGravity);
    spec.settings.contactModel = ContactModel::kRollingResistance;
    auto world = World<D>::create(spec);
    EXPECT_TRUE(world) << world.status().toString();
    std::vector<Sample> out;
    const auto steps = static_cast<int>(std::lround(duration / kDt));
    for (int k = 0; k < steps; ++k) {
        const Status s = world->step();
        EXPECT_TRUE(s) << s.toString();
        if (!s) break;
        const double v = test::velocityOf(*world, 0).x();
        const double w = test::zOf<D>(test::spinOf(*world, 0));
        out.push_back({world->state().time, v, v + w * kRadius});
    }
    return out;
}

/// First sample time at which `f(sample)` holds, or −1.
template <class F>
double firstTime(const std::vector<Sample>& samples, F f) {
    for (const Sample& s : samples) {
        if (f(s)) return s.time;
    }
    return -1.0;
}

double meanVelocity(const std::vector<Sample>& samples, double from, double to) {
    double sum = 0.0;
    int n = 0;
    for (const Sample& s : samples) {
        if (s.time >= from && s.time <= to) {
            sum += s.velocity;
            ++n;
        }
    }
    return n > 0 ? sum / n : 0.0;
}

template <int D>
void expectSlipThenRolling(double expectedSpeed, double expectedTime) {
    // The quoted figures are the closed form, to the digits physics.md gives.
    const double vr = kV0 / (1.0 + test::kInertiaRatio<D>);
    EXPECT_NEAR(vr, expectedSpeed, 5e-5);
    EXPECT_NEAR((kV0 - vr) / (kFriction * test::kGravity), expectedTime, 5e-5);
    const std::vector<Sample> s = roll<D>(0.0, 0.2);
    // Stick time to 1% (4 steps of 1e-4 s; the spring makes the transition ~1/ω₀ = 0.2 ms soft).
    const double stick = firstTime(s, [](const Sample& x) { return x.slip <= 0.0; });
    EXPECT_NEAR(stick, expectedTime, 0.01 * expectedTime);
    // Rolling speed to 0.3%: the window mean of the residual oscillation is ≪ 1 mm/s.
    EXPECT_NEAR(meanVelocity(s, expectedTime + 0.01, 0.2), expectedSpeed, 3e-3 * expectedSpeed);
}

TEST(BallOnFlatWall, DiskSlipsThenRollsAtTwoThirdsV0After0p0425s) {
    expectSlipThenRolling<2>(0.6667, 0.0425);
}
TEST(BallOnFlatWall, SphereSlipsThenRollsAtFiveSeventhsV0After0p0364s) {
    expectSlipThenRolling<3>(0.7143, 0.0364);
}

template <int D>
void expectStopAfterV0OverMuRG() {
    constexpr double kMuR = 0.1;
    const double stop = kV0 / (kMuR * test::kGravity);  // 1.019 s
    EXPECT_NEAR(stop, 1.019, 5e-4);
    const std::vector<Sample> s = roll<D>(kMuR, 1.2);
    // Stop time to 1%: the first step at which the ball no longer moves forward.
    const double stopped = firstTime(s, [](const Sample& x) { return x.velocity <= 0.0; });
    EXPECT_NEAR(stopped, stop, 0.01 * stop);
    // Rolling deceleration μ_r·g/(1 + I/mR²), from window means 0.4 s apart, to 1%.
    const double decel = (meanVelocity(s, 0.15, 0.25) - meanVelocity(s, 0.55, 0.65)) / 0.4;
    const double expected = kMuR * test::kGravity / (1.0 + test::kInertiaRatio<D>);
    EXPECT_NEAR(decel, expected, 0.01 * expected);
}

TEST(BallOnFlatWall, DiskWithRollingResistanceStopsAfterV0OverMuRG) {
    expectStopAfterV0OverMuRG<2>();
}
TEST(BallOnFlatWall, SphereWithRollingResistanceStopsAfterV0OverMuRG) {
    expectStopAfterV0OverMuRG<3>();
}

template <int D>
void expectRollsOnWithoutRollingResistance() {
    // μ_r = 0: no moment about the contact point, the rolling speed v_r holds past the time
    // at which μ_r = 0.1 would have stopped the ball; to 0.3% as above.
    const double vr = kV0 / (1.0 + test::kInertiaRatio<D>);
    const std::vector<Sample> s = roll<D>(0.0, 1.2);
    EXPECT_NEAR(meanVelocity(s, 1.0, 1.2), vr, 3e-3 * vr);
}

TEST(BallOnFlatWall, DiskWithoutRollingResistanceRollsOn) {
    expectRollsOnWithoutRollingResistance<2>();
}
TEST(BallOnFlatWall, SphereWithoutRollingResistanceRollsOn) {
    expectRollsOnWithoutRollingResistance<3>();
}

}  // namespace
}  // namespace rhizo
