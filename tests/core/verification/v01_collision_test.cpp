// physics.md §8 V1: head-on collision of two equal bodies with a linear spring–dashpot.
//
// Set-up (2D disks of unit thickness and 3D spheres): R = 1 mm, ρ = 2500 kg/m³, explicit
// k_n = 1e5 N/m (2D: per metre), k_s = k_n/2.5, closing speed 0.1 m/s along x, no gravity.
// The normal dashpot is c_n = 2β√(m_c k_n) with m_c = m/2, ω₀ = √(k_n/m_c).
// Δt = (π/ω₀)/2000: the contact is resolved in 2000 steps, so the discretisation error of the
// rebound velocity is ≲ 3e-4 and the tolerances below are set above it.

#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

using test::pairOverlap;
using test::velocityOf;

constexpr double kRadius = 1e-3;    // [m]
constexpr double kDensity = 2500;   // [kg/m³]
constexpr double kNormalK = 1e5;    // k_n [N/m]
constexpr double kApproach = 0.05;  // speed of each body towards the other [m/s]
constexpr int kStepsPerContact = 2000;

struct CollisionResult {
    double restitution;   ///< e = relative separation speed / relative approach speed [-]
    double contactTime;   ///< time with overlap > 0 [s]
    double energyBefore;  ///< kinetic energy before the contact [J]
    double energyAfter;   ///< kinetic energy after it [J]
};

template <int D>
double naturalFrequency() {
    const double reducedMass = 0.5 * test::bodyMass<D>(kDensity, kRadius);  // m_c [kg]
    return std::sqrt(kNormalK / reducedMass);                               // ω₀ [rad/s]
}

/// Runs one head-on collision at damping ratio β; `stepsPerContact` sets Δt = (π/ω₀)/steps.
template <int D>
CollisionResult collide(double beta, bool noTension, int stepsPerContact = kStepsPerContact) {
    ContactParams c = test::springContact(kNormalK, kNormalK / 2.5, 0.5);
    c.normalDampingRatio = beta;
    c.noTension = noTension;
    const double dt = M_PI / naturalFrequency<D>() / stepsPerContact;  // [s]
    WorldSpec<D> spec = test::twoBallsOnX<D>(kRadius, kDensity, c, dt, 0.0);
    spec.settings.contactModel = ContactModel::kLinear;
    spec.particles[0].velocity = test::vec<D>(kApproach, 0.0);
    spec.particles[1].velocity = test::vec<D>(-kApproach, 0.0);
    auto world = World<D>::create(spec);
    EXPECT_TRUE(world) << world.status().toString();
    CollisionResult out{0.0, 0.0, world->energy().kinetic, 0.0};
    bool touched = false;
    std::int64_t inContact = 0;
    for (int k = 0; k < 10 * stepsPerContact; ++k) {
        const Status s = world->step();
        EXPECT_TRUE(s) << s.toString();
        if (pairOverlap(*world) > 0.0) {
            touched = true;
            ++inContact;
        } else if (touched) {
            break;
        }
    }
    EXPECT_TRUE(touched);
    const double separation = velocityOf(*world, 1).x() - velocityOf(*world, 0).x();
    out.restitution = separation / (2.0 * kApproach);
    out.contactTime = static_cast<double>(inContact) * dt;
    out.energyAfter = world->energy().kinetic;
    return out;
}

template <int D>
void expectTensionCapableRestitution() {
    // e = exp(−πβ/√(1−β²)): β 0.1 → 0.7292, 0.2 → 0.5266, 0.3 → 0.3723 (physics.md V1).
    // Tolerance 1e-3: above the O(Δt) end-of-contact error (≈ 2e-4 at 2000 steps/contact).
    const double betas[] = {0.1, 0.2, 0.3};
    const double expected[] = {0.7292, 0.5266, 0.3723};
    for (int k = 0; k < 3; ++k) {
        const double beta = betas[k];
        EXPECT_NEAR(std::exp(-M_PI * beta / std::sqrt(1.0 - beta * beta)), expected[k], 5e-5);
        const CollisionResult r = collide<D>(beta, /*noTension=*/false);
        EXPECT_NEAR(r.restitution, expected[k], 1e-3) << "beta = " << beta;
    }
}

TEST(HeadOnCollision, RestitutionMatchesExpMinusPiBetaOverSqrtOneMinusBetaSquared2D) {
    expectTensionCapableRestitution<2>();
}
TEST(HeadOnCollision, RestitutionMatchesExpMinusPiBetaOverSqrtOneMinusBetaSquared3D) {
    expectTensionCapableRestitution<3>();
}

template <int D>
void expectClippedRestitution() {
    // Total normal force clipped at ≥ 0: e = 0.744, 0.572, 0.451 for β = 0.1, 0.2, 0.3
    // (physics.md V1; quoted to 3 digits, an independent fine-step integration gives 0.7441,
    // 0.5717, 0.4510). Tolerance 2e-3: the quoted rounding plus the O(Δt) error.
    const double betas[] = {0.1, 0.2, 0.3};
    const double expected[] = {0.744, 0.572, 0.451};
    for (int k = 0; k < 3; ++k) {
        const CollisionResult r = collide<D>(betas[k], /*noTension=*/true);
        EXPECT_NEAR(r.restitution, expected[k], 2e-3) << "beta = " << betas[k];
    }
}

TEST(HeadOnCollision, ClippedDashpotRestitutionMatchesTable2D) { expectClippedRestitution<2>(); }
TEST(HeadOnCollision, ClippedDashpotRestitutionMatchesTable3D) { expectClippedRestitution<3>(); }

template <int D>
void expectContactTime() {
    // t_c = π/(ω₀√(1−β²)) for the tension-capable dashpot (contact ends at zero overlap).
    // Counting steps with overlap > 0 is exact to ±1 step = 1/2000 of t_c; tolerance 0.3%.
    for (double beta : {0.0, 0.1, 0.3}) {
        const CollisionResult r = collide<D>(beta, /*noTension=*/false);
        const double expected = M_PI / (naturalFrequency<D>() * std::sqrt(1.0 - beta * beta));
        EXPECT_NEAR(r.contactTime, expected, 3e-3 * expected) << "beta = " << beta;
    }
}

TEST(HeadOnCollision, ContactTimeIsPiOverOmegaZeroSqrtOneMinusBetaSquared2D) {
    expectContactTime<2>();
}
TEST(HeadOnCollision, ContactTimeIsPiOverOmegaZeroSqrtOneMinusBetaSquared3D) {
    expectContactTime<3>();
}

template <int D>
void expectUndampedEnergyConservedToSecondOrder() {
    // β = 0: kinetic energy after the contact equals that before it up to O(Δt²) — halving Δt
    // cuts the error by at least 4 (we require > 3, allowing for the non-smooth contact onset;
    // ≈ 8 is observed), and at 2000 steps per contact it is below 1e-5 relative.
    const CollisionResult coarse = collide<D>(0.0, false, 500);
    const CollisionResult fine = collide<D>(0.0, false, 1000);
    const CollisionResult finest = collide<D>(0.0, false, 2000);
    const double errCoarse = std::fabs(coarse.energyAfter / coarse.energyBefore - 1.0);
    const double errFine = std::fabs(fine.energyAfter / fine.energyBefore - 1.0);
    const double errFinest = std::fabs(finest.energyAfter / finest.energyBefore - 1.0);
    EXPECT_LT(errFinest, 1e-5);
    EXPECT_GT(errCoarse / errFine, 3.0) << errCoarse << " " << errFine;
    EXPECT_GT(errFine / errFinest, 3.0) << errFine << " " << errFinest;
}

TEST(HeadOnCollision, UndampedContactConservesEnergyToSecondOrderInTimeStep2D) {
    expectUndampedEnergyConservedToSecondOrder<2>();
}
TEST(HeadOnCollision, UndampedContactConservesEnergyToSecondOrderInTimeStep3D) {
    expectUndampedEnergyConservedToSecondOrder<3>();
}

}  // namespace
}  // namespace rhizo
