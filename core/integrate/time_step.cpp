#include "core/integrate/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/bonds/parallel_bond_law.hpp"
#include "core/contact/contact_law.hpp"

namespace rhizo {

namespace {

/// Per-body accumulators: Gershgorin row sum, and the largest term with its kind.
struct Row {
    double sum = 0.0;
    double biggest = 0.0;
    const char* kind = "";
};

void add(Row& row, double term, const char* kind) {
    row.sum += term;
    if (term > row.biggest) {
        row.biggest = term;
        row.kind = kind;
    }
}

/// Adds spring k with body norms up (this body) and uq (partner) to this body's row.
void spring(Row& row, double k, double up, double uq, const char* kind) {
    if (up > 0.0) add(row, k * up * (up + uq), kind);
}

double dampingRatio(double c, double k, double invMassSum) {
    if (c <= 0.0 || k <= 0.0 || invMassSum <= 0.0) return 0.0;
    return c / (2.0 * std::sqrt(k / invMassSum));
}

/// The Gershgorin row of one body at a time, and the largest damping ratio, summed over the
/// springs. Only free bodies have a row (a frozen or prescribed body's norms are 0, so every term
/// of its row is 0), and only springs with a free body can raise the damping ratio (otherwise the
/// mass sum is 0): visiting each free body's pairs in pair order (CSR tables: as second body,
/// then as first body, then its wall pairs) adds the terms of each row in the order a pass over
/// all pairs would, so the estimate costs O(free bodies and their contacts), not O(bodies).
template <int D>
struct Bound {
    const WorldState<D>& w;
    double betaMax = 0.0;

    double transNorm(std::int32_t p) const { return std::sqrt(w.particles.invMass[p]); }
    double shearNorm(std::int32_t p, double arm) const {
        return std::sqrt(w.particles.invMass[p] + arm * arm * w.particles.invInertia[p]);
    }
    double rotNorm(std::int32_t p) const { return std::sqrt(w.particles.invInertia[p]); }

    /// Body p's terms of bonded pair c.
    void bond(Row& row, std::int32_t p, std::size_t c) const {
        const auto& ps = w.particles;
        const std::int32_t i = w.pairs.i[c], j = w.pairs.j[c];
        const double ri = ps.radius[i], rj = ps.radius[j];
        const BondParams& bp = w.materials.bond[w.bonds.param[w.pairs.bond[c]]];
        const BondSection<D> s = bondSection<D>(bp, ri, rj);
        const double kn = s.kn * s.area, ks = s.ks * s.area;
        const double kb = s.kn * s.inertia, kt = s.ks * s.polar;
        const std::int32_t q = p == i ? j : i;
        const double rp = p == i ? ri : rj, rq = p == i ? rj : ri;
        spring(row, kn, transNorm(p), transNorm(q), "bond normal");
        spring(row, ks, shearNorm(p, rp), shearNorm(q, rq), "bond shear/rotation");
        spring(row, kb, rotNorm(p), rotNorm(q), "bond bending");
        if (D == 3) spring(row, kt, rotNorm(p), rotNorm(q), "bond twist");
    }

    /// Body a's terms of contact pair c as its law presents them, if it touches or nearly does.
    template <class Law>
    void contact(Row& row, std::int32_t a, std::size_t c) {
        const auto& ps = w.particles;
        const std::int32_t i = w.pairs.i[c], j = w.pairs.j[c];
        const double ri = ps.radius[i], rj = ps.radius[j];
        const double gap = (ps.position[j] - ps.position[i]).norm() - (ri + rj);
        if (gap > kAnticipation * (ri + rj)) return;
        const ContactParams& p = w.materials.pair(ps.material[i], ps.material[j]);
        const ContactSprings s = Law::springs(p, ri, rj, ps.invMass[i], ps.invMass[j]);
        const double rbar = ri * rj / (ri + rj);
        const BoundSprings b = Law::boundSprings(s, -gap, rbar);
        const double invSum = ps.invMass[i] + ps.invMass[j];
        betaMax =
            std::max({betaMax, dampingRatio(b.cn, b.kn, invSum), dampingRatio(b.cs, b.ks, invSum)});
        const std::int32_t o = a == i ? j : i;
        const double ra = a == i ? ri : rj, ro = a == i ? rj : ri;
        spring(row, b.kn, transNorm(a), transNorm(o), "normal");
        spring(row, b.ks, shearNorm(a, ra), shearNorm(o, ro), "shear/rotation");
        if (b.kr > 0.0) spring(row, b.kr, rotNorm(a), rotNorm(o), "rolling");
    }

    /// The springs of wall pair c, if it touches or nearly does.
    template <class Law>
    void wallContact(Row& row, std::size_t c) {
        const auto& ps = w.particles;
        const auto& wp = w.wallPairs;
        const std::int32_t p = wp.particle[c];
        const WallSpec<D>& wall = w.walls.spec[wp.wall[c]];
        const double r = ps.radius[p];
        const ContactGeometry<D> g = ballWallFrame<D>(ps.position[p], r, wall.point, wall.normal);
        if (-g.overlap > kAnticipation * r) return;
        const ContactParams& prm = w.materials.pair(ps.material[p], wall.material);
        const BoundSprings b =
            Law::boundSprings(wallSprings<Law>(prm, r, ps.invMass[p]), g.overlap, r);
        betaMax = std::max({betaMax, dampingRatio(b.cn, b.kn, ps.invMass[p]),
                            dampingRatio(b.cs, b.ks, ps.invMass[p])});
        spring(row, b.kn, transNorm(p), 0.0, "wall normal");
        spring(row, b.ks, shearNorm(p, r), 0.0, "wall shear/rotation");
        if (b.kr > 0.0) spring(row, b.kr, rotNorm(p), 0.0, "wall rolling");
    }

    template <class Law>
    void pair(Row& row, std::int32_t p, std::size_t c) {
        if (w.pairs.bond[c] >= 0) {
            bond(row, p, c);
        } else {
            contact<Law>(row, p, c);
        }
    }

    /// Body p's row. The tables may predate bodies added since the last build (no pairs yet).
    template <class Law>
    Row row(std::int32_t p) {
        Row row;
        const auto& pl = w.pairs;
        const auto& wp = w.wallPairs;
        if (static_cast<std::size_t>(p) + 1 < pl.iBegin.size()) {
            for (std::int32_t m = pl.jBegin[p]; m < pl.jBegin[p + 1]; ++m)
                pair<Law>(row, p, static_cast<std::size_t>(pl.jPairs[m]));
            for (std::int32_t c = pl.iBegin[p]; c < pl.iBegin[p + 1]; ++c)
                pair<Law>(row, p, static_cast<std::size_t>(c));
        }
        if (static_cast<std::size_t>(p) + 1 < wp.begin.size()) {
            for (std::int32_t c = wp.begin[p]; c < wp.begin[p + 1]; ++c)
                wallContact<Law>(row, static_cast<std::size_t>(c));
        }
        return row;
    }
};

/// Calls f(p) for every free body in increasing dense index: over the active set when it is
/// current (it holds every free body), over all bodies after a change the build has not seen.
template <int D, class F>
void forEachFree(const WorldState<D>& w, const F& f) {
    const Motion* const motion = w.particles.motion.data();
    auto visit = [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p)
            if (motion[p] == Motion::kFree) f(static_cast<std::int32_t>(p));
    };
    if (w.needRebuild || w.active.count() == 0) {
        visit(0, w.particles.size());
    } else {
        w.active.forEachRun(0, w.active.count(), visit);
    }
}

}  // namespace

template <int D>
CriticalStep estimateCriticalStep(const WorldState<D>& w) {
    Bound<D> bound{w};
    CriticalStep out{std::numeric_limits<double>::infinity(), -1, 0.0, ""};
    double omega2 = 0.0;
    withLaw<D>(w.settings.contactModel, [&]<class Law>(std::type_identity<Law>) {
        forEachFree(w, [&](std::int32_t p) {
            const Row row = bound.template row<Law>(p);
            if (row.sum > omega2) {
                omega2 = row.sum;
                out.particle = p;
                out.bindingSpring = row.kind;
            }
        });
    });
    out.maxDampingRatio = bound.betaMax;
    if (omega2 > 0.0) {
        const double beta = bound.betaMax;
        out.timeStep = 2.0 / std::sqrt(omega2) * (std::sqrt(1.0 + beta * beta) - beta);
    }
    return out;
}

template CriticalStep estimateCriticalStep<2>(const WorldState<2>&);
template CriticalStep estimateCriticalStep<3>(const WorldState<3>&);

}  // namespace rhizo
