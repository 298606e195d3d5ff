// V12: the Hertz–Mindlin law (core/contact/laws/hertz_mindlin_law.hpp) on a head-on elastic
// impact, against Hertz's closed forms (Johnson, Contact Mechanics, 1985, §11.4):
//   δ_max = (15·m*·v² / (16·E*·√R*))^{2/5},   t_c = 2.87·(m*² / (R*·E*²·v))^{1/5}
// with v the closing speed, m* and R* the reduced mass and radius (a wall: m* = m, R* = R).
// Set-up (3D spheres): R = 1 mm, ρ = 2650 kg/m³, E* = 100 MPa, κ* = 1.2, v = 0.1 m/s, no
// damping, no gravity: δ_max ≈ 0.7 % of R*, t_c ≈ 0.1 ms, resolved in ≈ 2000 steps (so the
// step-counting error of t_c is ≲ 0.1 %, under the 1 % tolerance).
// Then V11's question for this law: the engine's time-step estimate × safety is stable for the
// impact, below the exact stability limit of the linearised contact at δ_max (conservative),
// and not absurdly small (≥ 0.3 × that limit).
// 2D: the law is refused (plane disks have no Hertz power law); the message says so.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/scenes/specimen/specimen.hpp"
#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

using test::velocityOf;

constexpr double kRadius = 1e-3;    // R [m]
constexpr double kDensity = 2650;   // ρ [kg/m³]
constexpr double kModulus = 100e6;  // E* [Pa]
constexpr double kRatio = 1.2;      // κ* = S_n/S_t [-]
constexpr double kSpeed = 0.1;      // closing speed v [m/s]

ContactParams hertzContact() {
    ContactParams c;
    c.effectiveModulus = kModulus;
    c.stiffnessRatio = kRatio;
    c.friction = 0.5;
    c.rollingFriction = 0.1;
    return c;
}

double mass() { return test::bodyMass<3>(kDensity, kRadius); }

/// One body's data of an impact: reduced mass and radius.
struct Impact {
    double reducedMass;          // m* [kg]
    double reducedRadius;        // R* [m]
    double maxOverlap() const {  // δ_max [m]
        return std::pow(
            15.0 * reducedMass * kSpeed * kSpeed / (16.0 * kModulus * std::sqrt(reducedRadius)),
            0.4);
    }
    double contactTime() const {  // t_c [s]
        return 2.87 *
               std::pow(reducedMass * reducedMass / (reducedRadius * kModulus * kModulus * kSpeed),
                        0.2);
    }
};

Impact ballBall() { return {0.5 * mass(), 0.5 * kRadius}; }
Impact ballWall() { return {mass(), kRadius}; }

/// Two equal spheres closing at kSpeed, `gap` apart [m].
WorldSpec<3> ballBallSpec(double dt, double gap) {
    WorldSpec<3> spec = test::twoBallsOnX<3>(kRadius, kDensity, hertzContact(), dt, gap);
    spec.settings.contactModel = ContactModel::kHertzMindlin;
    spec.particles[0].velocity = test::vec<3>(0.5 * kSpeed, 0.0);
    spec.particles[1].velocity = test::vec<3>(-0.5 * kSpeed, 0.0);
    return spec;
}

/// A sphere falling onto the floor at kSpeed, `gap` above it [m] (no gravity).
WorldSpec<3> ballWallSpec(double dt, double gap) {
    test::BallOnFloor b;
    b.radius = kRadius;
    b.density = kDensity;
    b.overlap = -gap;
    b.velocityY = -kSpeed;
    WorldSpec<3> spec = test::oneBallOnFloor<3>(b, hertzContact(), dt);
    spec.settings.contactModel = ContactModel::kHertzMindlin;
    return spec;
}

struct Measured {
    double contactTime;  // steps with overlap > 0, × Δt [s]
    double maxOverlap;   // [m]
    double restitution;  // separation speed / approach speed [-]
};

/// Runs until the contact has opened again; `overlap` and `speed` read the world.
template <class Overlap, class Speed>
Measured runImpact(World<3>& world, double dt, const Overlap& overlap, const Speed& speed) {
    Measured out{0.0, 0.0, 0.0};
    bool touched = false;
    std::int64_t inContact = 0;
    for (int k = 0; k < 200000; ++k) {
        const Status s = world.step();
        EXPECT_TRUE(s) << s.toString();
        if (!s) break;
        const double d = overlap(world);
        if (d > 0.0) {
            touched = true;
            ++inContact;
            out.maxOverlap = std::max(out.maxOverlap, d);
        } else if (touched) {
            break;
        }
    }
    EXPECT_TRUE(touched);
    out.contactTime = static_cast<double>(inContact) * dt;
    out.restitution = speed(world) / kSpeed;
    return out;
}

double pairOverlap(const World<3>& w) { return test::pairOverlap<3>(w); }
double pairSpeed(const World<3>& w) { return velocityOf<3>(w, 1).x() - velocityOf<3>(w, 0).x(); }
double floorOverlap(const World<3>& w) { return kRadius - w.state().particles.position[0].y(); }
double floorSpeed(const World<3>& w) { return w.state().particles.velocity[0].y(); }

TEST(HertzImpact, BallBallContactTimeAndOverlapMatchHertz3D) {
    const Impact impact = ballBall();
    const double dt = impact.contactTime() / 2000.0;
    auto world = World<3>::create(ballBallSpec(dt, 2e-6));
    ASSERT_TRUE(world) << world.status().toString();
    const Measured m = runImpact(*world, dt, pairOverlap, pairSpeed);
    EXPECT_NEAR(m.contactTime, impact.contactTime(), 0.01 * impact.contactTime());
    EXPECT_NEAR(m.maxOverlap, impact.maxOverlap(), 0.01 * impact.maxOverlap());
    EXPECT_NEAR(m.restitution, 1.0, 1e-3);  // elastic: no dashpot
}

TEST(HertzImpact, BallWallContactTimeAndOverlapMatchHertz3D) {
    const Impact impact = ballWall();
    const double dt = impact.contactTime() / 2000.0;
    auto world = World<3>::create(ballWallSpec(dt, 2e-6));
    ASSERT_TRUE(world) << world.status().toString();
    const Measured m = runImpact(*world, dt, floorOverlap, floorSpeed);
    EXPECT_NEAR(m.contactTime, impact.contactTime(), 0.01 * impact.contactTime());
    EXPECT_NEAR(m.maxOverlap, impact.maxOverlap(), 0.01 * impact.maxOverlap());
    EXPECT_NEAR(m.restitution, 1.0, 1e-3);
}

/// 2/ω_max of two equal free spheres joined by the law's tangent springs at overlap δ: the
/// normal mode ω² = S_n·2/m, the shear–rotation mode ω² = S_t·(2/m + 2a²/I) (a = R − δ/2) and the
/// rolling mode ω² = k_r·2/I, k_r = S_t·R̄², which are uncoupled for equal bodies.
double exactLimit(double overlap) {
    const double m = mass();
    const double inertia = 0.4 * m * kRadius * kRadius;
    const double rbar = 0.5 * kRadius;
    const double sn = 2.0 * kModulus * std::sqrt(rbar * overlap);
    const double st = sn / kRatio;
    const double arm = kRadius - 0.5 * overlap;
    const double omega2 = std::max({sn * 2.0 / m, st * (2.0 / m + 2.0 * arm * arm / inertia),
                                    st * rbar * rbar * 2.0 / inertia});
    return 2.0 / std::sqrt(omega2);
}

TEST(HertzTimeStep, EstimateIsStableConservativeAndNotTooSmall3D) {
    // The pair starts 2 µm apart (within the estimate's anticipation), so the estimate counts it
    // before it touches.
    WorldSpec<3> spec = ballBallSpec(1e-9, 2e-6);
    auto probe = World<3>::create(spec);
    ASSERT_TRUE(probe) << probe.status().toString();
    const double estimate = probe->criticalStep().timeStep;
    ASSERT_TRUE(std::isfinite(estimate));
    const double dt = estimate * spec.settings.safetyFactor;
    const double exact = exactLimit(ballBall().maxOverlap());
    EXPECT_LE(dt, exact);
    EXPECT_GE(dt, 0.3 * exact);

    spec.settings.timeStep = dt;
    spec.settings.watchdog.checkEvery = 1;
    auto world = World<3>::create(spec);
    ASSERT_TRUE(world) << world.status().toString();
    const double e0 = world->energy().kinetic;
    const Measured m = runImpact(*world, dt, pairOverlap, pairSpeed);
    // Stable: the bodies part with (nearly) the energy they met with, none created.
    EXPECT_LE(world->energy().kinetic, 1.01 * e0);
    EXPECT_NEAR(m.restitution, 1.0, 0.05);
}

TEST(HertzTimeStep, EstimateGrowsStifferWithOverlapAsHertzSays3D) {
    // S_n ∝ δ^{1/2}, so beyond the bound's reference overlap the estimate scales as δ^{-1/4}.
    const double rbar = 0.5 * kRadius;
    const double d1 = 0.10 * rbar, d2 = 0.40 * rbar;
    auto w1 = World<3>::create(ballBallSpec(1e-9, -d1));
    auto w2 = World<3>::create(ballBallSpec(1e-9, -d2));
    ASSERT_TRUE(w1) << w1.status().toString();
    ASSERT_TRUE(w2) << w2.status().toString();
    const double ratio = w2->criticalStep().timeStep / w1->criticalStep().timeStep;
    EXPECT_NEAR(ratio, std::pow(d2 / d1, -0.25), 0.02);
}

TEST(HertzValidation, RefusedIn2DWithItsReason) {
    WorldSpec<2> spec = test::twoBallsOnX<2>(kRadius, kDensity, hertzContact(), 1e-8, 1e-6);
    spec.settings.contactModel = ContactModel::kHertzMindlin;
    auto world = World<2>::create(spec);
    ASSERT_FALSE(world);
    EXPECT_EQ(world.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(world.status().message().find("settings.contactModel: kHertzMindlin"),
              std::string::npos)
        << world.status().message();
    EXPECT_NE(world.status().message().find("plane disks"), std::string::npos)
        << world.status().message();
}

TEST(HertzValidation, ASpecimenSpecAsksTheLaw) {
    SpecimenSpec<2> disks;
    disks.contactModel = ContactModel::kHertzMindlin;
    const Status s2 = validateSpecimenSpec(disks);
    EXPECT_NE(s2.message().find("spec.contactModel: kHertzMindlin is not defined for plane disks"),
              std::string::npos)
        << s2.message();
    SpecimenSpec<3> spheres;
    spheres.contactModel = ContactModel::kHertzMindlin;
    EXPECT_TRUE(validateSpecimenSpec(spheres)) << validateSpecimenSpec(spheres).toString();
    spheres.wall.normalDampingCoeff = 1.0;
    EXPECT_NE(validateSpecimenSpec(spheres).message().find("spec.wall.normalDampingCoeff = 1"),
              std::string::npos);
}

TEST(HertzValidation, ExplicitSpringsAreRefused3D) {
    WorldSpec<3> spec = ballBallSpec(1e-9, 2e-6);
    spec.materials.contact[0].normalStiffness = 1e5;
    auto world = World<3>::create(spec);
    ASSERT_FALSE(world);
    EXPECT_NE(world.status().message().find("materials.contact[0][0].normalStiffness = "),
              std::string::npos)
        << world.status().message();
    EXPECT_NE(world.status().message().find("Hertz-Mindlin"), std::string::npos);
}

}  // namespace
}  // namespace rhizo
