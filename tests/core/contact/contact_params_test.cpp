// Contact parameters resolved into springs (physics.md §1), measured through the engine: the
// force of one contact in its first step between two prescribed bodies at rest (no dashpot), so
// F_n = k_n·δ and, with a tangential relative velocity v_t, F_s = k_s·v_t·Δt below the Coulomb
// limit and μ·k_n·δ above it.
//   - Stiffness from a modulus: k_n = A·E*/L, k_s = k_n/κ*, r = min(R1, R2), L = R1 + R2,
//     A = 2r·t (2D, t = 1 m) or πr² (3D); ball–wall r = L = R. As L = R1 + R2 this is the
//     series combination of the two balls' own springs E*·A/R_i (the wall: rigid).
//   - Recomputed from the current radii after World::setRadius (a growing root particle).
//   - Pairs of materials: the core combines no per-material properties itself. Each pair of
//     materials has its own entry in the material table (MaterialTable::pair; World::addMaterial
//     takes one ContactParams per existing material), which the caller fills — physics.md's
//     rule (series springs for per-ball explicit stiffness, μ = min(μ1, μ2)) is the caller's to
//     apply. Tested: a contact takes its own pair's entry, the same for (a, b) and (b, a), not
//     either material's own, and World::setContactParams changes both.

#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

constexpr double kModulus = 1e8;    // E* [Pa]
constexpr double kRatio = 2.5;      // κ* [-]
constexpr double kSmall = 1e-3;     // R1 [m]
constexpr double kLarge = 2e-3;     // R2 [m]
constexpr double kOverlap = 1e-5;   // δ [m]
constexpr double kTimeStep = 1e-5;  // [s] (prescribed bodies only: any Δt is stable)
constexpr double kDensity = 2500;   // [kg/m³]

ContactParams modulusContact(double friction = 0.5) {
    ContactParams c;
    c.effectiveModulus = kModulus;
    c.stiffnessRatio = kRatio;
    c.friction = friction;
    return c;
}

/// k_n = A·E*/L for radii r1, r2 [N/m] (2D: N/m per m); r2 = ∞ is a wall.
template <int D>
double expectedNormalStiffness(double r1, double r2) {
    const bool wall = std::isinf(r2);
    const double r = wall ? r1 : std::fmin(r1, r2);
    const double length = wall ? r1 : r1 + r2;
    const double area = D == 2 ? 2.0 * r * 1.0 : M_PI * r * r;
    return area * kModulus / length;
}

/// Normal and tangential magnitudes of a force along normal n [N].
template <int D>
std::pair<double, double> split(const Vec<D>& f, const Vec<D>& n) {
    const double fn = f.dot(n);
    return {std::fabs(fn), (f - fn * n).norm()};
}

/// Two prescribed balls of radii r1 (at the origin) and r2 on the x axis overlapping by δ,
/// materials ma and mb of `spec`; the second moves along y at `slip` [m/s].
template <int D>
WorldSpec<D> pairSpec(WorldSpec<D> spec, double r1, double r2, double slip, MaterialId ma = 0,
                      MaterialId mb = 0) {
    spec.settings.timeStep = kTimeStep;
    spec.settings.allowUnstableTimeStep = true;
    ParticleSpec<D> a, b;
    a.radius = r1;
    a.material = ma;
    a.motion = Motion::kPrescribed;
    b.radius = r2;
    b.material = mb;
    b.motion = Motion::kPrescribed;
    b.position = test::vec<D>(r1 + r2 - kOverlap, 0.0);
    b.velocity = test::vec<D>(0.0, slip);
    spec.particles = {a, b};
    return spec;
}

/// Overlap of the two balls now [m].
template <int D>
double overlapNow(const World<D>& w) {
    const auto& ps = w.state().particles;
    return ps.radius[0] + ps.radius[1] - (ps.position[1] - ps.position[0]).norm();
}

/// (F_n, F_s) of the pair in the next step [N], split along the normal of the geometry the
/// step's contact pass saw (the bodies move after it).
template <int D>
std::pair<double, double> pairForce(World<D>& w) {
    const auto& ps = w.state().particles;
    const Vec<D> n = (ps.position[w.indexOf(1)] - ps.position[w.indexOf(0)]).normalized();
    const Status s = w.step();
    EXPECT_TRUE(s) << s.toString();
    const auto& st = w.state();
    EXPECT_EQ(st.pairs.size(), 1u);
    if (st.pairs.size() != 1) return {NAN, NAN};
    return split<D>(st.pairs.forceOnJ[0], n);
}

template <int D>
void expectModulusSprings() {
    const double slip = 0.1;  // v_t [m/s]: k_s·v_t·Δt well below μ·k_n·δ
    auto world = World<D>::create(pairSpec<D>(
        test::oneMaterialSpec<D>(kDensity, modulusContact(), kTimeStep), kSmall, kLarge, slip));
    ASSERT_TRUE(world) << world.status().toString();
    const auto [fn, fs] = pairForce(*world);
    const double kn = expectedNormalStiffness<D>(kSmall, kLarge);
    EXPECT_NEAR(fn, kn * kOverlap, 1e-12 * kn * kOverlap);
    EXPECT_NEAR(fs, kn / kRatio * slip * kTimeStep, 1e-9 * kn / kRatio * slip * kTimeStep);
    // The series combination of the balls' own springs E*·A/R_i.
    const double area = D == 2 ? 2.0 * kSmall : M_PI * kSmall * kSmall;
    const double k1 = kModulus * area / kSmall, k2 = kModulus * area / kLarge;
    EXPECT_NEAR(fn / kOverlap, k1 * k2 / (k1 + k2), 1e-12 * kn);
}

TEST(ContactParams, ModulusGivesNormalStiffnessAreaTimesModulusOverLength2D) {
    expectModulusSprings<2>();
}
TEST(ContactParams, ModulusGivesNormalStiffnessAreaTimesModulusOverLength3D) {
    expectModulusSprings<3>();
}

template <int D>
void expectWallSpring() {
    test::BallOnFloor ball{kSmall, kDensity, kOverlap, 0.0, 0.0};
    WorldSpec<D> spec = test::oneBallOnFloor<D>(ball, modulusContact(), kTimeStep);
    spec.particles[0].motion = Motion::kPrescribed;
    spec.settings.allowUnstableTimeStep = true;
    auto world = World<D>::create(spec);
    ASSERT_TRUE(world) << world.status().toString();
    ASSERT_TRUE(world->step());
    const auto& wp = world->state().wallPairs;
    ASSERT_EQ(wp.size(), 1u);
    const double kn = expectedNormalStiffness<D>(kSmall, INFINITY);  // A·E*/R
    EXPECT_NEAR(std::fabs(wp.forceOnWall[0].y()), kn * kOverlap, 1e-12 * kn * kOverlap);
    EXPECT_NEAR(wp.normalStiffness[0], kn, 1e-12 * kn);
}

TEST(ContactParams, BallOnWallStiffnessIsAreaTimesModulusOverRadius2D) { expectWallSpring<2>(); }
TEST(ContactParams, BallOnWallStiffnessIsAreaTimesModulusOverRadius3D) { expectWallSpring<3>(); }

/// After World::setRadius the springs follow the current radii: the smaller ball grows from
/// 1 mm to 1.2 mm, so both r = min(R1, R2) and L = R1 + R2 change (and the overlap grows with it).
template <int D>
void expectStiffnessFollowsRadius() {
    auto world = World<D>::create(pairSpec<D>(
        test::oneMaterialSpec<D>(kDensity, modulusContact(), kTimeStep), kSmall, kLarge, 0.0));
    ASSERT_TRUE(world) << world.status().toString();
    const double before = pairForce(*world).first;
    EXPECT_NEAR(before, expectedNormalStiffness<D>(kSmall, kLarge) * kOverlap, 1e-9 * before);
    const double grown = 1.2e-3;  // [m]
    ASSERT_TRUE(world->setRadius(0, grown));
    const double after = pairForce(*world).first;
    const double overlap = kOverlap + (grown - kSmall);
    const double kn = expectedNormalStiffness<D>(grown, kLarge);
    EXPECT_NEAR(after, kn * overlap, 1e-9 * kn * overlap);
    // Not the stiffness at the old radii.
    EXPECT_GT(std::fabs(after / overlap - expectedNormalStiffness<D>(kSmall, kLarge)), 1e-3 * kn);
}

TEST(ContactParams, StiffnessIsRecomputedAfterSetRadius2D) { expectStiffnessFollowsRadius<2>(); }
TEST(ContactParams, StiffnessIsRecomputedAfterSetRadius3D) { expectStiffnessFollowsRadius<3>(); }

/// Materials 0 and 1 with their own friction (0.8, 0.6) and the pair entry μ₀₁ = min = 0.6
/// filled by the caller, explicit springs k1 = 1e8 and k2 = 3e8 N/m and the pair's series
/// spring k1·k2/(k1 + k2) = 7.5e7 N/m. The contact slides in its first step (v_t·Δt·k_s =
/// 3000 N ≫ μ·k_n·δ = 450 N): F_s = μ₀₁·k_n·δ.
template <int D>
void expectPairEntry(MaterialId ma, MaterialId mb) {
    const double k1 = 1e8, k2 = 3e8, series = k1 * k2 / (k1 + k2);  // [N/m]
    const ContactParams own0 = test::springContact(k1, k1 / kRatio, 0.8);
    const ContactParams own1 = test::springContact(k2, k2 / kRatio, 0.6);
    const ContactParams pair = test::springContact(series, series / kRatio, 0.6);
    WorldSpec<D> spec;
    spec.materials.density = {kDensity, kDensity};
    spec.materials.contact = {own0, pair, pair, own1};
    const double slip = 10.0;  // [m/s]: 0.1 mm per step
    auto world = World<D>::create(pairSpec<D>(spec, kSmall, kLarge, slip, ma, mb));
    ASSERT_TRUE(world) << world.status().toString();
    const auto [fn, fs] = pairForce(*world);
    EXPECT_NEAR(fn, series * kOverlap, 1e-12 * series * kOverlap);
    EXPECT_NEAR(fs, 0.6 * series * kOverlap, 1e-12 * series * kOverlap);
    // setContactParams replaces (a, b) and (b, a): friction 0.3 from the next step, which
    // clips the stored shear force (the second ball now at rest where the slip left it).
    ContactParams lowered = pair;
    lowered.friction = 0.3;
    ASSERT_TRUE(world->setContactParams(1, 0, lowered));
    EXPECT_EQ(world->state().materials.pair(0, 1).friction, 0.3);
    EXPECT_EQ(world->state().materials.pair(1, 0).friction, 0.3);
    ASSERT_TRUE(world->setMotion(1, Motion::kPrescribed, Vec<D>::Zero(), zeroSpin<D>()));
    const double overlap = overlapNow(*world);
    const auto [fnLowered, fsLowered] = pairForce(*world);
    EXPECT_NEAR(fnLowered, series * overlap, 1e-9 * series * kOverlap);
    EXPECT_NEAR(fsLowered, 0.3 * series * overlap, 1e-9 * series * kOverlap);
}

TEST(ContactParams, PairOfMaterialsUsesItsOwnEntryEitherWayRound2D) {
    expectPairEntry<2>(0, 1);
    expectPairEntry<2>(1, 0);
}
TEST(ContactParams, PairOfMaterialsUsesItsOwnEntryEitherWayRound3D) {
    expectPairEntry<3>(0, 1);
    expectPairEntry<3>(1, 0);
}

/// World::addMaterial: the new material meets material k through withEach[k] and itself
/// through withEach.back(); the existing pairs keep theirs.
TEST(ContactParams, AddMaterialFillsTheNewRowAndColumnFromWithEach) {
    WorldSpec<2> spec =
        test::oneMaterialSpec<2>(kDensity, test::springContact(1e5, 4e4, 0.5), kTimeStep);
    auto world = World<2>::create(spec);
    ASSERT_TRUE(world) << world.status().toString();
    const auto id = world->addMaterial(
        1000, {test::springContact(2e5, 8e4, 0.4), test::springContact(3e5, 1.2e5, 0.3)});
    ASSERT_TRUE(id) << id.status().toString();
    const MaterialTable& m = world->state().materials;
    ASSERT_EQ(m.count(), 2u);
    EXPECT_EQ(m.pair(0, 0).friction, 0.5);
    EXPECT_EQ(m.pair(0, *id).friction, 0.4);
    EXPECT_EQ(m.pair(*id, 0).friction, 0.4);
    EXPECT_EQ(m.pair(*id, *id).friction, 0.3);
    EXPECT_EQ(m.pair(*id, 0).normalStiffness, 2e5);
    EXPECT_EQ(m.density[*id], 1000);
    EXPECT_FALSE(world->addMaterial(1000, {test::springContact(2e5, 8e4, 0.4)}))
        << "one entry short";
}

}  // namespace
}  // namespace rhizo
