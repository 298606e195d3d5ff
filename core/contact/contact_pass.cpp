#include "core/contact/contact_pass.hpp"

#include <algorithm>
#include <utility>

#include "core/contact/contact_law.hpp"

namespace rhizo {

namespace {

constexpr std::size_t kPairGrain = 4096;
/// First bodies per chunk of the pair pass (~4.7 pairs each in a dense 3D bed).
constexpr std::size_t kFirstBodyGrain = 512;

/// Pairs per sub-block of a chunk: the first sweep over a sub-block sorts its pairs into touching
/// and apart ones without a branch, the second evaluates the law on the touching pairs alone.
/// (About 40 % of the listed pairs of a dense bed are apart, in no predictable pattern: a branch
/// per pair mispredicted often enough to cost more than the law.)
constexpr std::size_t kSubBlock = 256;

/// The chunk's raw columns. Eigen's packet stores may alias anything, so the loops below would
/// otherwise reload every column's data pointer after each store.
template <int D>
struct PairColumns {
    const Vec<D>* position;
    const Vec<D>* velocity;
    const Spin<D>* spin;
    const double* radius;
    const double* invMass;
    const MaterialId* material;
    Vec<D>* force;
    Spin<D>* torque;
    const std::int32_t* i;
    const std::int32_t* j;
    const std::int32_t* bond;
    ContactHistory<D>* history;
    Vec<D>* forceOnJ;
    Spin<D>* torqueOnJ;
};

template <int D>
PairColumns<D> pairColumns(WorldState<D>& w) {
    auto& ps = w.particles;
    auto& pl = w.pairs;
    return {ps.position.data(), ps.velocity.data(), ps.spin.data(),  ps.radius.data(),
            ps.invMass.data(),  ps.material.data(), ps.force.data(), ps.torque.data(),
            pl.i.data(),        pl.j.data(),        pl.bond.data(),  pl.history.data(),
            pl.forceOnJ.data(), pl.torqueOnJ.data()};
}

/// A sub-block's pairs, sorted: the touching ones (pair index, centre offset d = xj − xi and
/// its squared length, computed once for the test and the geometry) and the apart ones.
template <int D>
struct SubBlock {
    int nTouching = 0;
    int nApart = 0;
    std::int32_t touching[kSubBlock];
    std::int32_t apart[kSubBlock];
    Vec<D> offset[kSubBlock];
    double dist2[kSubBlock];
    ContactGeometry<D> geometry[kSubBlock];
};

/// Sorts the unbonded pairs [c0, c1) into touching and apart, in pair order. Branch-free but for
/// the loop itself: every pair is written to both lists and counted in one.
template <int D>
void splitTouching(const PairColumns<D>& k, bool bonds, std::int32_t c0, std::int32_t c1,
                   SubBlock<D>& b) {
    int nTouching = 0;
    int nApart = 0;
    for (std::int32_t c = c0; c < c1; ++c) {
        const std::int32_t i = k.i[c];
        const std::int32_t j = k.j[c];
        const Vec<D> d = k.position[j] - k.position[i];
        const double dist2 = d.squaredNorm();
        const double touch = k.radius[i] + k.radius[j];
        const bool isApart = dist2 >= touch * touch;  // NaN counts as touching
        const bool bonded = bonds && k.bond[c] >= 0;
        b.touching[nTouching] = c;
        b.offset[nTouching] = d;
        b.dist2[nTouching] = dist2;
        b.apart[nApart] = c;
        nTouching += static_cast<int>(!isApart && !bonded);
        nApart += static_cast<int>(isApart && !bonded);
    }
    b.nTouching = nTouching;
    b.nApart = nApart;
}

/// The touching pairs' geometry but R̄, in a loop of its own: its iterations are independent, so
/// the square roots and divisions of several pairs overlap instead of each heading a pair's
/// chain. R̄ is filled in with the law, where the linear law's inlined code drops it unused.
template <int D>
void touchingGeometry(const PairColumns<D>& k, SubBlock<D>& b) {
    for (int t = 0; t < b.nTouching; ++t) {
        const std::int32_t c = b.touching[t];
        b.geometry[t] =
            ballBallFrame<D>(b.offset[t], b.dist2[t], k.radius[k.i[c]], k.radius[k.j[c]]);
    }
}

/// True when every pair has the same springs: one material whose springs depend on neither the
/// radii nor the masses (explicit stiffness, absolute damping), under a law whose springs do not
/// follow the overlap (see pairPass). The law's springs are then the same four numbers for every
/// pair, so the pass resolves them once.
inline bool fixedSprings(const MaterialTable& mt) noexcept {
    if (mt.count() != 1) return false;
    const ContactParams& p = mt.contact[0];
    return p.effectiveModulus == 0.0 && p.normalDampingRatio == 0.0 && p.shearDampingRatio == 0.0;
}

/// The law on one touching pair c of geometry `frame` (all but R̄): writes its history and j-side
/// slots and adds its force and torque on i to i's partial total. `kFixed`: the springs are `fixed`
/// (see fixedSprings).
template <int D, class Law, bool kFixed>
inline void touchingPair(const PairColumns<D>& k, const MaterialTable& mt,
                         const ContactSprings& fixed, double dt, std::int32_t c,
                         const ContactGeometry<D>& frame) noexcept {
    const std::int32_t i = k.i[c];
    const std::int32_t j = k.j[c];
    ContactGeometry<D> g = frame;
    g.effRadius = effectiveRadius(k.radius[i], k.radius[j]);
    const ContactMotion<D> m =
        relativeMotion<D>(g, k.velocity[i], k.spin[i], k.velocity[j], k.spin[j]);
    const ContactParams& p = kFixed ? mt.contact[0] : mt.pair(k.material[i], k.material[j]);
    const ContactSprings s =
        kFixed ? fixed : Law::springs(p, k.radius[i], k.radius[j], k.invMass[i], k.invMass[j]);
    const ContactForce<D> f = Law::evaluate(s, p, g, m, k.history[c], dt);
    k.forceOnJ[c] = f.forceOnJ;
    k.torqueOnJ[c] = f.torqueOnJ;
    k.force[i] -= f.forceOnJ;
    k.torque[i] += f.torqueOnI;
}

/// Parallel over first bodies [begin, end): their pairs are the contiguous run
/// [iBegin[begin], iBegin[end]). Each pair writes its history and its slots for body j
/// (forceOnJ, torqueOnJ); the force and torque on i are summed into ps.force/ps.torque from zero,
/// in pair order, as i's partial total, so the gather only adds the j-side slots and the walls
/// (the same sums in the same order as summing the slots there). torqueOnI is left to bonded
/// pairs.
///
/// `flatten` inlines the law and the geometry helpers into the loop (GCC otherwise keeps the
/// 3D law out of line and passes its arguments through memory).
template <int D, class Law, bool kFixed>
[[gnu::flatten]] void pairChunk(WorldState<D>& w, std::size_t begin, std::size_t end) {
    const PairColumns<D> k = pairColumns(w);
    const MaterialTable& mt = w.materials;
    const ContactSprings fixed =
        kFixed ? Law::springs(mt.contact[0], 0.0, 0.0, 0.0, 0.0) : ContactSprings{};
    const double dt = w.timeStep;
    const bool bonds = w.bonds.size() > 0;
    for (std::size_t p = begin; p < end; ++p) {
        k.force[p] = Vec<D>::Zero();
        k.torque[p] = zeroSpin<D>();
    }
    SubBlock<D> b;
    const std::int32_t cEnd = w.pairs.iBegin[end];
    for (std::int32_t c0 = w.pairs.iBegin[begin]; c0 < cEnd; c0 += kSubBlock) {
        const std::int32_t c1 = std::min<std::int32_t>(c0 + kSubBlock, cEnd);
        splitTouching(k, bonds, c0, c1, b);
        for (int a = 0; a < b.nApart; ++a) {  // apart: no force, history reset
            const std::int32_t c = b.apart[a];
            k.history[c] = ContactHistory<D>::zero();
            k.forceOnJ[c] = Vec<D>::Zero();
            k.torqueOnJ[c] = zeroSpin<D>();
        }
        touchingGeometry(k, b);
        for (int t = 0; t < b.nTouching; ++t) {
            touchingPair<D, Law, kFixed>(k, mt, fixed, dt, b.touching[t], b.geometry[t]);
        }
    }
}

/// The fixed-spring path exists only for laws whose springs do not follow the overlap.
template <int D, class Law>
void pairPass(WorldState<D>& w, Exec& exec) {
    auto chunk = pairChunk<D, Law, false>;
    if constexpr (!Law::kStiffnessFollowsOverlap) {
        if (fixedSprings(w.materials)) chunk = pairChunk<D, Law, true>;
    }
    exec.forRange(w.active.count(), kFirstBodyGrain, [&](std::size_t begin, std::size_t end) {
        w.active.forEachRun(begin, end, [&](std::size_t b, std::size_t e) { chunk(w, b, e); });
    });
}

template <int D, class Law>
void wallPass(WorldState<D>& w, Exec& exec) {
    const auto& ps = w.particles;
    auto& wp = w.wallPairs;
    const MaterialTable& mt = w.materials;
    const double dt = w.timeStep;
    exec.forRange(wp.size(), kPairGrain, [&](std::size_t begin, std::size_t end) {
        for (std::size_t c = begin; c < end; ++c) {
            const std::int32_t p = wp.particle[c];
            const WallSpec<D>& wall = w.walls.spec[wp.wall[c]];
            const double r = ps.radius[p];
            const ContactGeometry<D> g =
                ballWallFrame<D>(ps.position[p], r, wall.point, wall.normal);
            if (g.overlap <= 0.0) {
                wp.history[c] = ContactHistory<D>::zero();
                wp.forceOnWall[c].setZero();
                wp.torqueOnParticle[c] = zeroSpin<D>();
                wp.normalStiffness[c] = 0.0;
                continue;
            }
            const ContactMotion<D> m =
                relativeMotion<D>(g, ps.velocity[p], ps.spin[p], wall.velocity, zeroSpin<D>());
            const ContactParams& prm = mt.pair(ps.material[p], wall.material);
            const ContactSprings s = wallSprings<Law>(prm, r, ps.invMass[p]);
            const ContactForce<D> f = Law::evaluate(s, prm, g, m, wp.history[c], dt);
            wp.forceOnWall[c] = f.forceOnJ;
            wp.torqueOnParticle[c] = f.torqueOnI;
            wp.normalStiffness[c] = Law::normalStiffness(s, g.overlap);
        }
    });
}

}  // namespace

template <int D>
void computeContactForces(WorldState<D>& w, Exec& exec) {
    withLaw<D>(w.settings.contactModel,
               [&]<class Law>(std::type_identity<Law>) { pairPass<D, Law>(w, exec); });
}

template <int D>
void computeWallForces(WorldState<D>& w, Exec& exec) {
    withLaw<D>(w.settings.contactModel,
               [&]<class Law>(std::type_identity<Law>) { wallPass<D, Law>(w, exec); });
}

template void computeContactForces<2>(WorldState<2>&, Exec&);
template void computeContactForces<3>(WorldState<3>&, Exec&);
template void computeWallForces<2>(WorldState<2>&, Exec&);
template void computeWallForces<3>(WorldState<3>&, Exec&);

}  // namespace rhizo
