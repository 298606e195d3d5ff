// The growth job's soil response (core/scenes/growth/soil_response.hpp) against closed forms, on
// hand-built states: a square lattice of disks (spheres) of radius R at spacing 2R, each pair of
// lattice neighbours pressed with 1 N, has porosity 1 − π/4 (1 − π/6) and every grain the same
// stress share. A shift by one lattice period changes no region: PRR 0, SIR 1, every grain moved
// by the period, the top layer heaved by it. Emptying every other grain of a band halves its
// solid: n = (1 + n₀)/2, PRR = −(1 − n₀)/(2n₀), SIR 1/2. A root node ringed by k grains each
// pressing with F carries kF over its perimeter.

#include "core/scenes/growth/soil_response.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/neighbor/neighbor_list.hpp"

namespace rhizo {
namespace {

constexpr double kR = 1e-3;         // lattice grain radius [m]
constexpr double kGrow = 1.000001;  // grains 1 ppm larger than R: neighbours just touch
constexpr double kForce = 1.0;      // [N] per touching lattice pair

template <int D>
ParticleId addBody(WorldState<D>& w, const Vec<D>& x, double radius, MaterialId material) {
    auto& ps = w.particles;
    const auto id = static_cast<ParticleId>(ps.indexOfId.size());
    ps.indexOfId.push_back(static_cast<std::int32_t>(ps.size()));
    ps.position.push_back(x);
    ps.radius.push_back(radius);
    ps.material.push_back(material);
    ps.id.push_back(id);
    return id;
}

template <int D>
void addPair(WorldState<D>& w, std::int32_t i, std::int32_t j, double force) {
    const Vec<D> d = w.particles.position[j] - w.particles.position[i];
    w.pairs.i.push_back(i);
    w.pairs.j.push_back(j);
    w.pairs.forceOnJ.push_back(force * d / d.norm());
}

template <int D>
void addWalls(WorldState<D>& w, const Vec<D>& lo, const Vec<D>& hi) {
    for (int a = 0; a < D; ++a) {
        WallSpec<D> low, high;
        low.point = lo;
        low.normal = Vec<D>::Unit(a);
        high.point = hi;
        high.normal = -Vec<D>::Unit(a);
        w.walls.spec.push_back(low);
        w.walls.spec.push_back(high);
    }
}

/// `n` cells per axis from the origin, walls `margin` cells inside the lattice's edges (so the
/// grains a period's shift brings into the box are interior ones, with all their contacts).
template <int D>
WorldState<D> lattice(int n, int margin) {
    WorldState<D> w;
    w.materials.density = {2650.0};
    const int total = static_cast<int>(std::pow(n, D));
    for (int k = 0; k < total; ++k) {
        Vec<D> x;
        for (int a = 0, rest = k; a < D; ++a, rest /= n) x[a] = (2 * (rest % n) + 1) * kR;
        addBody<D>(w, x, kGrow * kR, 0);
    }
    for (int k = 0; k < total; ++k) {  // the +a neighbour of each grain
        for (int a = 0, stride = 1; a < D; ++a, stride *= n) {
            if ((k / stride) % n + 1 < n) addPair<D>(w, k, k + stride, kForce);
        }
    }
    buildGatherTables(w.pairs, w.particles.size());  // as a neighbour build leaves them
    addWalls<D>(w, Vec<D>::Constant(2 * margin * kR), Vec<D>::Constant(2 * (n - margin) * kR));
    return w;
}

/// A straight vertical root along the lattice line x = x0 (2D) or (x0, x0) (3D) through the
/// whole box, radius r, without bodies: the measurement needs only its axis.
template <int D>
RootTrajectory<D> verticalRoot(double x0, double height, double r) {
    RootTrajectory<D> t{};
    t.parent = t.attachNode = -1;
    t.length = height;
    t.tortuosity = 1.0;
    for (double z : {height, 0.0}) {
        Vec<D> x = Vec<D>::Constant(x0);
        x[D - 1] = z;
        t.positions.push_back(x);
        t.radii.push_back(r);
    }
    return t;
}

template <int D>
void shiftByOnePeriod() {
    constexpr int kN = D == 2 ? 40 : 20;
    const WorldState<D> before = lattice<D>(kN, 3);
    WorldState<D> after = before;
    const Vec<D> period = Vec<D>::Constant(2 * kR);
    for (auto& x : after.particles.position) x += period;
    // r = 1.5 mm, d̄ = 2 mm: wall layer [1.5, 3.5) mm, bands [3.5, 6), [6, 12), [12, 24) mm.
    const double r = 1.5e-3;
    auto got = measureSoilResponse<D>(before, after, {verticalRoot<D>(kN * kR, 1.0, r)},
                                      {r, D == 2 ? kR / 7.3 : 0.3e-3});
    ASSERT_TRUE(got) << got.status().toString();
    const SoilResponse<D>& s = *got;
    EXPECT_NEAR(s.grainDiameter, 2 * kGrow * kR, 1e-15);
    const double solid = D == 2 ? std::numbers::pi / 4 : std::numbers::pi / 6;
    int measured = 0;
    for (const ResponseRegion& b : s.bands) {
        if (!b.measured) continue;
        ++measured;
        // Bands whose edges lie on lattice lines (x0 ± even mm, in 2D) hold the lattice's porosity.
        if (D == 2 && b.response.inner >= 6e-3) {
            EXPECT_NEAR(b.response.porosityBefore, 1.0 - solid, 5e-3) << b.response.inner;
        }
        EXPECT_NEAR(b.response.porosityReductionRatio, 0.0, 1e-12);
        EXPECT_NEAR(b.response.stressIncreaseRatio, 1.0, 1e-12);
    }
    EXPECT_GE(measured, 3);
    ASSERT_EQ(s.displacement.size(), before.particles.size());
    for (std::size_t k = 0; k < s.displacement.size(); ++k) {
        EXPECT_NEAR((s.displacement.displacement[k] - period).norm(), 0.0, 1e-15);
        EXPECT_NEAR(s.displacement.magnitude[k], std::sqrt(double{D}) * 2 * kR, 1e-15);
    }
    // The top layer (one row or sheet: kN^(D-1) grains) rose by one period.
    EXPECT_EQ(s.topGrains, static_cast<std::int64_t>(std::pow(kN, D - 1)));
    EXPECT_NEAR(s.heaveMean, 2 * kR, 1e-15);
    EXPECT_NEAR(s.heaveMax, 2 * kR, 1e-15);
}

TEST(SoilResponse, AShiftByOneLatticePeriodChangesNoRegion2D) { shiftByOnePeriod<2>(); }
TEST(SoilResponse, AShiftByOneLatticePeriodChangesNoRegion3D) { shiftByOnePeriod<3>(); }

TEST(SoilResponse, EmptyingEveryOtherGrainOfABandGivesTheArithmeticsRatios) {
    constexpr int kN = 48;
    const WorldState<2> before = lattice<2>(kN, 0);
    WorldState<2> after = before;
    after.materials.density.push_back(1000.0);  // material 1 is not soil: "removed" grains
    const double x0 = kN * kR, r = 2 * kR;      // axis on a lattice line; band [4r, 8r) = 8R–16R
    int removed = 0;
    for (std::size_t p = 0; p < after.particles.size(); ++p) {
        const Vec2& x = after.particles.position[p];
        const double d = std::fabs(x.x() - x0);
        const auto row = static_cast<int>(x.y() / (2 * kR));
        const auto col = static_cast<int>(x.x() / (2 * kR));
        if (d > 8 * kR && d < 16 * kR && (row + col) % 2 == 0) {
            after.particles.material[p] = 1;
            ++removed;
        }
    }
    ASSERT_EQ(removed, 2 * 4 * kN / 2);  // 4 columns each side, every other grain
    auto got = measureSoilResponse<2>(before, after, {verticalRoot<2>(x0, 1.0, r)}, {r, kR / 7.3});
    ASSERT_TRUE(got) << got.status().toString();
    // The wall layer is [r, r + d̄), the first band starts where it ends.
    EXPECT_DOUBLE_EQ(got->wallLayer.response.inner, r);
    EXPECT_DOUBLE_EQ(got->wallLayer.response.outer, r + got->grainDiameter);
    ASSERT_EQ(got->bands.size(), 4u);
    // d̄ > r here: [r, 2r) lies inside the wall layer and is empty; [2r, 4r) starts at r + d̄.
    EXPECT_DOUBLE_EQ(got->bands[0].response.inner, 2 * r);
    EXPECT_FALSE(got->bands[0].measured);
    EXPECT_DOUBLE_EQ(got->bands[1].response.inner, r + got->grainDiameter);
    EXPECT_DOUBLE_EQ(got->bands[1].response.outer, 4 * r);
    EXPECT_DOUBLE_EQ(got->farField.response.inner, 16 * r);
    const RegionResponse& b = got->bands[2].response;  // [4r, 8r)
    ASSERT_TRUE(got->bands[2].measured);
    const double n0 = 1.0 - std::numbers::pi / 4;
    EXPECT_NEAR(b.porosityBefore, n0, 5e-3);  // grid sampling at R/7.3
    EXPECT_NEAR(b.porosityAfter, 0.5 * (1.0 + b.porosityBefore), 1e-3);
    const double nb = b.porosityBefore;
    EXPECT_NEAR(b.porosityReductionRatio, -(1.0 - nb) / (2.0 * nb), 0.01);
    EXPECT_NEAR(b.stressIncreaseRatio, 0.5, 1e-12);
    for (std::size_t k : {0u, 1u, 3u}) {  // the other bands are untouched
        EXPECT_NEAR(got->bands[k].response.porosityReductionRatio, 0.0, 1e-12) << "band " << k;
    }
    EXPECT_EQ(got->displacement.size(), before.particles.size() - removed);
}

TEST(SoilResponse, TheRadialStressIsTheSoilsNormalForceOverTheRootsSurface) {
    // Before: seven grains; after: the same grains (same ids) and a three-node root among them.
    const double rn = 2e-3, s = 3e-3, gap = rn + 1e-3 - 1e-9;  // node radius, spacing [m]
    std::vector<Vec2> nodes;
    for (int k = 0; k < 3; ++k) nodes.emplace_back(0.05, 0.05 - k * s);
    WorldState<2> before;
    before.materials.density = {2650.0};
    addWalls<2>(before, Vec2::Zero(), Vec2::Constant(0.1));
    std::vector<std::pair<int, Vec2>> grains;  // two beside each node, one below the tip
    for (int k = 0; k < 3; ++k) {
        for (double side : {-1.0, 1.0}) grains.emplace_back(k, nodes[k] + Vec2(side * gap, 0));
    }
    grains.emplace_back(2, nodes[2] - Vec2(0, gap));
    for (const auto& g : grains) addBody<2>(before, g.second, 1e-3, 0);
    WorldState<2> after = before;
    after.materials.density.push_back(1000.0);  // the root's material
    RootTrajectory<2> root{};
    root.parent = root.attachNode = -1;
    for (const Vec2& x : nodes) {
        root.nodes.push_back(addBody<2>(after, x, rn, 1));
        root.positions.push_back(x);
        root.radii.push_back(rn);
    }
    constexpr double kF = 3.0;  // [N/m] per grain, 1 nm overlap
    for (std::size_t g = 0; g < grains.size(); ++g) {
        addPair<2>(after, after.particles.indexOf(root.nodes[grains[g].first]),
                   static_cast<std::int32_t>(g), kF);
    }
    buildGatherTables(after.pairs, after.particles.size());  // as a neighbour build leaves them
    auto got = measureSoilResponse<2>(before, after, {root});
    ASSERT_TRUE(got) << got.status().toString();
    EXPECT_DOUBLE_EQ(got->rootRadius, rn);
    EXPECT_NEAR(got->rootContactForce, 7 * kF, 1e-12);
    const double area = 2 * (2 * s) + 2 * std::numbers::pi * rn;  // two sides and two caps
    EXPECT_NEAR(got->rootSurfaceArea, area, 1e-15);
    EXPECT_NEAR(got->rootRadialStress, 7 * kF / area, 1e-9);
    EXPECT_EQ(got->displacement.size(), grains.size());  // the grains, not the root
}

TEST(SoilResponse, HeaveIsTheTopLayersRiseAlongMinusGravity) {
    WorldState<2> before = lattice<2>(20, 0);
    before.settings.gravity = Vec2(0, -9.81);
    WorldState<2> after = before;
    const double top = 40 * kR, h = 1e-4;
    int lifted = 0;
    for (std::size_t p = 0; p < after.particles.size(); ++p) {
        Vec2& x = after.particles.position[p];
        if (x.y() < top - 2 * kR) continue;  // the top row only
        x.y() += (lifted++ % 2 == 0) ? h : 2 * h;
    }
    auto got = measureSoilResponse<2>(before, after, {verticalRoot<2>(20 * kR, 1.0, kR)});
    ASSERT_TRUE(got) << got.status().toString();
    EXPECT_EQ(got->topGrains, 20);
    EXPECT_NEAR(got->heaveMean, 1.5 * h, 1e-15);
    EXPECT_NEAR(got->heaveMax, 2 * h, 1e-15);
}

TEST(SoilResponse, RefusesAStateWithoutSoilOrARootWithoutNodes) {
    const WorldState<2> soil = lattice<2>(8, 0);
    EXPECT_FALSE(measureSoilResponse<2>(soil, soil, {}));
    WorldState<2> empty;
    empty.materials.density = {2650.0};
    EXPECT_FALSE(measureSoilResponse<2>(empty, empty, {verticalRoot<2>(0.0, 1.0, kR)}));
}

}  // namespace
}  // namespace rhizo
