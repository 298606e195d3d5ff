/// The contact pass and the gather give, bit for bit, what the plain per-pair loop of their
/// documentation gives (contact_pass.hpp, integrator.hpp): every pair evaluated in pair order
/// with ballBallGeometry, relativeMotion, the law's springs and the law; the force on the first
/// body summed from zero in pair order; the gather adding, per particle, the bonded i-side slots,
/// the j-side slots in pair order and the wall slots. The passes sort pairs into touching and apart
/// ones, split the geometry from the law and resolve fixed springs once; none of that may change
/// a bit of any sum.

#include "core/contact/contact_pass.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "core/bonds/bond_pass.hpp"
#include "core/contact/contact_law.hpp"
#include "core/integrate/integrator.hpp"
#include "tests/core/dense_box.hpp"

namespace rhizo::testing {
namespace {

/// The grains settle: contacts form, slide and carry history.
constexpr std::int64_t kWarmUpSteps = 3000;

template <class T>
bool sameBits(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

/// The pair pass's outputs, computed the plain way.
template <int D>
struct PairResult {
    std::vector<Vec<D>> forceOnJ;
    std::vector<Spin<D>> torqueOnJ;
    std::vector<ContactHistory<D>> history;
    std::vector<Vec<D>> force;  ///< first-body partial totals
    std::vector<Spin<D>> torque;
};

template <int D, class Law>
PairResult<D> plainPairPass(const WorldState<D>& w) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    PairResult<D> r;
    r.forceOnJ.assign(pl.forceOnJ.begin(), pl.forceOnJ.end());
    r.torqueOnJ.assign(pl.torqueOnJ.begin(), pl.torqueOnJ.end());
    r.history.assign(pl.history.begin(), pl.history.end());
    r.force.assign(ps.size(), Vec<D>::Zero());
    r.torque.assign(ps.size(), zeroSpin<D>());
    for (std::size_t i = 0; i < ps.size(); ++i) {
        Vec<D> forceOnI = Vec<D>::Zero();
        Spin<D> torqueOnI = zeroSpin<D>();
        for (std::int32_t c = pl.iBegin[i]; c < pl.iBegin[i + 1]; ++c) {
            if (pl.bond[c] >= 0) continue;
            const std::int32_t j = pl.j[c];
            const Vec<D> d = ps.position[j] - ps.position[i];
            const double touch = ps.radius[i] + ps.radius[j];
            if (d.squaredNorm() >= touch * touch) {
                r.history[c] = ContactHistory<D>::zero();
                r.forceOnJ[c] = Vec<D>::Zero();
                r.torqueOnJ[c] = zeroSpin<D>();
                continue;
            }
            const ContactGeometry<D> g =
                ballBallGeometry<D>(ps.position[i], ps.position[j], ps.radius[i], ps.radius[j]);
            const ContactMotion<D> m =
                relativeMotion<D>(g, ps.velocity[i], ps.spin[i], ps.velocity[j], ps.spin[j]);
            const ContactParams& p = w.materials.pair(ps.material[i], ps.material[j]);
            const ContactSprings s =
                Law::springs(p, ps.radius[i], ps.radius[j], ps.invMass[i], ps.invMass[j]);
            const ContactForce<D> f = Law::evaluate(s, p, g, m, r.history[c], w.timeStep);
            r.forceOnJ[c] = f.forceOnJ;
            r.torqueOnJ[c] = f.torqueOnJ;
            forceOnI -= f.forceOnJ;
            torqueOnI += f.torqueOnI;
        }
        r.force[i] = forceOnI;
        r.torque[i] = torqueOnI;
    }
    return r;
}

template <int D>
PairResult<D> plainPairPass(const WorldState<D>& w) {
    return withLaw<D>(w.settings.contactModel,
                      [&]<class Law>(std::type_identity<Law>) { return plainPairPass<D, Law>(w); });
}

/// The gather, one particle at a time, from the passes' slots.
template <int D>
void plainGather(const WorldState<D>& w, std::vector<Vec<D>>& force, std::vector<Spin<D>>& torque) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    const auto& wp = w.wallPairs;
    force.assign(ps.force.begin(), ps.force.end());
    torque.assign(ps.torque.begin(), ps.torque.end());
    for (std::size_t p = 0; p < ps.size(); ++p) {
        for (std::int32_t c = pl.iBegin[p]; c < pl.iBegin[p + 1]; ++c) {
            if (pl.bond[c] < 0) continue;
            force[p] -= pl.forceOnJ[c];
            torque[p] += pl.torqueOnI[c];
        }
        for (std::int32_t k = pl.jBegin[p]; k < pl.jBegin[p + 1]; ++k) {
            force[p] += pl.forceOnJ[pl.jPairs[k]];
            torque[p] += pl.torqueOnJ[pl.jPairs[k]];
        }
        for (std::int32_t c = wp.begin[p]; c < wp.begin[p + 1]; ++c) {
            force[p] -= wp.forceOnWall[c];
            torque[p] += wp.torqueOnParticle[c];
        }
    }
}

template <int D>
WorldState<D> warmedUp(const WorldSpec<D>& spec) {
    auto world = World<D>::create(spec, 1);
    EXPECT_TRUE(world) << world.status().toString();
    const Status ran = world->run(kWarmUpSteps);
    EXPECT_TRUE(ran) << ran.toString();
    return world->state();
}

template <int D>
void expectPassesMatchThePlainLoops(const WorldSpec<D>& spec) {
    const WorldState<D> start = warmedUp(spec);
    const PairResult<D> plain = plainPairPass(start);
    std::size_t touching = 0;
    std::size_t apart = 0;
    for (std::size_t c = 0; c < start.pairs.size(); ++c) {
        if (start.pairs.bond[c] >= 0) continue;
        (plain.forceOnJ[c] == Vec<D>::Zero() ? apart : touching) += 1;
    }
    // The scene exercises both lists, over many sub-blocks (~5000 pairs in 2D, ~8500 in 3D).
    ASSERT_GT(touching, 300u);
    ASSERT_GT(apart, 1000u);
    for (int threads : {1, 2}) {
        SCOPED_TRACE("threads = " + std::to_string(threads));
        Exec exec(threads);
        WorldState<D> w = start;
        computeContactForces(w, exec);
        const auto& pl = w.pairs;
        for (std::size_t c = 0; c < pl.size(); ++c) {
            if (pl.bond[c] >= 0) continue;
            ASSERT_TRUE(sameBits(pl.forceOnJ[c], plain.forceOnJ[c])) << "pair " << c;
            ASSERT_TRUE(sameBits(pl.torqueOnJ[c], plain.torqueOnJ[c])) << "pair " << c;
            ASSERT_TRUE(sameBits(pl.history[c], plain.history[c])) << "pair " << c;
        }
        for (std::size_t p = 0; p < w.particles.size(); ++p) {
            ASSERT_TRUE(sameBits(w.particles.force[p], plain.force[p])) << "particle " << p;
            ASSERT_TRUE(sameBits(w.particles.torque[p], plain.torque[p])) << "particle " << p;
        }
        computeWallForces(w, exec);
        computeBondForces(w, exec);
        std::vector<Vec<D>> force;
        std::vector<Spin<D>> torque;
        plainGather(w, force, torque);
        gatherForces(w, exec);
        for (std::size_t p = 0; p < w.particles.size(); ++p) {
            ASSERT_TRUE(sameBits(w.particles.force[p], force[p])) << "particle " << p;
            ASSERT_TRUE(sameBits(w.particles.torque[p], torque[p])) << "particle " << p;
        }
    }
}

/// The benchmark's kind of scene: plain linear law, explicit springs, an absolute dashpot, one
/// material and no bonds — the springs are the same for every pair and resolved once.
template <int D>
WorldSpec<D> linearFixedSpringsBox() {
    DenseBoxOptions<D> o = standardBox<D>();
    o.chainLength = 0;
    WorldSpec<D> spec = denseBox<D>(o);
    spec.settings.contactModel = ContactModel::kLinear;
    ContactParams& c = spec.materials.contact[0];
    c.normalDampingRatio = 0.0;
    c.normalDampingCoeff = 0.2 * std::sqrt(c.normalStiffness * 1e-5);
    c.rollingFriction = 0.0;
    return spec;
}

/// The Hertz–Mindlin law on the bonded box: E* and κ* instead of explicit springs (its stiffness
/// follows the overlap, so the pass never resolves the springs once), E* set so that S_n at 5 %
/// of R̄ is about the linear box's k_n.
WorldSpec<3> hertzBox() {
    WorldSpec<3> spec = denseBox<3>(standardBox<3>());
    spec.settings.contactModel = ContactModel::kHertzMindlin;
    ContactParams& c = spec.materials.contact[0];
    c.normalStiffness = 0.0;
    c.shearStiffness = 0.0;
    c.effectiveModulus = 2e6;
    c.stiffnessRatio = 1.2;
    return spec;
}

TEST(ContactPass, RollingBondedBoxMatchesThePlainLoops2D) {
    expectPassesMatchThePlainLoops<2>(denseBox<2>(standardBox<2>()));
}
TEST(ContactPass, RollingBondedBoxMatchesThePlainLoops3D) {
    expectPassesMatchThePlainLoops<3>(denseBox<3>(standardBox<3>()));
}
TEST(ContactPass, LinearFixedSpringsBoxMatchesThePlainLoops2D) {
    expectPassesMatchThePlainLoops<2>(linearFixedSpringsBox<2>());
}
TEST(ContactPass, LinearFixedSpringsBoxMatchesThePlainLoops3D) {
    expectPassesMatchThePlainLoops<3>(linearFixedSpringsBox<3>());
}
TEST(ContactPass, HertzMindlinBondedBoxMatchesThePlainLoops3D) {
    expectPassesMatchThePlainLoops<3>(hertzBox());
}

}  // namespace
}  // namespace rhizo::testing
