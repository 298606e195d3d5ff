#include "core/integrate/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/bonds/parallel_bond_law.hpp"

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

}  // namespace

template <int D>
CriticalStep estimateCriticalStep(const WorldState<D>& w) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    const std::size_t n = ps.size();
    std::vector<Row> rows(n);
    double betaMax = 0.0;
    const bool rolling = w.settings.contactModel == ContactModel::kRollingResistance;
    auto transNorm = [&](std::int32_t p) { return std::sqrt(ps.invMass[p]); };
    auto shearNorm = [&](std::int32_t p, double arm) {
        return std::sqrt(ps.invMass[p] + arm * arm * ps.invInertia[p]);
    };
    auto rotNorm = [&](std::int32_t p) { return std::sqrt(ps.invInertia[p]); };

    for (std::size_t c = 0; c < pl.size(); ++c) {
        const std::int32_t i = pl.i[c];
        const std::int32_t j = pl.j[c];
        const double ri = ps.radius[i];
        const double rj = ps.radius[j];
        if (pl.bond[c] >= 0) {
            const BondParams& bp = w.materials.bond[w.bonds.param[pl.bond[c]]];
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
            continue;
        }
        const double gap = (ps.position[j] - ps.position[i]).norm() - (ri + rj);
        if (gap > kAnticipation * (ri + rj)) continue;
        const ContactParams& p = w.materials.pair(ps.material[i], ps.material[j]);
        const ContactSprings s = resolveSprings<D>(p, ri, rj, ps.invMass[i], ps.invMass[j]);
        const double rbar = ri * rj / (ri + rj);
        const double kr = rolling ? s.ks * rbar * rbar : 0.0;
        const double invSum = ps.invMass[i] + ps.invMass[j];
        betaMax = std::max({betaMax, dampingRatio(s.cn, s.kn, invSum), dampingRatio(s.cs, s.ks, invSum)});
        for (int side = 0; side < 2; ++side) {
            const std::int32_t a = side == 0 ? i : j, b = side == 0 ? j : i;
            const double ra = side == 0 ? ri : rj, rb = side == 0 ? rj : ri;
            spring(rows[a], s.kn, transNorm(a), transNorm(b), "normal");
            spring(rows[a], s.ks, shearNorm(a, ra), shearNorm(b, rb), "shear/rotation");
            if (kr > 0.0) spring(rows[a], kr, rotNorm(a), rotNorm(b), "rolling");
        }
    }
    const auto& wp = w.wallPairs;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < wp.size(); ++c) {
        const std::int32_t p = wp.particle[c];
        const WallSpec<D>& wall = w.walls.spec[wp.wall[c]];
        const double r = ps.radius[p];
        const double gap = (ps.position[p] - wall.point).dot(wall.normal) - r;
        if (gap > kAnticipation * r) continue;
        const ContactParams& prm = w.materials.pair(ps.material[p], wall.material);
        const ContactSprings s = resolveSprings<D>(prm, r, kInf, ps.invMass[p], 0.0);
        betaMax = std::max({betaMax, dampingRatio(s.cn, s.kn, ps.invMass[p]),
                            dampingRatio(s.cs, s.ks, ps.invMass[p])});
        spring(rows[p], s.kn, transNorm(p), 0.0, "wall normal");
        spring(rows[p], s.ks, shearNorm(p, r), 0.0, "wall shear/rotation");
        if (rolling) spring(rows[p], s.ks * r * r, rotNorm(p), 0.0, "wall rolling");
    }
    CriticalStep out{std::numeric_limits<double>::infinity(), -1, betaMax, ""};
    double omega2 = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
        if (rows[p].sum > omega2) {
            omega2 = rows[p].sum;
            out.particle = static_cast<std::int32_t>(p);
            out.bindingSpring = rows[p].kind;
        }
    }
    if (omega2 > 0.0) {
        out.timeStep = 2.0 / std::sqrt(omega2) * (std::sqrt(1.0 + betaMax * betaMax) - betaMax);
    }
    return out;
}

template CriticalStep estimateCriticalStep<2>(const WorldState<2>&);
template CriticalStep estimateCriticalStep<3>(const WorldState<3>&);

}  // namespace rhizo
