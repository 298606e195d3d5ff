#include "core/bonds/bond_pass.hpp"

#include <atomic>

namespace rhizo {

namespace {

template <int D>
void recordBreaks(WorldState<D>& w) {
    auto& bs = w.bonds;
    auto& pl = w.pairs;
    const auto& ps = w.particles;
    for (std::size_t b = 0; b < bs.size(); ++b) {
        if (bs.breakNow[b] == BreakMode::kNone) continue;
        const std::int32_t ia = ps.indexOf(bs.a[b]);
        const std::int32_t ib = ps.indexOf(bs.b[b]);
        const ContactGeometry<D> g =
            ballBallGeometry<D>(ps.position[ia], ps.position[ib], ps.radius[ia], ps.radius[ib]);
        BondBreak<D> rec;
        rec.bond = static_cast<std::int32_t>(b);
        rec.a = bs.a[b];
        rec.b = bs.b[b];
        rec.step = w.step;
        rec.time = w.time;
        rec.position = ps.position[ia] + g.armI * g.normal;
        rec.mode = bs.breakNow[b];
        rec.normalForce = bs.history[b].normalForce;
        if constexpr (D == 2) {
            rec.shearForce = std::fabs(bs.history[b].shearForce);
        } else {
            rec.shearForce = bs.history[b].shearForce.norm();
        }
        rec.maxNormalStress = bs.maxNormalStress[b];
        rec.maxShearStress = bs.maxShearStress[b];
        bs.breaks.push_back(rec);
        bs.broken[b] = 1;
        bs.breakNow[b] = BreakMode::kNone;
        const std::int32_t c = bs.pair[b];
        bs.pair[b] = -1;
        pl.bond[c] = -1;
        pl.history[c] = ContactHistory<D>::zero();
        pl.history[c].referenceOverlap = std::fmax(0.0, g.overlap);
    }
}

}  // namespace

template <int D>
void computeBondForces(WorldState<D>& w, Exec& exec) {
    auto& bs = w.bonds;
    if (bs.size() == 0) return;
    const auto& ps = w.particles;
    auto& pl = w.pairs;
    const double dt = w.timeStep;
    bs.breakNow.resize(bs.size(), BreakMode::kNone);
    bs.maxNormalStress.resize(bs.size(), 0.0);
    bs.maxShearStress.resize(bs.size(), 0.0);
    bool anyBreak = false;
    exec.forRange(bs.size(), 1024, [&](std::size_t begin, std::size_t end) {
        bool local = false;
        for (std::size_t b = begin; b < end; ++b) {
            if (bs.broken[b]) continue;
            const std::int32_t ia = ps.indexOf(bs.a[b]);
            const std::int32_t ib = ps.indexOf(bs.b[b]);
            const ContactGeometry<D> g = ballBallGeometry<D>(ps.position[ia], ps.position[ib],
                                                             ps.radius[ia], ps.radius[ib]);
            const ContactMotion<D> m = relativeMotion<D>(g, ps.velocity[ia], ps.spin[ia],
                                                         ps.velocity[ib], ps.spin[ib]);
            const BondParams& p = w.materials.bond[bs.param[b]];
            const BondSection<D> s = bondSection<D>(p, ps.radius[ia], ps.radius[ib]);
            const BondResult<D> r = ParallelBondLaw<D>::evaluate(p, s, g, m, bs.history[b], dt);
            bs.breakNow[b] = r.broke;
            bs.maxNormalStress[b] = r.maxNormalStress;
            bs.maxShearStress[b] = r.maxShearStress;
            local |= r.broke != BreakMode::kNone;
            const std::int32_t c = bs.pair[b];
            if (pl.i[c] == ia) {
                pl.forceOnJ[c] = r.force.forceOnJ;
                pl.torqueOnI[c] = r.force.torqueOnI;
                pl.torqueOnJ[c] = r.force.torqueOnJ;
            } else {
                pl.forceOnJ[c] = -r.force.forceOnJ;
                pl.torqueOnI[c] = r.force.torqueOnJ;
                pl.torqueOnJ[c] = r.force.torqueOnI;
            }
        }
        if (local) {
            std::atomic_ref<bool>(anyBreak).store(true, std::memory_order_relaxed);
        }
    });
    if (anyBreak) recordBreaks(w);
}

template void computeBondForces<2>(WorldState<2>&, Exec&);
template void computeBondForces<3>(WorldState<3>&, Exec&);

}  // namespace rhizo
