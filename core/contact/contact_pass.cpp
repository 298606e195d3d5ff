#include "core/contact/contact_pass.hpp"

#include <algorithm>
#include <type_traits>
#include <utility>

#include "core/contact/contact_law.hpp"
#include "core/contact/contact_simd.hpp"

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

/// The laws the SIMD lane kernels implement (contact_simd.hpp).
template <int D, class Law>
inline constexpr bool kLaneLaw =
    std::is_same_v<Law, LinearLaw<D>> || std::is_same_v<Law, RollingResistanceLaw<D>>;

template <int D>
using LaneKernelFn = void (*)(LaneBlock<D>&, int, const LaneUniform&, LaneKernelKind,
                              double) noexcept;

/// The lane kernel of the pass's SIMD level for `Law`; nullptr: the scalar path.
template <int D, class Law>
LaneKernelFn<D> laneKernelFor() noexcept {
    if constexpr (kLaneLaw<D, Law>) {
        switch (contactSimdLevel()) {
            case SimdLevel::kAvx512:
                return laneKernelAvx512<D>;
            case SimdLevel::kAvx2:
                return laneKernelAvx2<D>;
            case SimdLevel::kScalar:
                break;
        }
    }
    return nullptr;
}

/// The fixed-spring path's springs and parameters for the lane kernel.
inline LaneUniform laneUniform(const ContactSprings& s, const ContactParams& p) noexcept {
    return {s.kn,        s.ks,
            s.cn,        s.cs,
            p.friction,  p.rollingFriction,
            p.noTension, p.shearDashpotWhileSliding};
}

/// Copies a Tangent or Spin into lane l of rows[kLaneSpin] (and back).
inline void toLane(double rows[][kLaneBlock], int l, double x) noexcept { rows[0][l] = x; }
inline void toLane(double rows[][kLaneBlock], int l, const Vec3& x) noexcept {
    for (int a = 0; a < 3; ++a) rows[a][l] = x[a];
}
inline void fromLane(const double rows[][kLaneBlock], int l, double& x) noexcept { x = rows[0][l]; }
inline void fromLane(const double rows[][kLaneBlock], int l, Vec3& x) noexcept {
    for (int a = 0; a < 3; ++a) x[a] = rows[a][l];
}

/// Gathers the touching pairs [t0, t0 + n) of `b` into lanes [0, n) of `lb`, following each
/// history's referenceOverlap down as LinearLaw::parts does first, and the pairs' springs and
/// parameters unless they are fixed. Pads the lanes up to the next multiple of 8 (the widest lane
/// count) with copies of the last one.
template <int D, class Law, bool kFixed>
void gatherLanes(const PairColumns<D>& k, const MaterialTable& mt, const SubBlock<D>& b, int t0,
                 int n, LaneBlock<D>& lb) noexcept {
    for (int l = 0; l < n; ++l) {
        const int t = t0 + l;
        const std::int32_t c = b.touching[t];
        const std::int32_t i = k.i[c];
        const std::int32_t j = k.j[c];
        const double ri = k.radius[i];
        const double rj = k.radius[j];
        for (int a = 0; a < D; ++a) {
            lb.offset[a][l] = b.offset[t][a];
            lb.velocityI[a][l] = k.velocity[i][a];
            lb.velocityJ[a][l] = k.velocity[j][a];
        }
        lb.dist2[l] = b.dist2[t];
        lb.radiusI[l] = ri;
        lb.radiusJ[l] = rj;
        toLane(lb.spinI, l, k.spin[i]);
        toLane(lb.spinJ, l, k.spin[j]);
        const ContactHistory<D>& h = k.history[c];
        toLane(lb.shearForce, l, h.shearForce);
        toLane(lb.rollingMoment, l, h.rollingMoment);
        double ref = h.referenceOverlap;
        if (ref > 0.0) ref = std::fmax(0.0, std::fmin(ref, ri + rj - std::sqrt(b.dist2[t])));
        lb.referenceOverlap[l] = ref;
        if constexpr (!kFixed) {
            const ContactParams& p = mt.pair(k.material[i], k.material[j]);
            const ContactSprings s = Law::springs(p, ri, rj, k.invMass[i], k.invMass[j]);
            lb.kn[l] = s.kn;
            lb.ks[l] = s.ks;
            lb.cn[l] = s.cn;
            lb.cs[l] = s.cs;
            lb.friction[l] = p.friction;
            lb.rollingFriction[l] = p.rollingFriction;
            lb.noTension[l] = p.noTension ? 1.0 : 0.0;
            lb.dashpotSliding[l] = p.shearDashpotWhileSliding ? 1.0 : 0.0;
        }
    }
    // Every member of LaneBlock is a row of kLaneBlock doubles.
    static_assert(sizeof(LaneBlock<D>) % sizeof(lb.dist2) == 0);
    constexpr std::size_t kRows = sizeof(LaneBlock<D>) / sizeof(lb.dist2);
    auto* rows = reinterpret_cast<double(*)[kLaneBlock]>(&lb);
    for (int l = n; l < ((n + 7) & ~7); ++l) {
        for (std::size_t r = 0; r < kRows; ++r) rows[r][l] = rows[r][n - 1];
    }
}

/// Writes lanes [0, n) back: each pair's history and j-side slots, and its force and torque on
/// i added to i's partial total in pair order (as touchingPair does).
template <int D>
void scatterLanes(const PairColumns<D>& k, const SubBlock<D>& b, int t0, int n,
                  const LaneBlock<D>& lb) noexcept {
    for (int l = 0; l < n; ++l) {
        const std::int32_t c = b.touching[t0 + l];
        const std::int32_t i = k.i[c];
        ContactHistory<D>& h = k.history[c];
        fromLane(lb.shearForce, l, h.shearForce);
        fromLane(lb.rollingMoment, l, h.rollingMoment);
        h.referenceOverlap = lb.referenceOverlap[l];
        Vec<D> f;
        for (int a = 0; a < D; ++a) f[a] = lb.forceOnJ[a][l];
        Spin<D> ti;
        Spin<D> tj;
        fromLane(lb.torqueOnI, l, ti);
        fromLane(lb.torqueOnJ, l, tj);
        k.forceOnJ[c] = f;
        k.torqueOnJ[c] = tj;
        k.force[i] -= f;
        k.torque[i] += ti;
    }
}

/// The touching pairs of `b` through the lane kernel, kLaneBlock at a time.
template <int D, class Law, bool kFixed>
void touchingLanes(const PairColumns<D>& k, const MaterialTable& mt, const LaneUniform& u,
                   LaneKernelFn<D> kernel, double dt, const SubBlock<D>& b,
                   LaneBlock<D>& lb) noexcept {
    const LaneKernelKind kind{std::is_same_v<Law, RollingResistanceLaw<D>>, kFixed};
    for (int t0 = 0; t0 < b.nTouching; t0 += kLaneBlock) {
        const int n = std::min(kLaneBlock, b.nTouching - t0);
        gatherLanes<D, Law, kFixed>(k, mt, b, t0, n, lb);
        kernel(lb, n, u, kind, dt);
        scatterLanes(k, b, t0, n, lb);
    }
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
[[gnu::flatten]] void pairChunk(WorldState<D>& w, LaneKernelFn<D> lanes, std::size_t begin,
                                std::size_t end) {
    const PairColumns<D> k = pairColumns(w);
    const MaterialTable& mt = w.materials;
    const ContactSprings fixed =
        kFixed ? Law::springs(mt.contact[0], 0.0, 0.0, 0.0, 0.0) : ContactSprings{};
    const double dt = w.timeStep;
    const bool bonds = w.bonds.size() > 0;
    const LaneUniform uniform = kFixed ? laneUniform(fixed, mt.contact[0]) : LaneUniform{};
    for (std::size_t p = begin; p < end; ++p) {
        k.force[p] = Vec<D>::Zero();
        k.torque[p] = zeroSpin<D>();
    }
    SubBlock<D> b;
    LaneBlock<D> lb;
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
        if (lanes != nullptr) {
            touchingLanes<D, Law, kFixed>(k, mt, uniform, lanes, dt, b, lb);
            continue;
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
    const LaneKernelFn<D> lanes = laneKernelFor<D, Law>();
    exec.forRange(w.active.count(), kFirstBodyGrain, [&](std::size_t begin, std::size_t end) {
        w.active.forEachRun(begin, end,
                            [&](std::size_t b, std::size_t e) { chunk(w, lanes, b, e); });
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
