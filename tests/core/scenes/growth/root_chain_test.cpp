// The grown root's own numbers (issue 16, point 4), against closed forms: a chain of
// overlapping nodes (s = 0.6 d) weighs what the root it stands for weighs (the capsule of its
// section along the chain, root_growth.hpp "Mass"), pulls with the root's E·A/L and bends with
// the cantilever's P·L³/(3EI) (root_spec.hpp, RootMaterial: the bonds' Ē* = E·d/s).
//
// Measured: the hanging chain's clamp force 6.6565 N/m against 6.6565 (2D, 11 nodes; the
// nodes' disks would weigh 1.27 × that), 0.051365 N in 3D (spheres: 1.10 ×); the pull's
// stiffness E·A/L to 1e-9 (the bonds are springs in series); the cantilever 1.0037 × P·L³/(3EI)
// in 2D, 1.0026 × in 3D, which is the discrete chain's closed form: the bonds' shear springs
// add 3κ̄*·I/(A·L²) = +0.43 % (2D), the n = 20 hinges −1/(4n²) = −0.06 %. With the bare Ē* (before
// Ē* = E·d/s) both would be 1/0.6 = 1.67 × too soft. The expansion work is 0.99 × the
// mechanical energy it leaves (2D; 3D 0.99 ×): the left sum of ∫F_n dr over increments of
// Δr = 0.5 µm into a 50 µm overlap.
//
// The roots grow in an empty box (no soil; no gravity but for the hanging chain, which grows
// hanging), quickly expanding, from an anchored base: the prescribed base node is the clamp.
// The loads come after the growth, with local damping, until the chain is at rest.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/scenes/growth/root_geometry.hpp"
#include "core/scenes/growth/root_growth.hpp"

namespace rhizo {
namespace {

constexpr double kDiameter = 0.01;   // d [m]
constexpr double kSegment = 0.006;   // s = 0.6 d [m]
constexpr double kDensity = 1000.0;  // ρ of the root [kg/m³]
constexpr double kModulus = 100e6;   // E of the root [Pa]
constexpr double kGravity = 9.81;    // [m/s²]

/// An empty box 0.2 m wide, 0.3 m tall (3D: 0.2 m deep), soil material 0, gravity `g` [m/s²]
/// along −e_{D−1}.
template <int D>
WorldSpec<D> emptyBox(double g = 0.0) {
    WorldSpec<D> spec;
    spec.settings.timeStep = 1e-5;
    spec.settings.gravity = -g * Vec<D>::Unit(D - 1);
    spec.materials.density = {1800.0};
    ContactParams soil;
    soil.effectiveModulus = 50e6;
    soil.stiffnessRatio = 2.0;
    soil.friction = 0.5;
    soil.rollingFriction = 0.1;
    soil.normalDampingRatio = 0.2;
    spec.materials.contact = {soil};
    Vec<D> hi = Vec<D>::Constant(0.2);
    hi[D - 1] = 0.3;
    spec.walls = boxWalls<D>(Vec<D>::Zero(), hi, 0);
    return spec;
}

/// A root of `length` [m] from `seed` along `direction`, grown straight (no gravitropism) in
/// emptyBox(gravity).
template <int D>
struct GrownRoot {
    World<D> world;
    RootTrajectory<D> root;
};

template <int D>
Result<GrownRoot<D>> growStraight(const Vec<D>& seed, const Vec<D>& direction, double length,
                                  double gravity = 0.0) {
    auto world = World<D>::create(emptyBox<D>(gravity), 1);
    if (!world) return world.status();
    RootSpec<D> r;
    r.seed = seed;
    r.direction = direction;
    r.diameter = kDiameter;
    r.segmentLength = kSegment;
    r.totalLength = length;
    r.material.density = kDensity;
    r.material.bond.modulus = kModulus;
    r.rule.gravitropism = 0.0;
    r.expansion.relaxSteps = 5;
    r.expansion.increment = 0.25;
    r.expansion.maxStrainPerStep = 0.02;
    r.elongationRate = 0.5;  // [m/s]; nothing to push aside
    GrowthSpec<D> g;
    g.roots = {r};
    auto grower = GrowthRun<D>::start(*world, g);
    if (!grower) return grower.status();
    if (Status s = grower->growAll(*world); !s) return s;
    RHIZO_RETURN_IF_ERROR(world->setLocalDamping(0.7));
    RootTrajectory<D> t = grower->trajectories(*world)[0];
    return GrownRoot<D>{std::move(*world), std::move(t)};
}

/// Runs in chunks until `measure()` changes by less than 1e-5 of itself over one (at most
/// `limit` steps); returns the last value.
template <int D, class Measure>
Result<double> runUntilSteady(World<D>& world, const Measure& measure, std::int64_t limit) {
    double last = measure();
    for (std::int64_t done = 0; done < limit; done += 2000) {
        RHIZO_RETURN_IF_ERROR(world.run(2000));
        const double now = measure();
        if (std::fabs(now - last) < 1e-5 * std::fabs(now)) return now;
        last = now;
    }
    return failedPrecondition("no steady state in " + std::to_string(limit) + " steps");
}

template <int D>
Vec<D> positionOf(const World<D>& world, ParticleId id) {
    return world.state().particles.position[world.indexOf(id)];
}

/// Length of the chain's polyline [m].
template <int D>
double chainLength(const World<D>& world, const RootTrajectory<D>& root) {
    double length = 0.0;
    for (std::size_t k = 1; k < root.nodes.size(); ++k) {
        length += (positionOf(world, root.nodes[k]) - positionOf(world, root.nodes[k - 1])).norm();
    }
    return length;
}

template <int D>
Vec<D> top() {
    Vec<D> x = Vec<D>::Constant(0.1);
    x[D - 1] = 0.28;
    return x;
}

template <int D>
double section() {
    return root_geometry::crossSection<D>(0.5 * kDiameter);  // A [m²] (2D: m per metre)
}

template <int D>
double sectionInertia() {  // I [m⁴] (2D: m³ per metre): d³/12, πd⁴/64
    return D == 2 ? std::pow(kDiameter, 3) / 12.0 : M_PI * std::pow(kDiameter, 4) / 64.0;
}

template <int D>
void expectHangingChainWeighsTheRootsVolumeTimesDensity() {
    const Vec<D> down = -Vec<D>::Unit(D - 1);
    auto grown = growStraight<D>(top<D>(), down, 0.06, kGravity);  // grown hanging
    ASSERT_TRUE(grown) << grown.status().toString();
    World<D>& world = grown->world;
    const RootTrajectory<D>& root = grown->root;
    ASSERT_EQ(root.nodes.size(), 11u);  // 0.06 m / 6 mm + the seed node
    // The clamp holds the base node: the bond's pull on it (the hanging nodes' weight) and its
    // own weight.
    const auto& ps = world.state().particles;
    const ParticleId baseId = root.nodes[0];
    auto clampForce = [&] {
        const std::int32_t base = world.indexOf(baseId);
        return ps.force[base].dot(down) + ps.mass[base] * kGravity;
    };
    auto steady = runUntilSteady(world, clampForce, 400000);
    ASSERT_TRUE(steady) << steady.status().toString();
    const double clamp = *steady;
    // The root: a capsule of radius d/2, its cylinder along the chain and a disk (sphere) in all
    // at its two rounded ends.
    const double length = chainLength(world, root);
    const double volume = section<D>() * length + bodyVolume<D>(0.5 * kDiameter);
    const double expected = kDensity * volume * kGravity;
    ::testing::Test::RecordProperty(
        "clamp", std::to_string(clamp) + " expected " + std::to_string(expected));
    EXPECT_NEAR(clamp, expected, 0.01 * expected) << D << "D, " << root.nodes.size() << " nodes";
    // Not the disks' (spheres') weight, which overcounts the overlapping chain.
    const double disks = kDensity * root.nodes.size() * bodyVolume<D>(0.5 * kDiameter) * kGravity;
    EXPECT_GT(disks / clamp, D == 2 ? 1.25 : 1.08);
}

TEST(RootChain, HangingChainWeighsTheRootsVolumeTimesDensity2D) {
    expectHangingChainWeighsTheRootsVolumeTimesDensity<2>();
}
TEST(RootChain, HangingChainWeighsTheRootsVolumeTimesDensity3D) {
    expectHangingChainWeighsTheRootsVolumeTimesDensity<3>();
}

template <int D>
void expectSmallPullStretchesTheChainByTheRootsEAOverL() {
    const Vec<D> down = -Vec<D>::Unit(D - 1);
    auto grown = growStraight<D>(top<D>(), down, 0.06);
    ASSERT_TRUE(grown) << grown.status().toString();
    World<D>& world = grown->world;
    const RootTrajectory<D>& root = grown->root;
    const double length = chainLength(world, root);
    const double expected = kModulus * section<D>() / length;  // E·A/L [N/m] (2D: per metre)
    const ParticleId tip = root.nodes.back();
    const Vec<D> x0 = positionOf(world, tip);
    const double force = 1e-4 * kModulus * section<D>();  // a strain of 1e-4
    ASSERT_TRUE(world.setExternalForce(tip, force * down));
    auto extension = runUntilSteady(
        world, [&] { return (positionOf(world, tip) - x0).dot(down); }, 400000);
    ASSERT_TRUE(extension) << extension.status().toString();
    ::testing::Test::RecordProperty(
        "stiffness", std::to_string(force / *extension) + " expected " + std::to_string(expected));
    EXPECT_NEAR(force / *extension, expected, 0.02 * expected)
        << D << "D, " << root.nodes.size() << " nodes, L = " << length << " m";
}

TEST(RootChain, SmallPullStretchesTheChainByTheRootsEAOverL2D) {
    expectSmallPullStretchesTheChainByTheRootsEAOverL<2>();
}
TEST(RootChain, SmallPullStretchesTheChainByTheRootsEAOverL3D) {
    expectSmallPullStretchesTheChainByTheRootsEAOverL<3>();
}

template <int D>
void expectCantileverTipDeflectsByPL3Over3EI() {
    Vec<D> seed = Vec<D>::Constant(0.1);
    seed[0] = 0.03;
    seed[D - 1] = 0.15;
    auto grown = growStraight<D>(seed, Vec<D>::Unit(0), 0.12);
    ASSERT_TRUE(grown) << grown.status().toString();
    World<D>& world = grown->world;
    const RootTrajectory<D>& root = grown->root;
    const double length = chainLength(world, root);
    const double ei = kModulus * sectionInertia<D>();
    const Vec<D> down = -Vec<D>::Unit(D - 1);
    const double load = 3.0 * ei * 1e-4 / (length * length);  // deflection ≈ 1e-4 L
    const ParticleId tip = root.nodes.back();
    const Vec<D> x0 = positionOf(world, tip);
    ASSERT_TRUE(world.setExternalForce(tip, load * down));
    auto deflection = runUntilSteady(
        world, [&] { return (positionOf(world, tip) - x0).dot(down); }, 2000000);
    ASSERT_TRUE(deflection) << deflection.status().toString();
    const double expected = load * std::pow(length, 3) / (3.0 * ei);
    ::testing::Test::RecordProperty("deflectionOverClosedForm",
                                    std::to_string(*deflection / expected));
    EXPECT_NEAR(*deflection, expected, 0.05 * expected)
        << D << "D, " << root.nodes.size() << " nodes, L = " << length << " m";
}

TEST(RootChain, CantileverTipDeflectsByPL3Over3EI2D) {
    expectCantileverTipDeflectsByPL3Over3EI<2>();
}
TEST(RootChain, CantileverTipDeflectsByPL3Over3EI3D) {
    expectCantileverTipDeflectsByPL3Over3EI<3>();
}

/// Growth work, energy balance: a node expanding against a soil grain that a wall backs does
/// work ∫F_n·ṙ dt on it (root_trajectory.hpp, expansionWork), and without damping or sliding
/// that work is the mechanical energy the world ends with (the squeezed contacts' elastic energy
/// and the grain's oscillation), which the world also books as external work (setRadius).
template <int D>
void expectExpansionWorkIsTheEnergyTheRootPutsIntoTheSoil() {
    WorldSpec<D> spec = emptyBox<D>();
    spec.materials.contact[0].normalDampingRatio = 0.0;  // nothing dissipates
    const double grain = 0.003;                          // its radius [m]
    const double overlap = 5e-5;  // of the grown node with the grain, the wall not yielding [m]
    ParticleSpec<D> g;
    g.position = Vec<D>::Constant(0.1);
    g.position[0] = grain;  // touching the wall x = 0
    g.position[D - 1] = 0.15;
    g.radius = grain;
    spec.particles = {g};
    auto world = World<D>::create(spec, 1);
    ASSERT_TRUE(world) << world.status().toString();
    RootSpec<D> r;
    r.seed = g.position;
    (*r.seed)[0] = grain + grain + 0.5 * kDiameter - overlap;
    r.direction = Vec<D>::Unit(D - 1);  // up, away from the grain
    r.diameter = kDiameter;
    r.segmentLength = kSegment;
    r.totalLength = kSegment;  // the seed node and one more
    r.rule.gravitropism = 0.0;
    r.rule.growthPressure = 1e9;  // [Pa]: the node grows to full size
    r.expansion.relaxSteps = 20;
    r.expansion.increment = 0.25;
    r.expansion.maxStrainPerStep = 1e-4;
    r.elongationRate = 0.5;  // [m/s]
    GrowthSpec<D> growth;
    growth.roots = {r};
    auto grower = GrowthRun<D>::start(*world, growth);
    ASSERT_TRUE(grower) << grower.status().toString();
    ASSERT_TRUE(grower->growAll(*world));
    const RootTrajectory<D> root = grower->trajectories(*world)[0];
    ASSERT_EQ(root.nodes.size(), 2u);
    EXPECT_DOUBLE_EQ(root.radii[0], 0.5 * kDiameter);
    const EnergyReport e = world->energy();
    const double mechanical = e.kinetic + e.contactElastic + e.bondElastic;
    ASSERT_GT(mechanical, 0.0);
    ::testing::Test::RecordProperty(
        "work", std::to_string(root.expansionWork) + " mechanical " + std::to_string(mechanical) +
                    " external " + std::to_string(world->state().watchdog.externalWork));
    EXPECT_EQ(root.growthWork, root.expansionWork);  // the tip advanced through free space
    EXPECT_NEAR(root.expansionWork, mechanical, 0.02 * mechanical) << D << "D";
    EXPECT_NEAR(world->state().watchdog.externalWork, mechanical, 0.02 * mechanical) << D << "D";
}

TEST(RootChain, ExpansionWorkIsTheEnergyTheRootPutsIntoTheSoil2D) {
    expectExpansionWorkIsTheEnergyTheRootPutsIntoTheSoil<2>();
}
TEST(RootChain, ExpansionWorkIsTheEnergyTheRootPutsIntoTheSoil3D) {
    expectExpansionWorkIsTheEnergyTheRootPutsIntoTheSoil<3>();
}

}  // namespace
}  // namespace rhizo
