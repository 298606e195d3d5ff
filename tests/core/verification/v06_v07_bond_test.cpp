// physics.md §8 V6, V7: a parallel bond between two balls driven to failure in tension, in
// bending, and in shear under compression.
//
// Set-up: two touching balls R = 5 mm (L = 2R = 10 mm), λ = 1 (R̄ = R), Ē* = 100 MPa, κ̄* = 2.5,
// σ̄_c = 10 MPa. Section (physics.md §3): 2D Ā = 2R̄ = 0.01 m²/m, Ī = (2/3)R̄³; 3D Ā = πR̄²,
// Ī = πR̄⁴/4. Both balls are prescribed (no inertia: the bond law alone sets the forces), and
// each drive is split into ~1000 equal increments, so the force just before the break lies
// within one increment (0.1%) of the strength: tolerance 0.2%.
//   V6 tension:  F_c = σ̄_c·Ā = 100 kN/m (2D), 785.4 N (3D); elongation σ̄_c·L/Ē* = 1 mm.
//   V7 bending:  M_c = σ̄_c·Ī/R̄ = 166.7 N·m/m (2D), 0.982 N·m (3D), at θ_c = σ̄_c·L/(Ē*·R̄).
//   V7 shear:    F_s,c = (c̄ + p·tan φ̄)·Ā under a compressive normal stress p.
//   V7 twist (3D): M̄_t = k̄_s·J̄·θ_t with J̄ = 2Ī; a shear break at τ_max = |M̄_t|·R̄/J̄ = c̄,
//                M_t,c = c̄·J̄/R̄ = 1.963 N·m, at θ_t,c = c̄·κ̄*·L/(Ē*·R̄) = 0.5 rad.
// Bending uses opposite spins ±Ω/2 (the balls roll on each other: no shear at the contact
// point); shear uses equal spins Ω (pure tangential slip at fixed geometry, no bending); twist
// uses opposite spins ±Ω/2 about the bond axis (no slip, no bending).

#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

constexpr double kRadius = 5e-3;    // R [m]
constexpr double kModulus = 100e6;  // Ē* [Pa]
constexpr double kStrength = 10e6;  // σ̄_c [Pa]
constexpr double kDt = 1e-5;        // [s]
constexpr int kMaxSteps = 5000;

template <int D>
struct BondScene {
    Result<World<D>> world;
    BondSection<D> section;
};

template <int D>
BondScene<D> bondedPair(const BondParams& bp) {
    WorldSpec<D> spec =
        test::twoBallsOnX<D>(kRadius, 1000, test::springContact(1e5, 4e4, 0.5), kDt, 0.0);
    for (auto& p : spec.particles) p.motion = Motion::kPrescribed;
    spec.materials.bond = {bp};
    spec.bonds = {BondSpec{0, 1, 0}};
    return {World<D>::create(spec), bondSection<D>(bp, kRadius, kRadius)};
}

BondParams rootBond() {
    BondParams bp;
    bp.modulus = kModulus;
    bp.stiffnessRatio = 2.5;
    bp.tensileStrength = kStrength;
    bp.cohesion = kStrength;
    bp.frictionAngle = 0.0;
    return bp;
}

template <int D>
Status drive(World<D>& w, ParticleId id, const Vec<D>& v, const Spin<D>& spin) {
    return w.setMotion(id, Motion::kPrescribed, v, spin);
}

/// Steps until the first break or `kMaxSteps`; returns the steps taken.
template <int D>
int runUntilBreak(World<D>& w) {
    for (int k = 0; k < kMaxSteps; ++k) {
        const Status s = w.step();
        EXPECT_TRUE(s) << s.toString();
        if (!s || !w.state().bonds.breaks.empty()) return k + 1;
    }
    return kMaxSteps;
}

template <int D>
void expectTensionBreak(double expectedForce) {
    BondScene<D> scene = bondedPair<D>(rootBond());
    ASSERT_TRUE(scene.world) << scene.world.status().toString();
    World<D>& w = *scene.world;
    const double area = scene.section.area;
    EXPECT_NEAR(kStrength * area, expectedForce, 5e-4 * expectedForce);  // the quoted figure
    // 1 µm per step: the 1 mm elongation at break takes 1000 steps.
    ASSERT_TRUE(drive<D>(w, 1, test::vec<D>(1e-6 / kDt, 0.0), zeroSpin<D>()));
    ASSERT_TRUE(w.run(900));
    // Before the break: F̄_n = k̄_n·Ā·elongation, and the clamp's work is the strain energy
    // (the watchdog's balance, 1%: the staggered force lags the motion by one increment).
    const double stretch = test::positionOf(w, 1).x() - test::positionOf(w, 0).x() - 2 * kRadius;
    EXPECT_NEAR(w.state().bonds.history[0].normalForce, scene.section.kn * area * stretch,
                2e-3 * kStrength * area);
    EXPECT_NEAR(w.state().watchdog.externalWork, w.energy().bondElastic,
                0.01 * w.energy().bondElastic);
    runUntilBreak(w);
    ASSERT_EQ(w.state().bonds.breaks.size(), 1u);
    const BondBreak<D>& br = w.state().bonds.breaks[0];
    EXPECT_EQ(br.mode, BreakMode::kTension);
    EXPECT_EQ(br.a, 0);
    EXPECT_EQ(br.b, 1);
    EXPECT_TRUE(w.state().bonds.broken[0]);
    EXPECT_NEAR(br.normalForce, kStrength * area, 2e-3 * kStrength * area);
    EXPECT_GE(br.maxNormalStress, kStrength);
    const double elongation = test::positionOf(w, 1).x() - test::positionOf(w, 0).x() - 2 * kRadius;
    const double expectedElongation = kStrength * 2 * kRadius / kModulus;  // 1 mm
    EXPECT_NEAR(elongation, expectedElongation, 2e-3 * expectedElongation);
    // Broken: apart, no force on either body.
    ASSERT_TRUE(w.step());
    EXPECT_EQ(test::velocityOf(w, 1).x(), 1e-6 / kDt);
    EXPECT_EQ(w.state().particles.force[w.indexOf(1)].norm(), 0.0);
}

TEST(ParallelBond, TensionBreaksAtStrengthTimesArea100kNPerMetre2D) {
    expectTensionBreak<2>(100e3);
}
TEST(ParallelBond, TensionBreaksAtStrengthTimesArea785NewtonsAt5mm3D) {
    expectTensionBreak<3>(785.4);
}

template <int D>
void expectBendingBreak(double expectedMoment) {
    BondScene<D> scene = bondedPair<D>(rootBond());
    ASSERT_TRUE(scene.world) << scene.world.status().toString();
    World<D>& w = *scene.world;
    const BondSection<D>& s = scene.section;
    const double momentC = kStrength * s.inertia / s.radius;  // M_c [N·m]
    EXPECT_NEAR(momentC, expectedMoment, 5e-4 * expectedMoment);
    // θ_c = 0.2 rad in 1000 increments of relative rotation Ω·Δt.
    const double thetaC = kStrength * 2 * kRadius / (kModulus * s.radius);
    const double omega = thetaC / 1000 / kDt;  // Ω [rad/s]
    ASSERT_TRUE(drive<D>(w, 0, Vec<D>::Zero(), test::spinZ<D>(-0.5 * omega)));
    ASSERT_TRUE(drive<D>(w, 1, Vec<D>::Zero(), test::spinZ<D>(0.5 * omega)));
    ASSERT_TRUE(w.run(500));
    // Elastic: M̄_b = k̄_n·Ī·θ on ball 1, opposing the rotation; no shear force.
    const double theta = 500 * omega * kDt;
    EXPECT_NEAR(test::zOf<D>(test::torqueOf(w, 1)), -s.kn * s.inertia * theta, 1e-6 * momentC);
    EXPECT_NEAR(w.state().bonds.history[0].normalForce, 0.0, 1e-9 * kStrength * s.area);
    const int steps = runUntilBreak(w);
    ASSERT_EQ(w.state().bonds.breaks.size(), 1u);
    const BondBreak<D>& br = w.state().bonds.breaks[0];
    // A bending break is a tensile break at the rim: σ_max = |M̄_b|·R̄/Ī ≥ σ̄_c.
    EXPECT_EQ(br.mode, BreakMode::kTension);
    EXPECT_NEAR(br.shearForce, 0.0, 1e-9 * kStrength * s.area);
    const double moment = spinNorm(w.state().bonds.history[0].bendMoment);  // last intact
    EXPECT_NEAR(moment, momentC, 2e-3 * momentC);
    const double thetaAtBreak = (500 + steps) * omega * kDt;
    EXPECT_NEAR(thetaAtBreak, thetaC, 2e-3 * thetaC);
}

TEST(ParallelBond, BendingBreaksAtStrengthTimesInertiaOverRadius166NmPerMetre2D) {
    expectBendingBreak<2>(166.67);
}
TEST(ParallelBond, BendingBreaksAtStrengthTimesInertiaOverRadius0p982Nm3D) {
    expectBendingBreak<3>(0.9817);
}

/// Compresses the bond to a normal stress p [Pa], then shears it to failure.
template <int D>
void expectShearBreak(double pressure) {
    BondParams bp = rootBond();
    bp.cohesion = 2e6;              // c̄ [Pa], below σ̄_c so shear governs
    bp.frictionAngle = M_PI / 6.0;  // φ̄ = 30°
    BondScene<D> scene = bondedPair<D>(bp);
    ASSERT_TRUE(scene.world) << scene.world.status().toString();
    World<D>& w = *scene.world;
    const BondSection<D>& s = scene.section;
    // Compression: closing by p·L/Ē* in 200 steps.
    const double closing = pressure * 2 * kRadius / kModulus;  // [m]
    if (closing > 0.0) {
        ASSERT_TRUE(drive<D>(w, 1, test::vec<D>(-closing / 200 / kDt, 0.0), zeroSpin<D>()));
        ASSERT_TRUE(w.run(200));
        ASSERT_TRUE(drive<D>(w, 1, Vec<D>::Zero(), zeroSpin<D>()));
    }
    const double sigma = w.state().bonds.history[0].normalForce / s.area;  // tension > 0 [Pa]
    EXPECT_NEAR(-sigma, pressure, 0.01 * pressure + 1e-9);
    ASSERT_TRUE(w.state().bonds.breaks.empty());
    // Shear: equal spins, slip rate Ω·(arm_a + arm_b) at the contact point; the break slip
    // τ̄_c/k̄_s (≤ 0.8 mm) in ~800 increments of 1 µm.
    const double arms = 2 * kRadius - closing;  // arm_a + arm_b = 2R − δ [m]
    const double omega = 1e-6 / arms / kDt;     // [rad/s]
    ASSERT_TRUE(drive<D>(w, 0, Vec<D>::Zero(), test::spinZ<D>(omega)));
    ASSERT_TRUE(drive<D>(w, 1, Vec<D>::Zero(), test::spinZ<D>(omega)));
    runUntilBreak(w);
    ASSERT_EQ(w.state().bonds.breaks.size(), 1u);
    const BondBreak<D>& br = w.state().bonds.breaks[0];
    EXPECT_EQ(br.mode, BreakMode::kShear);
    const double expected = (bp.cohesion + pressure * std::tan(bp.frictionAngle)) * s.area;
    // Against the law's own τ̄_c = c̄ − σ·tan φ̄ with the measured σ, and against p.
    EXPECT_NEAR(br.shearForce, (bp.cohesion - sigma * std::tan(bp.frictionAngle)) * s.area,
                2e-3 * expected);
    EXPECT_NEAR(br.shearForce, expected, 0.01 * expected) << "p = " << pressure;
    EXPECT_LT(br.maxNormalStress, kStrength);
}

TEST(ParallelBond, ShearBreaksAtCohesionPlusPressureTanPhiTimesArea2D) {
    expectShearBreak<2>(2e6);
    expectShearBreak<2>(0.0);  // control: c̄·Ā, lower
}
TEST(ParallelBond, ShearBreaksAtCohesionPlusPressureTanPhiTimesArea3D) {
    expectShearBreak<3>(2e6);
    expectShearBreak<3>(0.0);
}

// V7 twist, 3D: the section by hand from physics.md §3 (λ = 1: R̄ = R; Ī = πR̄⁴/4, J̄ = 2Ī;
// k̄_s = Ē*/(L·κ̄*)), not from the engine's bondSection, so that J̄ = 2Ī is checked.
TEST(ParallelBond, TwistBreaksInShearAtCohesionTimesPolarOverRadius1p963Nm3D) {
    const BondParams bp = rootBond();  // c̄ = σ̄_c = 10 MPa, κ̄* = 2.5
    BondScene<3> scene = bondedPair<3>(bp);
    ASSERT_TRUE(scene.world) << scene.world.status().toString();
    World<3>& w = *scene.world;
    const double rbar = kRadius;                                       // R̄ [m]
    const double inertia = M_PI * std::pow(rbar, 4) / 4.0;             // Ī [m⁴]
    const double polar = 2.0 * inertia;                                // J̄ [m⁴]
    const double ks = kModulus / (2.0 * kRadius) / bp.stiffnessRatio;  // k̄_s [Pa/m]
    const double momentC = bp.cohesion * polar / rbar;                 // M_t,c [N·m]
    EXPECT_NEAR(momentC, 1.9635, 5e-4 * 1.9635);
    const double thetaC = bp.cohesion / (ks * rbar);  // θ_t,c [rad]
    EXPECT_NEAR(thetaC, 0.5, 1e-12);
    // θ_t,c in 1000 increments of relative twist Ω·Δt.
    const double omega = thetaC / 1000 / kDt;  // Ω [rad/s]
    ASSERT_TRUE(drive<3>(w, 0, Vec3::Zero(), Vec3(-0.5 * omega, 0.0, 0.0)));
    ASSERT_TRUE(drive<3>(w, 1, Vec3::Zero(), Vec3(0.5 * omega, 0.0, 0.0)));
    ASSERT_TRUE(w.run(500));
    // Elastic: M̄_t = −k̄_s·J̄·θ on ball 1 about the bond axis x, nothing else.
    const double theta = 500 * omega * kDt;
    const BondHistory<3>& h = w.state().bonds.history[0];
    EXPECT_NEAR(h.twistMoment, -ks * polar * theta, 1e-6 * momentC);
    const Vec3 torque = test::torqueOf(w, 1);
    EXPECT_NEAR(torque.x(), -ks * polar * theta, 1e-6 * momentC);
    EXPECT_NEAR(torque.y(), 0.0, 1e-9 * momentC);
    EXPECT_NEAR(torque.z(), 0.0, 1e-9 * momentC);
    EXPECT_NEAR(spinNorm(h.bendMoment), 0.0, 1e-9 * momentC);
    EXPECT_NEAR(h.normalForce, 0.0, 1e-9 * bp.cohesion * M_PI * rbar * rbar);
    EXPECT_NEAR(h.shearForce.norm(), 0.0, 1e-9 * bp.cohesion * M_PI * rbar * rbar);
    const int steps = runUntilBreak(w);
    ASSERT_EQ(w.state().bonds.breaks.size(), 1u);
    const BondBreak<3>& br = w.state().bonds.breaks[0];
    EXPECT_EQ(br.mode, BreakMode::kShear);
    EXPECT_GE(br.maxShearStress, bp.cohesion);
    EXPECT_LT(br.maxNormalStress, bp.tensileStrength);
    EXPECT_NEAR(std::fabs(w.state().bonds.history[0].twistMoment), momentC, 2e-3 * momentC);
    const double thetaAtBreak = (500 + steps) * omega * kDt;
    EXPECT_NEAR(thetaAtBreak, thetaC, 2e-3 * thetaC);
}

}  // namespace
}  // namespace rhizo
