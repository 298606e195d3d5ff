#include "core/scenes/pullout/pullout_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/observe/soil_metrics.hpp"

namespace rhizo {

template <int D>
SoilState measureSoilState(const WorldState<D>& w, const BodySet& roots) {
    const auto& ps = w.particles;
    SoilState s;
    s.surface = -std::numeric_limits<double>::infinity();
    double diameterSum = 0.0;
    std::size_t grains = 0;
    MaterialId material = 0;
    // With dormant soil (Motion::kFrozen) the stress is measured over the free grains' box: the
    // frozen grains' mutual contacts are not listed (core/scenes/specimen/dormant_soil.hpp).
    bool frozen = false;
    AxisBox<D> active{Vec<D>::Constant(std::numeric_limits<double>::infinity()),
                      Vec<D>::Constant(-std::numeric_limits<double>::infinity())};
    for (std::size_t k = 0; k < ps.size(); ++k) {
        frozen = frozen || ps.motion[k] == Motion::kFrozen;
        if (ps.motion[k] != Motion::kFree || roots.contains(ps.id[k])) continue;
        active.lo = active.lo.cwiseMin(ps.position[k]);
        active.hi = active.hi.cwiseMax(ps.position[k]);
        s.surface = std::max(s.surface, ps.position[k][D - 1] + ps.radius[k]);
        diameterSum += 2.0 * ps.radius[k];
        if (grains == 0) material = ps.material[k];
        ++grains;
    }
    if (grains == 0) s.surface = 0.0;
    s.grainDiameter = grains > 0 ? diameterSum / static_cast<double>(grains) : 0.0;
    s.density = w.materials.density[material];
    AxisBox<D> box = wallBox(w);
    if (frozen && grains > 0) {
        box.lo = box.lo.cwiseMax(active.lo);
        box.hi = box.hi.cwiseMin(active.hi);
    }
    s.meanStress = meanStress(w, box);
    return s;
}

double initialStiffness(const std::vector<PulloutSample>& series, double peak) {
    // Slope of F = k·u (plus an offset) by least squares over the origin and the rising samples.
    double su = 0.0, sf = 0.0, suu = 0.0, suf = 0.0;
    double n = 1.0;  // the origin (0, 0)
    for (const PulloutSample& s : series) {
        su += s.displacement;
        sf += s.force;
        suu += s.displacement * s.displacement;
        suf += s.displacement * s.force;
        n += 1.0;
        if (s.force >= 0.5 * peak) break;
    }
    const double denom = n * suu - su * su;
    if (n < 2.0 || !(denom > 0.0)) return 0.0;
    return (n * suf - su * sf) / denom;
}

double residualForce(const std::vector<PulloutSample>& series) {
    if (series.empty()) return 0.0;
    const double from = 0.9 * series.back().displacement;
    double sum = 0.0;
    int count = 0;
    for (const PulloutSample& s : series) {
        if (s.displacement < from) continue;
        sum += s.force;
        ++count;
    }
    return sum / count;
}

double pullInertialNumber(double velocity, double rootDiameter, const SoilState& soil) {
    if (!(soil.meanStress > 0.0)) return std::numeric_limits<double>::infinity();
    return velocity / rootDiameter * soil.grainDiameter * std::sqrt(soil.density / soil.meanStress);
}

QuasiStaticVerdict quasiStaticVerdict(double boxNumber, double rootNumber, double shaftStressAtPeak,
                                      double limit) noexcept {
    if (!(boxNumber <= limit)) return QuasiStaticVerdict::kNotInTheBox;
    if (shaftStressAtPeak > 0.0 && !(rootNumber <= limit)) return QuasiStaticVerdict::kNotAtTheRoot;
    return QuasiStaticVerdict::kQuasiStatic;
}

template <int D>
PulloutEstimates pulloutEstimates(const WorldState<D>& w, const RootTrajectory<D>& root,
                                  const std::vector<std::int32_t>& segmentBonds,
                                  const SoilState& soil) {
    const auto& ps = w.particles;
    PulloutEstimates e;
    e.normalStress = soil.meanStress;
    const std::int32_t second = ps.indexOf(root.nodes[1]);
    e.friction = w.materials.pair(ps.material[second], 0).friction;
    e.interfaceShear = std::max(0.0, e.normalStress) * e.friction;
    double radiusSum = 0.0;
    int embeddedNodes = 0;
    for (std::size_t k = 0; k < root.nodes.size(); ++k) {
        const std::int32_t p = ps.indexOf(root.nodes[k]);
        if (ps.position[p][D - 1] < soil.surface) {
            radiusSum += ps.radius[p];
            ++embeddedNodes;
        }
        if (k == 0) continue;
        // The part of segment (k−1, k) below the surface.
        const Vec<D> a = ps.position[ps.indexOf(root.nodes[k - 1])];
        const Vec<D> b = ps.position[p];
        const double length = (b - a).norm();
        const double ya = a[D - 1] - soil.surface, yb = b[D - 1] - soil.surface;
        double below = 0.0;
        if (ya <= 0.0 && yb <= 0.0) {
            below = 1.0;
        } else if (ya < 0.0 || yb < 0.0) {
            below = std::min(ya, yb) / (std::min(ya, yb) - std::max(ya, yb));
        }
        e.embeddedLength += below * length;
    }
    e.diameter = embeddedNodes > 0 ? 2.0 * radiusSum / embeddedNodes
                                   : 2.0 * ps.radius[ps.indexOf(root.nodes[0])];
    e.breakCapacity = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < segmentBonds.size(); ++k) {
        const std::int32_t b = segmentBonds[k];
        if (b < 0) continue;
        const BondParams& bp = w.materials.bond[w.bonds.param[b]];
        const BondSection<D> s = bondSection<D>(bp, ps.radius[ps.indexOf(w.bonds.a[b])],
                                                ps.radius[ps.indexOf(w.bonds.b[b])]);
        e.breakCapacity = std::min(e.breakCapacity, bp.tensileStrength * s.area);
    }
    if (D == 2) {
        e.slipCapacity = 2.0 * e.embeddedLength * e.interfaceShear;
    } else {
        e.slipCapacity = M_PI * e.diameter * e.embeddedLength * e.interfaceShear;
    }
    const double lateralArea = rootLateralArea<D>(e);
    e.rootNormalStress =
        lateralArea > 0.0 ? normalForceOnSet(w, BodySet::of(root.nodes)) / lateralArea : 0.0;
    e.rootShaftNormalStress =
        lateralArea > 0.0 ? lateralNormalForceOnChain(w, root.nodes) / lateralArea : 0.0;
    e.rootInterfaceShear = std::max(0.0, e.rootNormalStress) * e.friction;
    e.rootSlipCapacity = lateralArea * e.rootInterfaceShear;
    e.criticalLength = e.slipCapacity > 0.0 ? e.embeddedLength * e.breakCapacity / e.slipCapacity
                                            : std::numeric_limits<double>::infinity();
    e.predicted =
        e.embeddedLength > e.criticalLength ? FailureMode::kBreakage : FailureMode::kSlidingOut;
    return e;
}

template SoilState measureSoilState<2>(const WorldState<2>&, const BodySet&);
template SoilState measureSoilState<3>(const WorldState<3>&, const BodySet&);
template PulloutEstimates pulloutEstimates<2>(const WorldState<2>&, const RootTrajectory<2>&,
                                              const std::vector<std::int32_t>&, const SoilState&);
template PulloutEstimates pulloutEstimates<3>(const WorldState<3>&, const RootTrajectory<3>&,
                                              const std::vector<std::int32_t>&, const SoilState&);

}  // namespace rhizo
