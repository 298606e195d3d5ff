/// The SIMD contact path (core/contact/contact_simd.hpp) gives the scalar path's results bit for
/// bit. The lane kernels against the laws on random pairs (sliding, rolling, stored histories the
/// contact plane rotates, reference overlaps of broken bonds); then the same state hash after
/// every chunk of steps on the dense box of dense_box.hpp (2D and 3D, rolling resistance, per-pair
/// damping, a chain of weak bonds that break), on the bench's kind of scene (plain linear law,
/// fixed springs) and on a bonded root chain in soil being pulled (two materials, inert pairs).
/// Every level the CPU has is compared with the scalar one, at 1 and 2 threads.

#include "core/contact/contact_simd.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/base/rng.hpp"
#include "core/contact/contact_law.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "tests/core/dense_box.hpp"
#include "tests/core/rooted_soil.hpp"

namespace rhizo::testing {
namespace {

/// Restores the uncapped level when a test ends, pass or fail.
struct SimdLimitGuard {
    ~SimdLimitGuard() { setContactSimdLimit(SimdLevel::kAvx512); }
};

std::vector<SimdLevel> vectorLevels() {
    std::vector<SimdLevel> levels;
    if (cpuSimdLevel() >= SimdLevel::kAvx2) levels.push_back(SimdLevel::kAvx2);
    if (cpuSimdLevel() >= SimdLevel::kAvx512) levels.push_back(SimdLevel::kAvx512);
    return levels;
}

/// What a run exercised, beside its hashes.
struct RunTrace {
    std::vector<std::uint64_t> hashes;
    bool rolling = false;  ///< some pair carried a rolling moment
    std::size_t intactBonds = 0;
};

template <int D>
void traceContacts(const WorldState<D>& s, RunTrace& trace) {
    for (std::size_t c = 0; c < s.pairs.size(); ++c) {
        const ContactHistory<D>& h = s.pairs.history[c];
        trace.rolling = trace.rolling || spinNorm2(h.rollingMoment) > 0.0;
    }
}

template <int D>
RunTrace runDenseBox(const WorldSpec<D>& spec, SimdLevel level, int threads, std::int64_t steps,
                     std::int64_t chunk) {
    setContactSimdLimit(level);
    RunTrace trace;
    auto world = World<D>::create(spec, threads);
    EXPECT_TRUE(world) << world.status().toString();
    if (!world) return trace;
    for (std::int64_t done = 0; done < steps; done += chunk) {
        const Status ran = world->run(chunk);
        EXPECT_TRUE(ran) << ran.toString();
        if (!ran) break;
        trace.hashes.push_back(world->stateHash());
        traceContacts(world->state(), trace);
    }
    trace.intactBonds = world->state().bonds.intactCount();
    return trace;
}

/// Every vector level at 1 and 2 threads against the scalar path at 1 thread.
template <int D>
RunTrace expectSameAsScalar(const WorldSpec<D>& spec, std::int64_t steps, std::int64_t chunk) {
    SimdLimitGuard guard;
    const RunTrace scalar = runDenseBox(spec, SimdLevel::kScalar, 1, steps, chunk);
    EXPECT_EQ(scalar.hashes.size(), static_cast<std::size_t>(steps / chunk));
    for (SimdLevel level : vectorLevels()) {
        for (int threads : {1, 2}) {
            SCOPED_TRACE("level " + std::to_string(static_cast<int>(level)) + ", threads " +
                         std::to_string(threads));
            const RunTrace simd = runDenseBox(spec, level, threads, steps, chunk);
            EXPECT_EQ(simd.hashes, scalar.hashes);  // every chunk, so a mismatch says when
        }
    }
    return scalar;
}

/// The dense box with rolling resistance, a damping ratio (springs resolved per pair) and a chain
/// of weak bonds that break as the grains fall, on a smaller box than the determinism test's.
template <int D>
WorldSpec<D> weakChainBox() {
    DenseBoxOptions<D> o;
    if constexpr (D == 2) {
        o.perAxis = {40, 30};
    } else {
        o.perAxis = {10, 10, 8};
    }
    o.chainLength = 8;
    o.bondStrength = 500.0;
    o.rollingFriction = 0.05;
    return denseBox<D>(o);
}

/// The bench's contact model on the dense box: the plain linear law, one material with explicit
/// springs and an absolute dashpot (the pass's fixed-spring path), no rolling spring.
template <int D>
WorldSpec<D> linearFixedBox() {
    WorldSpec<D> spec = weakChainBox<D>();
    spec.settings.contactModel = ContactModel::kLinear;
    ContactParams& c = spec.materials.contact[0];
    c.normalDampingRatio = 0.0;
    c.normalDampingCoeff = 1e-3 * std::sqrt(c.normalStiffness * 1e-5);
    spec.bonds.clear();
    return spec;
}

/// Random pairs: touching, some sliding (small μ), some with δ_ref (a broken bond), some with a
/// stored history that the contact plane rotates.
template <int D>
struct RandomPair {
    Vec<D> offset, vi, vj;
    Spin<D> wi, wj;
    double ri, rj;
    ContactHistory<D> h;
};

template <int D>
RandomPair<D> randomPair(Rng& rng) {
    auto u = [&](double a, double b) { return a + (b - a) * rng.uniform(); };
    RandomPair<D> p;
    p.ri = u(0.8e-3, 1e-3);
    p.rj = u(0.8e-3, 1e-3);
    for (int a = 0; a < D; ++a) {
        p.offset[a] = u(-1.0, 1.0);
        p.vi[a] = u(-0.1, 0.1);
        p.vj[a] = u(-0.1, 0.1);
    }
    p.offset *= u(0.9, 1.0) * (p.ri + p.rj) / p.offset.norm();
    p.h = ContactHistory<D>::zero();
    if constexpr (D == 2) {
        p.wi = u(-100.0, 100.0);
        p.wj = u(-100.0, 100.0);
        if (rng.uniform() < 0.7) p.h.shearForce = u(-1.0, 1.0);
        if (rng.uniform() < 0.7) p.h.rollingMoment = u(-1e-4, 1e-4);
    } else {
        for (int a = 0; a < 3; ++a) p.wi[a] = u(-100.0, 100.0);
        for (int a = 0; a < 3; ++a) p.wj[a] = u(-100.0, 100.0);
        if (rng.uniform() < 0.7) p.h.shearForce = Vec3(u(-1, 1), u(-1, 1), u(-1, 1));
        if (rng.uniform() < 0.7) p.h.rollingMoment = Vec3(u(-1, 1), u(-1, 1), u(-1, 1)) * 1e-4;
    }
    if (rng.uniform() < 0.2) p.h.referenceOverlap = u(0.0, 0.2) * (p.ri + p.rj);
    return p;
}

/// The law is passed as a tag (its value is not used): `expectLanesMatchLaw<2>(LinearLaw<2>{}, …)`.
template <int D, class Law>
void expectLanesMatchLaw(Law, bool rolling) {
    Rng rng(3);
    ContactParams prm;
    prm.normalStiffness = 1e5;
    prm.shearStiffness = 4e4;
    prm.friction = 0.3;
    prm.rollingFriction = 0.2;
    prm.normalDampingCoeff = 0.5;
    prm.shearDampingCoeff = 0.1;
    const ContactSprings s = Law::springs(prm, 0.0, 0.0, 0.0, 0.0);
    const LaneUniform uni{s.kn,          s.ks,
                          s.cn,          s.cs,
                          prm.friction,  prm.rollingFriction,
                          prm.noTension, prm.shearDashpotWhileSliding};
    const double dt = 1e-5;
    int mismatches = 0;
    for (int round = 0; round < 50; ++round) {
        std::vector<RandomPair<D>> pairs;
        LaneBlock<D> lb;
        for (int l = 0; l < kLaneBlock; ++l) {
            pairs.push_back(randomPair<D>(rng));
            const RandomPair<D>& p = pairs.back();
            for (int a = 0; a < D; ++a) {
                lb.offset[a][l] = p.offset[a];
                lb.velocityI[a][l] = p.vi[a];
                lb.velocityJ[a][l] = p.vj[a];
            }
            lb.dist2[l] = p.offset.squaredNorm();
            lb.radiusI[l] = p.ri;
            lb.radiusJ[l] = p.rj;
            const ContactGeometry<D> g = ballBallGeometry<D>(Vec<D>::Zero(), p.offset, p.ri, p.rj);
            double ref = p.h.referenceOverlap;
            if (ref > 0.0) ref = std::fmax(0.0, std::fmin(ref, g.overlap));
            lb.referenceOverlap[l] = ref;
            if constexpr (D == 2) {
                lb.spinI[0][l] = p.wi;
                lb.spinJ[0][l] = p.wj;
                lb.shearForce[0][l] = p.h.shearForce;
                lb.rollingMoment[0][l] = p.h.rollingMoment;
            } else {
                for (int a = 0; a < 3; ++a) {
                    lb.spinI[a][l] = p.wi[a];
                    lb.spinJ[a][l] = p.wj[a];
                    lb.shearForce[a][l] = p.h.shearForce[a];
                    lb.rollingMoment[a][l] = p.h.rollingMoment[a];
                }
            }
        }
        for (SimdLevel level : vectorLevels()) {
            LaneBlock<D> out = lb;
            const LaneKernelKind kind{rolling, true};
            if (level == SimdLevel::kAvx2) laneKernelAvx2<D>(out, kLaneBlock, uni, kind, dt);
            if (level == SimdLevel::kAvx512) laneKernelAvx512<D>(out, kLaneBlock, uni, kind, dt);
            for (int l = 0; l < kLaneBlock; ++l) {
                const RandomPair<D>& p = pairs[l];
                ContactGeometry<D> g = ballBallGeometry<D>(Vec<D>::Zero(), p.offset, p.ri, p.rj);
                const ContactMotion<D> m = relativeMotion<D>(g, p.vi, p.wi, p.vj, p.wj);
                ContactHistory<D> h = p.h;
                const ContactForce<D> f = Law::evaluate(s, prm, g, m, h, dt);
                std::vector<double> want, got;
                for (int a = 0; a < D; ++a) {
                    want.push_back(f.forceOnJ[a]);
                    got.push_back(out.forceOnJ[a][l]);
                }
                for (int a = 0; a < kLaneSpin<D>; ++a) {
                    if constexpr (D == 2) {
                        want.insert(want.end(),
                                    {f.torqueOnI, f.torqueOnJ, h.shearForce, h.rollingMoment});
                    } else {
                        want.insert(want.end(), {f.torqueOnI[a], f.torqueOnJ[a], h.shearForce[a],
                                                 h.rollingMoment[a]});
                    }
                    got.insert(got.end(), {out.torqueOnI[a][l], out.torqueOnJ[a][l],
                                           out.shearForce[a][l], out.rollingMoment[a][l]});
                }
                if (want != got && ++mismatches <= 3) {
                    std::string w, o;
                    for (std::size_t q = 0; q < want.size(); ++q) {
                        w += std::to_string(want[q]) + " ";
                        o += std::to_string(got[q]) + " ";
                        if (want[q] != got[q]) o += "(*) ";
                    }
                    ADD_FAILURE() << "lane " << l << " level " << static_cast<int>(level)
                                  << "\n law:   " << w << "\n lanes: " << o;
                }
            }
        }
    }
    EXPECT_EQ(mismatches, 0);
}

TEST(ContactSimd, LaneKernelsMatchTheLawsOnRandomPairs2D) {
    expectLanesMatchLaw<2>(LinearLaw<2>{}, false);
    expectLanesMatchLaw<2>(RollingResistanceLaw<2>{}, true);
}

TEST(ContactSimd, LaneKernelsMatchTheLawsOnRandomPairs3D) {
    expectLanesMatchLaw<3>(LinearLaw<3>{}, false);
    expectLanesMatchLaw<3>(RollingResistanceLaw<3>{}, true);
}

TEST(ContactSimd, CpuLevelIsKnown) {
    // The machine's level is one of the three; when it has AVX2, the pass uses a vector path by
    // default unless the environment caps it.
    const SimdLevel level = cpuSimdLevel();
    EXPECT_LE(static_cast<int>(level), static_cast<int>(SimdLevel::kAvx512));
    EXPECT_LE(static_cast<int>(contactSimdLevel()), static_cast<int>(level));
    SimdLimitGuard guard;
    setContactSimdLimit(SimdLevel::kScalar);
    EXPECT_EQ(contactSimdLevel(), SimdLevel::kScalar);
}

TEST(ContactSimd, DenseBoxWithRollingAndBrokenBondsMatchesScalarBitForBit2D) {
    const RunTrace t = expectSameAsScalar(weakChainBox<2>(), 2000, 250);
    EXPECT_TRUE(t.rolling);
    EXPECT_LT(t.intactBonds, 7u);
}

TEST(ContactSimd, DenseBoxWithRollingAndBrokenBondsMatchesScalarBitForBit3D) {
    const RunTrace t = expectSameAsScalar(weakChainBox<3>(), 1500, 250);
    EXPECT_TRUE(t.rolling);
    EXPECT_LT(t.intactBonds, 7u);
}

TEST(ContactSimd, LinearLawWithFixedSpringsMatchesScalarBitForBit2D) {
    const RunTrace t = expectSameAsScalar(linearFixedBox<2>(), 2000, 250);
    EXPECT_FALSE(t.rolling);
}

TEST(ContactSimd, LinearLawWithFixedSpringsMatchesScalarBitForBit3D) {
    const RunTrace t = expectSameAsScalar(linearFixedBox<3>(), 1500, 250);
    EXPECT_FALSE(t.rolling);
}

/// A bonded root chain in the tiny soil (two materials, inert chain–chain pairs), settled and then
/// pulled 0.5 mm: the pullout's force series and the end state are the same on every path.
TEST(ContactSimd, PulledRootChainInSoilMatchesScalarBitForBit) {
    const std::vector<std::byte>& bytes = test::tinySoilCheckpoint();
    ASSERT_FALSE(bytes.empty());
    test::ChainSpec chain;
    chain.nodes = 6;
    PulloutSpec<2> pull;
    pull.velocity = 0.05;
    pull.maxDisplacement = 0.0005;
    pull.sampleInterval = 1e-4;
    pull.stopForceFraction = 0.0;
    SimdLimitGuard guard;
    std::vector<SimdLevel> levels{SimdLevel::kScalar};
    for (SimdLevel l : vectorLevels()) levels.push_back(l);
    std::vector<std::uint64_t> hashes;
    std::vector<std::vector<double>> forces;
    for (SimdLevel level : levels) {
        setContactSimdLimit(level);
        auto specimen = World<2>::loadCheckpoint(bytes, 2);
        ASSERT_TRUE(specimen) << specimen.status().toString();
        std::vector<ParticleId> nodes;
        auto world = test::embedChain(*specimen, chain, nodes, 2);
        ASSERT_TRUE(world) << world.status().toString();
        ASSERT_TRUE(test::settleAroundChain(*world, nodes, 1500));
        const auto r = runPullout(*world, {chainTrajectory(*world, nodes)}, pull);
        ASSERT_TRUE(r) << r.status().toString();
        std::vector<double> f;
        for (const auto& sample : r->series) f.push_back(sample.force);
        EXPECT_GE(f.size(), 5u);
        forces.push_back(f);
        hashes.push_back(world->stateHash());
    }
    for (std::size_t k = 1; k < levels.size(); ++k) {
        SCOPED_TRACE("level " + std::to_string(static_cast<int>(levels[k])));
        EXPECT_EQ(hashes[k], hashes[0]);
        EXPECT_EQ(forces[k], forces[0]);
    }
}

}  // namespace
}  // namespace rhizo::testing
