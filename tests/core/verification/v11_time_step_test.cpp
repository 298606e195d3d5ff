// physics.md §8 V11: time-step sweep on small clusters against the exact stability limit.
//
// For each cluster the linearised equations of motion M·ẍ = −K·x are built by hand, with every
// degree of freedom (translations and rotations of the free bodies): per spring of stiffness k
// and unit "direction" b in DOF space (the relative displacement it measures), K += k·b·bᵀ:
//   normal spring          b = (−n̂ on i, +n̂ on j)
//   shear spring, tangent t̂ b = (−t̂, −a_i·(n̂×t̂) on i; +t̂, −a_j·(n̂×t̂) on j)   (2D: n̂×t̂ → 1)
//                          — the translation–rotation coupling through the levers a = R − δ/2
//   rolling / bending      b = (−t̂ on i's rotation, +t̂ on j's)            (2D: −1, +1)
//   bond twist (3D)        b = (−n̂ on i's rotation, +n̂ on j's)
// with k_r = k_s·R̄², and for bonds k̄_nĀ, k̄_sĀ, k̄_nĪ, k̄_sJ̄ (physics.md §2–3). A wall is a fixed
// partner (its entries dropped). The central-difference scheme is stable iff Δt < 2/ω_max,
// ω_max² = the largest eigenvalue of M^(−1/2)·K·M^(−1/2) (Eigen, self-adjoint solver).
//
// Clusters (2D and 3D): two bodies in contact pressed between two walls (pre-overlap 1e-4·R on
// all three contacts, no gravity); a body resting on a wall under gravity (at its static
// overlap); a bonded triangle of three touching bodies. Pre-loads are ≤ 1e-4 of the stiffness
// scale, so the geometric stiffness they add shifts ω_max by ~1e-4, far inside the ±10%
// margins of f = 0.9 and 1.1. Every DOF gets a small initial velocity so the top mode is
// excited. At f = 0.5, 0.9 (allowUnstableTimeStep) the run stays bounded; at f = 1.1, 2 it
// grows exponentially and World::run returns kUnstable from the watchdog. Finally the engine's
// estimate × safetyFactor must lie in [0.3, 1] × 2/ω_max: conservative, and not uselessly so.
// The bonded triplet's springs are built by hand from Ē*, κ̄*, R (not the engine's bondSection).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>
#include <vector>

#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

constexpr double kRadius = 5e-3;   // [m]
constexpr double kDensity = 2500;  // [kg/m³]
constexpr double kNormalK = 1e5;   // contact k_n [N/m]
constexpr double kShearK = 4e4;    // contact k_s [N/m]
// The linearisation holds while no spring reaches its Coulomb or rolling limit. With μ = 0.5
// under these light normal forces an unstable shear/rotation mode grows only until the contact
// slips, and slip dissipates the growth (observed: bounded at f = 1.1 in 3D). To test the
// linear stability limit the limits are put out of reach: the springs stay elastic.
constexpr double kMu = 1e3;   // Coulomb friction [-]
constexpr double kMuR = 1e3;  // rolling friction [-] (rolling springs present, elastic)
constexpr int kStableSteps = 4000;
// The estimate × safety factor must reach at least this fraction of the exact limit [-].
constexpr double kLowerBound = 0.3;

template <int D>
constexpr int kDofs = D + kRotDofs<D>;  // per free body

/// The linearised cluster: stiffness K and diagonal mass M over the free bodies' DOFs.
template <int D>
struct Linearised {
    Eigen::MatrixXd k;
    Eigen::VectorXd m;

    explicit Linearised(int bodies)
        : k(Eigen::MatrixXd::Zero(bodies * kDofs<D>, bodies * kDofs<D>)),
          m(Eigen::VectorXd::Zero(bodies * kDofs<D>)) {}

    void setBody(int b, double mass, double inertia) {
        for (int d = 0; d < kDofs<D>; ++d) m[b * kDofs<D> + d] = d < D ? mass : inertia;
    }
    /// One spring: K += k·b·bᵀ with b assembled from per-body (translation, rotation) parts.
    struct Part {
        int body;
        Vec<D> trans;
        Vec3 rot;  ///< 2D uses rot.z()
    };
    void spring(double stiffness, const std::vector<Part>& parts) {
        Eigen::VectorXd b = Eigen::VectorXd::Zero(m.size());
        for (const Part& p : parts) {
            for (int d = 0; d < D; ++d) b[p.body * kDofs<D> + d] += p.trans[d];
            if constexpr (D == 2) {
                b[p.body * kDofs<D> + 2] += p.rot.z();
            } else {
                for (int d = 0; d < 3; ++d) b[p.body * kDofs<D> + 3 + d] += p.rot[d];
            }
        }
        k += stiffness * b * b.transpose();
    }
    /// Exact 2/ω_max [s].
    double criticalStep() const {
        const Eigen::VectorXd s = m.cwiseSqrt().cwiseInverse();
        const Eigen::MatrixXd a = s.asDiagonal() * k * s.asDiagonal();
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a, Eigen::EigenvaluesOnly);
        return 2.0 / std::sqrt(eig.eigenvalues().maxCoeff());
    }
};

/// Tangent directions of a contact with normal n: perp(n) in 2D, two orthonormal ones in 3D.
template <int D>
std::vector<Vec<D>> tangents(const Vec<D>& n) {
    if constexpr (D == 2) {
        return {tangentOf(n)};
    } else {
        const Vec3 t1 = n.unitOrthogonal();
        return {t1, n.cross(t1)};
    }
}

template <int D>
Vec3 asVec3(const Vec<D>& v) {
    if constexpr (D == 2) {
        return Vec3(v.x(), v.y(), 0.0);
    } else {
        return v;
    }
}

/// n̂ × t̂ as a rotation direction (2D: +z).
template <int D>
Vec3 nCrossT(const Vec<D>& n, const Vec<D>& t) {
    return asVec3<D>(n).cross(asVec3<D>(t));
}

struct PairSprings {
    double kn, ks, kr, kb, kt;  ///< normal, shear, rolling (contacts), bending, twist (bonds)
};

/// Adds the springs of a pair (j < 0: a wall) with normal n from i to j and levers ai, aj.
template <int D>
void addPair(Linearised<D>& lin, int i, int j, const Vec<D>& n, double ai, double aj,
             const PairSprings& s) {
    using Part = typename Linearised<D>::Part;
    const Vec3 zero = Vec3::Zero();
    auto parts = [&](const Vec<D>& ti, Vec3 ri, const Vec<D>& tj, Vec3 rj) {
        std::vector<Part> p{{i, ti, ri}};
        if (j >= 0) p.push_back({j, tj, rj});
        return p;
    };
    lin.spring(s.kn, parts(-n, zero, n, zero));
    for (const Vec<D>& t : tangents<D>(n)) {
        const Vec3 nt = nCrossT<D>(n, t);
        lin.spring(s.ks, parts(-t, -ai * nt, t, -aj * nt));
        // Rolling/bending: relative rotation about the in-plane axes (2D: the z axis).
        const Vec3 axis = D == 2 ? Vec3(0, 0, 1) : nt;
        lin.spring(s.kr + s.kb, parts(Vec<D>::Zero(), -axis, Vec<D>::Zero(), axis));
        if (D == 2) break;
    }
    if (D == 3 && s.kt > 0.0) {
        lin.spring(s.kt, parts(Vec<D>::Zero(), -asVec3<D>(n), Vec<D>::Zero(), asVec3<D>(n)));
    }
}

template <int D>
struct Cluster {
    std::string name;
    WorldSpec<D> spec;
    Linearised<D> lin;
    double amplitude;  ///< initial perturbation displacement scale [m]
};

template <int D>
ContactParams clusterContact() {
    ContactParams c = test::springContact(kNormalK, kShearK, kMu);
    c.rollingFriction = kMuR;
    return c;
}

template <int D>
void setLinearBodies(Cluster<D>& c) {
    for (std::size_t b = 0; b < c.spec.particles.size(); ++b) {
        const double m = test::bodyMass<D>(kDensity, kRadius);
        c.lin.setBody(static_cast<int>(b), m, kInertiaFactor<D> * m * kRadius * kRadius);
    }
}

/// Two bodies touching on x with pre-overlap δ₀, each pressed by a wall on its outer side.
template <int D>
Cluster<D> twoBodiesBetweenWalls() {
    const double d0 = 1e-4 * kRadius;  // δ₀ [m]
    Cluster<D> c{"two bodies between walls",
                 test::twoBallsOnX<D>(kRadius, kDensity, clusterContact<D>(), 1e-6, -d0),
                 Linearised<D>(2), 1e-3 * d0};
    WallSpec<D> left, right;
    left.point = test::vec<D>(-(kRadius - d0), 0.0);
    left.normal = test::vec<D>(1.0, 0.0);
    right.point = test::vec<D>(3 * kRadius - 2 * d0, 0.0);
    right.normal = test::vec<D>(-1.0, 0.0);
    c.spec.walls = {left, right};
    setLinearBodies(c);
    const double arm = kRadius - 0.5 * d0;
    const Vec<D> x = test::vec<D>(1.0, 0.0);
    const double rbar = 0.5 * kRadius;
    addPair<D>(c.lin, 0, 1, x, arm, arm, {kNormalK, kShearK, kShearK * rbar * rbar, 0, 0});
    // Wall contacts: n̂ from the particle to the wall, R̄ = R.
    const PairSprings wall{kNormalK, kShearK, kShearK * kRadius * kRadius, 0, 0};
    addPair<D>(c.lin, 0, -1, -x, arm, 0.0, wall);
    addPair<D>(c.lin, 1, -1, x, arm, 0.0, wall);
    return c;
}

/// One body resting on the floor under gravity at its static overlap mg/k_n.
template <int D>
Cluster<D> bodyOnWall() {
    const double m = test::bodyMass<D>(kDensity, kRadius);
    const double d0 = m * test::kGravity / kNormalK;
    Cluster<D> c{
        "body on a wall",
        test::oneBallOnFloor<D>({kRadius, kDensity, d0, 0.0, 0.0}, clusterContact<D>(), 1e-6),
        Linearised<D>(1), 1e-3 * d0};
    c.spec.settings.gravity = test::vec<D>(0.0, -test::kGravity);
    setLinearBodies(c);
    addPair<D>(c.lin, 0, -1, test::vec<D>(0.0, -1.0), kRadius - 0.5 * d0, 0.0,
               {kNormalK, kShearK, kShearK * kRadius * kRadius, 0, 0});
    return c;
}

/// The springs of a bond between two bodies of radius kRadius, by hand from Ē*, κ̄*, R
/// (physics.md §3), not from the engine's bondSection: λ = 1 so R̄ = R, L = 2R, k̄_n = Ē*/L,
/// k̄_s = k̄_n/κ̄*; 2D Ā = 2R̄, Ī = (2/3)R̄³; 3D Ā = πR̄², Ī = πR̄⁴/4, J̄ = 2Ī.
template <int D>
PairSprings bondSprings(const BondParams& bp) {
    const double rbar = bp.radiusMultiplier * kRadius;             // R̄ [m]
    const double knBar = bp.modulus / (2.0 * kRadius);             // k̄_n [Pa/m]
    const double ksBar = knBar / bp.stiffnessRatio;                // k̄_s [Pa/m]
    const double area = D == 2 ? 2.0 * rbar : M_PI * rbar * rbar;  // Ā [m²] (2D: m²/m)
    const double inertia =
        D == 2 ? 2.0 / 3.0 * rbar * rbar * rbar : M_PI * std::pow(rbar, 4) / 4.0;  // Ī [m⁴]
    const double polar = D == 2 ? 0.0 : 2.0 * inertia;                             // J̄ [m⁴]
    return {knBar * area, ksBar * area, 0.0, knBar * inertia, ksBar * polar};
}

/// Bodies at `pos`, bonded pairwise as `bonds` lists them (Ē* = 100 MPa, κ̄* = 2.5,
/// unbreakable so the oscillation persists), no gravity. The shear springs' levers are the
/// bond law's, R − δ/2 (δ < 0 for a gap: longer than R).
template <int D>
Cluster<D> bondedBodies(const char* name, const std::vector<Vec<D>>& pos,
                        const std::vector<std::pair<int, int>>& bonds) {
    Cluster<D> c{name, test::oneMaterialSpec<D>(kDensity, clusterContact<D>(), 1e-6),
                 Linearised<D>(static_cast<int>(pos.size())), 1e-6 * kRadius};
    BondParams bp;
    bp.tensileStrength = 1e20;
    bp.cohesion = 1e20;
    c.spec.materials.bond = {bp};
    for (const Vec<D>& x : pos) {
        ParticleSpec<D> p;
        p.radius = kRadius;
        p.position = x;
        c.spec.particles.push_back(p);
    }
    for (auto [i, j] : bonds) c.spec.bonds.push_back(BondSpec{i, j, 0});
    setLinearBodies(c);
    for (auto [i, j] : bonds) {
        const Vec<D> d = pos[j] - pos[i];
        const double lever = kRadius - 0.5 * (2.0 * kRadius - d.norm());  // R − δ/2 [m]
        addPair<D>(c.lin, i, j, d.normalized(), lever, lever, bondSprings<D>(bp));
    }
    return c;
}

/// Three touching bodies in an equilateral triangle, bonded pairwise.
template <int D>
Cluster<D> bondedTriangle() {
    const double l = 2 * kRadius;
    return bondedBodies<D>(
        "bonded triangle",
        {test::vec<D>(0, 0), test::vec<D>(l, 0), test::vec<D>(0.5 * l, std::sqrt(3.0) / 2 * l)},
        {{0, 1}, {1, 2}, {0, 2}});
}

/// Two bodies bonded across a gap of `gap` radii: the shear spring's levers are R(1 + gap/2).
template <int D>
Cluster<D> bondedPairAcrossAGap(double gap) {
    return bondedBodies<D>("bonded pair across a gap",
                           {test::vec<D>(0, 0), test::vec<D>((2.0 + gap) * kRadius, 0)}, {{0, 1}});
}

/// Small deterministic velocities on every DOF, scaled so displacements stay ~`amplitude`.
template <int D>
void perturb(WorldSpec<D>& spec, double amplitude, double omega) {
    int k = 0;
    auto next = [&k]() { return std::sin(1.7 * ++k + 0.3); };  // fixed pseudo-random in [−1, 1]
    for (auto& p : spec.particles) {
        for (int d = 0; d < D; ++d) p.velocity[d] = amplitude * omega * next();
        if constexpr (D == 2) {
            p.spin = amplitude * omega / kRadius * next();
        } else {
            for (int d = 0; d < 3; ++d) p.spin[d] = amplitude * omega / kRadius * next();
        }
    }
}

template <int D>
void expectStabilityLimit(Cluster<D> c) {
    const double exact = c.lin.criticalStep();  // 2/ω_max [s]
    perturb(c.spec, c.amplitude, 2.0 / exact);
    for (double f : {0.5, 0.9, 1.1, 2.0}) {
        WorldSpec<D> spec = c.spec;
        spec.settings.timeStep = f * exact;
        spec.settings.allowUnstableTimeStep = true;
        // The watchdog primes its energy reference at its first check. With the default
        // checkEvery = 100 a blow-up that saturates within 100 steps (bonds bursting, bodies
        // flying apart) becomes the reference itself and goes unreported; checking every step
        // primes it at step 1, before the growth.
        spec.settings.watchdog.checkEvery = 1;
        auto world = World<D>::create(spec);
        ASSERT_TRUE(world) << c.name << ": " << world.status().toString();
        const double e0 = world->energy().kinetic;
        const Status s = world->run(kStableSteps);
        if (f < 1.0) {
            EXPECT_TRUE(s) << c.name << ", f = " << f << ": " << s.toString();
            // Bounded: the kinetic energy stays of the order of the initial one.
            EXPECT_LT(world->energy().kinetic, 10.0 * e0) << c.name << ", f = " << f;
        } else {
            EXPECT_EQ(s.code(), StatusCode::kUnstable) << c.name << ", f = " << f;
        }
    }
    // The engine's estimate, with its safety factor, is conservative — and not so conservative
    // that it is useless: an estimate 100× too small would pass the first bound alone.
    auto world = World<D>::create(c.spec);
    ASSERT_TRUE(world) << world.status().toString();
    const double estimate = world->criticalStep().timeStep;
    EXPECT_LE(estimate * c.spec.settings.safetyFactor, exact) << c.name;
    EXPECT_GE(estimate * c.spec.settings.safetyFactor, kLowerBound * exact) << c.name;
    ::testing::Test::RecordProperty(
        "estimate_times_safety_over_exact",
        ::testing::PrintToString(estimate * c.spec.settings.safetyFactor / exact));
}

TEST(TimeStepSweep, TwoBodiesInContactStableBelowExactLimitUnstableAbove2D) {
    expectStabilityLimit<2>(twoBodiesBetweenWalls<2>());
}
TEST(TimeStepSweep, TwoBodiesInContactStableBelowExactLimitUnstableAbove3D) {
    expectStabilityLimit<3>(twoBodiesBetweenWalls<3>());
}
TEST(TimeStepSweep, BodyOnWallStableBelowExactLimitUnstableAbove2D) {
    expectStabilityLimit<2>(bodyOnWall<2>());
}
TEST(TimeStepSweep, BodyOnWallStableBelowExactLimitUnstableAbove3D) {
    expectStabilityLimit<3>(bodyOnWall<3>());
}
TEST(TimeStepSweep, BondedTripletStableBelowExactLimitUnstableAbove2D) {
    expectStabilityLimit<2>(bondedTriangle<2>());
}
TEST(TimeStepSweep, BondedTripletStableBelowExactLimitUnstableAbove3D) {
    expectStabilityLimit<3>(bondedTriangle<3>());
}
// A bond across a gap has levers longer than the radii (R − δ/2 with δ < 0): an estimate that
// took R for them was not conservative: 1.10x the exact limit across 3 radii (found by the
// stability map, tests/bench/README.md).
TEST(TimeStepSweep, BondAcrossAGapStableBelowExactLimitUnstableAbove2D) {
    expectStabilityLimit<2>(bondedPairAcrossAGap<2>(3.0));
}
TEST(TimeStepSweep, BondAcrossAGapStableBelowExactLimitUnstableAbove3D) {
    expectStabilityLimit<3>(bondedPairAcrossAGap<3>(3.0));
}

}  // namespace
}  // namespace rhizo
