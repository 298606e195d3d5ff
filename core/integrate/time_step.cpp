#include "core/integrate/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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

/// The Gershgorin rows of every body and the largest damping ratio, summed over the springs.
template <int D>
struct Bound {
    const WorldState<D>& w;
    std::vector<Row> rows;
    double betaMax = 0.0;

    double transNorm(std::int32_t p) const { return std::sqrt(w.particles.invMass[p]); }
    double shearNorm(std::int32_t p, double arm) const {
        return std::sqrt(w.particles.invMass[p] + arm * arm * w.particles.invInertia[p]);
    }
    double rotNorm(std::int32_t p) const { return std::sqrt(w.particles.invInertia[p]); }

    void bond(std::size_t c) {
        const auto& ps = w.particles;
        const std::int32_t i = w.pairs.i[c], j = w.pairs.j[c];
        const double ri = ps.radius[i], rj = ps.radius[j];
        const BondParams& bp = w.materials.bond[w.bonds.param[w.pairs.bond[c]]];
        const BondSection<D> s = bondSection<D>(bp, ri, rj);
        const double kn = s.kn * s.area, ks = s.ks * s.area;
        const double kb = s.kn * s.inertia, kt = s.ks * s.polar;
        for (int side = 0; side < 2; ++side) {
            const std::int32_t p = side == 0 ? i : j, q = side == 0 ? j : i;
            const double rp = side == 0 ? ri : rj, rq = side == 0 ? rj : ri;
            spring(rows[p], kn, transNorm(p), transNorm(q), "bond normal");
            spring(rows[p], ks, shearNorm(p, rp), shearNorm(q, rq), "bond shear/rotation");
            spring(rows[p], kb, rotNorm(p), rotNorm(q), "bond bending");
            if (D == 3) spring(rows[p], kt, rotNorm(p), rotNorm(q), "bond twist");
        }
    }

    /// The contact springs of pair c as its law presents them, if it touches or nearly does.
    template <class Law>
    void contact(std::size_t c) {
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
        for (int side = 0; side < 2; ++side) {
            const std::int32_t a = side == 0 ? i : j, o = side == 0 ? j : i;
            const double ra = side == 0 ? ri : rj, ro = side == 0 ? rj : ri;
            spring(rows[a], b.kn, transNorm(a), transNorm(o), "normal");
            spring(rows[a], b.ks, shearNorm(a, ra), shearNorm(o, ro), "shear/rotation");
            if (b.kr > 0.0) spring(rows[a], b.kr, rotNorm(a), rotNorm(o), "rolling");
        }
    }

    /// The springs of wall pair c, if it touches or nearly does.
    template <class Law>
    void wallContact(std::size_t c) {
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
        spring(rows[p], b.kn, transNorm(p), 0.0, "wall normal");
        spring(rows[p], b.ks, shearNorm(p, r), 0.0, "wall shear/rotation");
        if (b.kr > 0.0) spring(rows[p], b.kr, rotNorm(p), 0.0, "wall rolling");
    }

    template <class Law>
    void sum() {
        for (std::size_t c = 0; c < w.pairs.size(); ++c) {
            if (w.pairs.bond[c] >= 0) {
                bond(c);
            } else {
                contact<Law>(c);
            }
        }
        for (std::size_t c = 0; c < w.wallPairs.size(); ++c) wallContact<Law>(c);
    }
};

}  // namespace

template <int D>
CriticalStep estimateCriticalStep(const WorldState<D>& w) {
    Bound<D> bound{w, std::vector<Row>(w.particles.size())};
    withLaw<D>(w.settings.contactModel,
               [&]<class Law>(std::type_identity<Law>) { bound.template sum<Law>(); });
    CriticalStep out{std::numeric_limits<double>::infinity(), -1, bound.betaMax, ""};
    double omega2 = 0.0;
    for (std::size_t p = 0; p < bound.rows.size(); ++p) {
        if (bound.rows[p].sum > omega2) {
            omega2 = bound.rows[p].sum;
            out.particle = static_cast<std::int32_t>(p);
            out.bindingSpring = bound.rows[p].kind;
        }
    }
    if (omega2 > 0.0) {
        const double beta = bound.betaMax;
        out.timeStep = 2.0 / std::sqrt(omega2) * (std::sqrt(1.0 + beta * beta) - beta);
    }
    return out;
}

template CriticalStep estimateCriticalStep<2>(const WorldState<2>&);
template CriticalStep estimateCriticalStep<3>(const WorldState<3>&);

}  // namespace rhizo
