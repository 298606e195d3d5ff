#pragma once
/// The lane kernels of the SIMD contact path (contact_simd.hpp), written once over a lane type
/// `T` (T::V: W doubles, T::M: W 64-bit masks, T::sqrt, T::splat) with GCC's vector extensions.
/// Included only by the per-ISA translation units, each inside its own namespace RHIZO_SIMD_NS so
/// that no symbol is shared between them or with the rest of the library.
///
/// Every line mirrors a line of linear_law.hpp / rolling_resistance_law.hpp / contact_geometry.hpp
/// in the same order of operations (their Eigen 3-sums and dots are (a0 + a1) + a2, Eigen's
/// unrolled order for 3-vectors; a scalar times a vector multiplies each component); each `if` is a
/// blend of both sides with the scalar test as the mask, so NaN lanes take the scalar's side.

#include "core/contact/contact_simd.hpp"

#ifndef RHIZO_SIMD_NS
#error "contact_simd_kernel.hpp is included by the per-ISA kernel files only"
#endif

namespace rhizo::RHIZO_SIMD_NS {

template <class T>
struct Lanes {
    using V = typename T::V;
    using M = typename T::M;
    static constexpr int W = T::W;

    static V load(const double* p) noexcept { return *reinterpret_cast<const V*>(p); }
    static void store(double* p, V v) noexcept { *reinterpret_cast<V*>(p) = v; }
    static V splat(double x) noexcept { return T::splat(x); }  // keeps −0 (V{} + x would not)
    static M bits(V x) noexcept { return __builtin_bit_cast(M, x); }
    static V fromBits(M x) noexcept { return __builtin_bit_cast(V, x); }
    static V select(M m, V a, V b) noexcept { return m ? a : b; }
    static V zero() noexcept { return V{}; }
    /// std::fabs: the sign bit cleared.
    static V fabs(V x) noexcept { return fromBits(bits(x) & ~bits(splat(-0.0))); }
    /// std::copysign(mag, sgn).
    static V copysign(V mag, V sgn) noexcept {
        const M s = bits(splat(-0.0));
        return fromBits((bits(mag) & ~s) | (bits(sgn) & s));
    }
};

/// The springs and parameters of W lanes: loaded per pair or broadcast.
template <class T>
struct LaneParams {
    typename T::V kn, ks, cn, cs, friction, rollingFriction;
    typename T::M noTension, dashpotSliding;
};

template <class T, int D, bool kUniform>
inline LaneParams<T> loadParams(const LaneBlock<D>& b, int t, const LaneUniform& u) noexcept {
    using L = Lanes<T>;
    using M = typename T::M;
    LaneParams<T> p;
    if constexpr (kUniform) {
        p.kn = L::splat(u.kn);
        p.ks = L::splat(u.ks);
        p.cn = L::splat(u.cn);
        p.cs = L::splat(u.cs);
        p.friction = L::splat(u.friction);
        p.rollingFriction = L::splat(u.rollingFriction);
        p.noTension = M{} - static_cast<long long>(u.noTension);
        p.dashpotSliding = M{} - static_cast<long long>(u.dashpotSliding);
    } else {
        p.kn = L::load(b.kn + t);
        p.ks = L::load(b.ks + t);
        p.cn = L::load(b.cn + t);
        p.cs = L::load(b.cs + t);
        p.friction = L::load(b.friction + t);
        p.rollingFriction = L::load(b.rollingFriction + t);
        p.noTension = L::load(b.noTension + t) != 0.0;
        p.dashpotSliding = L::load(b.dashpotSliding + t) != 0.0;
    }
    return p;
}

/// rotateIntoPlane (contact_geometry.hpp) on W lanes: `s` is rotated in place.
template <class T>
[[gnu::always_inline]] inline void rotateIntoPlane(typename T::V s[3],
                                                   const typename T::V n[3]) noexcept {
    using L = Lanes<T>;
    using V = typename T::V;
    const V before2 = (s[0] * s[0] + s[1] * s[1]) + s[2] * s[2];
    const V dot = (s[0] * n[0] + s[1] * n[1]) + s[2] * n[2];
    V projected[3];
    for (int a = 0; a < 3; ++a) projected[a] = s[a] - dot * n[a];
    const V after2 =
        (projected[0] * projected[0] + projected[1] * projected[1]) + projected[2] * projected[2];
    const V scale = T::sqrt(before2 / after2);
    for (int a = 0; a < 3; ++a) {
        const V rotated = L::select(after2 == 0.0, L::zero(), projected[a] * scale);
        s[a] = L::select(before2 == 0.0, s[a], rotated);
    }
}

/// The 3D kernel on lanes [t, t + W).
template <class T, bool kRolling, bool kUniform>
[[gnu::always_inline]] inline void lanes3(LaneBlock<3>& b, int t, const LaneUniform& u,
                                          double dt) noexcept {
    using L = Lanes<T>;
    using V = typename T::V;
    using M = typename T::M;
    const LaneParams<T> p = loadParams<T, 3, kUniform>(b, t, u);
    const V dtv = L::splat(dt);
    // ballBallFrame
    const V ri = L::load(b.radiusI + t);
    const V rj = L::load(b.radiusJ + t);
    const V dist = T::sqrt(L::load(b.dist2 + t));
    V n[3];
    for (int a = 0; a < 3; ++a) n[a] = L::load(b.offset[a] + t) / dist;
    const V geomOverlap = ri + rj - dist;
    const V armI = ri - 0.5 * geomOverlap;
    const V armJ = rj - 0.5 * geomOverlap;
    // relativeMotion: (vj + wj × leverJ) − (vi + wi × leverI), leverI = armI·n̂, leverJ = −armJ·n̂
    V wi[3], wj[3], lI[3], lJ[3], rv[3], rs[3];
    for (int a = 0; a < 3; ++a) {
        wi[a] = L::load(b.spinI[a] + t);
        wj[a] = L::load(b.spinJ[a] + t);
        lI[a] = armI * n[a];
        lJ[a] = -armJ * n[a];
    }
    for (int a = 0; a < 3; ++a) {
        const int a1 = (a + 1) % 3;
        const int a2 = (a + 2) % 3;
        const V cj = wj[a1] * lJ[a2] - wj[a2] * lJ[a1];
        const V ci = wi[a1] * lI[a2] - wi[a2] * lI[a1];
        rv[a] = (L::load(b.velocityJ[a] + t) + cj) - (L::load(b.velocityI[a] + t) + ci);
        rs[a] = wj[a] - wi[a];
    }
    // LinearLaw::parts
    const V ref = L::load(b.referenceOverlap + t);
    const V overlap = geomOverlap - ref;
    const M apart = overlap <= 0.0;
    const V fnSpring = p.kn * overlap;
    const V vn = (rv[0] * n[0] + rv[1] * n[1]) + rv[2] * n[2];
    V fn = fnSpring - p.cn * vn;
    fn = L::select(p.noTension & ~(fn > 0.0), L::zero(), fn);
    const V limit = p.friction * fnSpring;
    V vt[3], fs[3];
    for (int a = 0; a < 3; ++a) {
        vt[a] = rv[a] - vn * n[a];
        fs[a] = L::load(b.shearForce[a] + t);
    }
    rotateIntoPlane<T>(fs, n);
    const V ksdt = p.ks * dtv;
    for (int a = 0; a < 3; ++a) fs[a] = fs[a] - ksdt * vt[a];
    const V mag2 = (fs[0] * fs[0] + fs[1] * fs[1]) + fs[2] * fs[2];
    const M sliding = mag2 > limit * limit;
    const V clip = limit / T::sqrt(mag2);
    for (int a = 0; a < 3; ++a) fs[a] = L::select(sliding, fs[a] * clip, fs[a]);
    const V cs = L::select(sliding & ~p.dashpotSliding, L::zero(), p.cs);
    V shear[3], ti[3], tj[3];
    for (int a = 0; a < 3; ++a) shear[a] = fs[a] - cs * vt[a];
    for (int a = 0; a < 3; ++a) {  // shearTorques: n̂ × F_s
        const int a1 = (a + 1) % 3;
        const int a2 = (a + 2) % 3;
        const V nxf = n[a1] * shear[a2] - n[a2] * shear[a1];
        ti[a] = -armI * nxf;
        tj[a] = -armJ * nxf;
    }
    V mr[3];
    for (int a = 0; a < 3; ++a) mr[a] = L::load(b.rollingMoment[a] + t);
    if constexpr (kRolling) {  // RollingResistanceLaw::addRolling
        const V effR = ri * rj / (ri + rj);
        const V kr = p.ks * effR * effR;
        const V rlimit = p.rollingFriction * effR * fnSpring;
        const V rsn = (rs[0] * n[0] + rs[1] * n[1]) + rs[2] * n[2];
        rotateIntoPlane<T>(mr, n);
        const V krdt = kr * dtv;
        for (int a = 0; a < 3; ++a) mr[a] = mr[a] - krdt * (rs[a] - rsn * n[a]);
        const V rmag2 = (mr[0] * mr[0] + mr[1] * mr[1]) + mr[2] * mr[2];
        const M rolling = rmag2 > rlimit * rlimit;
        const V rclip = rlimit / T::sqrt(rmag2);
        for (int a = 0; a < 3; ++a) {
            mr[a] = L::select(rolling, mr[a] * rclip, mr[a]);
            ti[a] = ti[a] - mr[a];
            tj[a] = tj[a] + mr[a];
        }
    }
    for (int a = 0; a < 3; ++a) {  // apart lanes: no force, history reset but for δ_ref
        L::store(b.shearForce[a] + t, L::select(apart, L::zero(), fs[a]));
        L::store(b.rollingMoment[a] + t, L::select(apart, L::zero(), mr[a]));
        L::store(b.forceOnJ[a] + t, L::select(apart, L::zero(), fn * n[a] + shear[a]));
        L::store(b.torqueOnI[a] + t, L::select(apart, L::zero(), ti[a]));
        L::store(b.torqueOnJ[a] + t, L::select(apart, L::zero(), tj[a]));
    }
}

/// The 2D kernel on lanes [t, t + W): spins, shear force and rolling moment are scalars,
/// t̂ = perp(n̂) = (−n_y, n_x).
template <class T, bool kRolling, bool kUniform>
[[gnu::always_inline]] inline void lanes2(LaneBlock<2>& b, int t, const LaneUniform& u,
                                          double dt) noexcept {
    using L = Lanes<T>;
    using V = typename T::V;
    using M = typename T::M;
    const LaneParams<T> p = loadParams<T, 2, kUniform>(b, t, u);
    const V dtv = L::splat(dt);
    const V ri = L::load(b.radiusI + t);
    const V rj = L::load(b.radiusJ + t);
    const V dist = T::sqrt(L::load(b.dist2 + t));
    const V nx = L::load(b.offset[0] + t) / dist;
    const V ny = L::load(b.offset[1] + t) / dist;
    const V geomOverlap = ri + rj - dist;
    const V armI = ri - 0.5 * geomOverlap;
    const V armJ = rj - 0.5 * geomOverlap;
    // relativeMotion; cross(w, r) = (−w·r_y, w·r_x)
    const V wi = L::load(b.spinI[0] + t);
    const V wj = L::load(b.spinJ[0] + t);
    const V lIx = armI * nx, lIy = armI * ny;
    const V lJx = -armJ * nx, lJy = -armJ * ny;
    const V rvx =
        (L::load(b.velocityJ[0] + t) + -wj * lJy) - (L::load(b.velocityI[0] + t) + -wi * lIy);
    const V rvy =
        (L::load(b.velocityJ[1] + t) + wj * lJx) - (L::load(b.velocityI[1] + t) + wi * lIx);
    const V rs = wj - wi;
    // LinearLaw::parts
    const V ref = L::load(b.referenceOverlap + t);
    const V overlap = geomOverlap - ref;
    const M apart = overlap <= 0.0;
    const V fnSpring = p.kn * overlap;
    const V vn = rvx * nx + rvy * ny;
    V fn = fnSpring - p.cn * vn;
    fn = L::select(p.noTension & ~(fn > 0.0), L::zero(), fn);
    const V limit = p.friction * fnSpring;
    const V tx = -ny;
    const V vt = rvx * tx + rvy * nx;
    V fs = L::load(b.shearForce[0] + t) - p.ks * vt * dtv;
    const M sliding = L::fabs(fs) > limit;
    fs = L::select(sliding, L::copysign(limit, fs), fs);
    const V cs = L::select(sliding & ~p.dashpotSliding, L::zero(), p.cs);
    const V shear = fs - cs * vt;
    V ti = -armI * shear;
    V tj = -armJ * shear;
    V mr = L::load(b.rollingMoment[0] + t);
    if constexpr (kRolling) {
        const V effR = ri * rj / (ri + rj);
        const V kr = p.ks * effR * effR;
        const V rlimit = p.rollingFriction * effR * fnSpring;
        mr = mr - kr * rs * dtv;
        mr = L::select(L::fabs(mr) > rlimit, L::copysign(rlimit, mr), mr);
        ti = ti - mr;
        tj = tj + mr;
    }
    L::store(b.shearForce[0] + t, L::select(apart, L::zero(), fs));
    L::store(b.rollingMoment[0] + t, L::select(apart, L::zero(), mr));
    L::store(b.forceOnJ[0] + t, L::select(apart, L::zero(), fn * nx + shear * tx));
    L::store(b.forceOnJ[1] + t, L::select(apart, L::zero(), fn * ny + shear * nx));
    L::store(b.torqueOnI[0] + t, L::select(apart, L::zero(), ti));
    L::store(b.torqueOnJ[0] + t, L::select(apart, L::zero(), tj));
}

template <class T, int D, bool kRolling, bool kUniform>
void laneLoop(LaneBlock<D>& b, int n, const LaneUniform& u, double dt) noexcept {
    for (int t = 0; t < n; t += T::W) {
        if constexpr (D == 3) {
            lanes3<T, kRolling, kUniform>(b, t, u, dt);
        } else {
            lanes2<T, kRolling, kUniform>(b, t, u, dt);
        }
    }
}

template <class T, int D>
void laneKernel(LaneBlock<D>& b, int n, const LaneUniform& u, LaneKernelKind kind,
                double dt) noexcept {
    if (kind.rolling) {
        if (kind.uniform) return laneLoop<T, D, true, true>(b, n, u, dt);
        return laneLoop<T, D, true, false>(b, n, u, dt);
    }
    if (kind.uniform) return laneLoop<T, D, false, true>(b, n, u, dt);
    laneLoop<T, D, false, false>(b, n, u, dt);
}

}  // namespace rhizo::RHIZO_SIMD_NS
