#include "core/scenes/growth/soil_response.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>

#include "core/observe/body_forces.hpp"

namespace rhizo {

namespace {

/// 1 for the materials the world had before growth (the soil), 0 for those added since.
template <int D>
std::vector<std::uint8_t> soilMaterials(const WorldState<D>& after, std::size_t soilCount) {
    std::vector<std::uint8_t> mask(after.materials.count(), 0);
    for (std::size_t m = 0; m < mask.size() && m < soilCount; ++m) mask[m] = 1;
    return mask;
}

template <int D>
Vec<D> upAxis(const WorldState<D>& w) {
    const Vec<D>& g = w.settings.gravity;
    if (g.norm() > 0.0) return -g / g.norm();
    Vec<D> up = Vec<D>::Zero();
    up[D - 1] = 1.0;
    return up;
}

template <int D>
double meanDiameter(const SoilSnapshot<D>& s) {
    double sum = 0.0;
    std::int64_t n = 0;
    for (const double r : s.radius) {
        if (r <= 0.0) continue;
        sum += 2.0 * r;
        ++n;
    }
    return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

/// Grid spacing: `wanted` (> 0), or d̄/10, coarsened so that the box holds ≤ kResponseMaxSamples
/// points.
template <int D>
double spacingFor(const AxisBox<D>& box, double grainDiameter, double wanted) {
    const double h = wanted > 0.0 ? wanted : grainDiameter / 10.0;
    const double coarsest =
        std::pow(box.volume() / static_cast<double>(kResponseMaxSamples), 1.0 / D);
    return std::max(h, coarsest);
}

/// wall layer, the four bands (clipped to start at r + d̄), the far field.
std::vector<ResponseBand> regionBands(double r, double d) {
    std::vector<ResponseBand> out{{r, r + d}};
    for (std::size_t k = 0; k + 1 < std::size(kResponseBandEdges); ++k) {
        const double outer = kResponseBandEdges[k + 1] * r;
        out.push_back({std::min(outer, std::max(kResponseBandEdges[k] * r, r + d)), outer});
    }
    out.push_back({kResponseBandEdges[std::size(kResponseBandEdges) - 1] * r,
                   std::numeric_limits<double>::infinity()});
    return out;
}

ResponseRegion region(const RegionResponse& r) {
    return {r, r.volume > 0.0 && r.porosityBefore > 0.0 && r.meanStressBefore > 0.0};
}

template <int D>
void measureHeave(const SoilSnapshot<D>& before, const SoilSnapshot<D>& after, const Vec<D>& up,
                  double d, SoilResponse<D>& out) {
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t id = 0; id < before.radius.size(); ++id) {
        if (before.radius[id] > 0.0)
            top = std::max(top, before.position[id].dot(up) + before.radius[id]);
    }
    double sum = 0.0;
    out.heaveMax = -std::numeric_limits<double>::infinity();
    for (std::size_t id = 0; id < before.radius.size() && id < after.radius.size(); ++id) {
        if (before.radius[id] <= 0.0 || after.radius[id] <= 0.0) continue;
        if (before.position[id].dot(up) + before.radius[id] < top - 0.5 * d) continue;
        const double rise = (after.position[id] - before.position[id]).dot(up);
        sum += rise;
        out.heaveMax = std::max(out.heaveMax, rise);
        ++out.topGrains;
    }
    out.heaveMean = out.topGrains > 0 ? sum / static_cast<double>(out.topGrains) : 0.0;
    if (out.topGrains == 0) out.heaveMax = 0.0;
}

/// Lateral area of the chain plus two end caps per root [m²] (2D: per metre of depth).
template <int D>
double rootArea(const std::vector<RootTrajectory<D>>& roots) {
    constexpr double pi = std::numbers::pi;
    double area = 0.0;
    for (const auto& t : roots) {
        for (std::size_t k = 1; k < t.positions.size(); ++k) {
            const double s = (t.positions[k] - t.positions[k - 1]).norm();
            area += D == 2 ? 2.0 * s : pi * (t.radii[k] + t.radii[k - 1]) * s;
        }
        for (const double r : {t.radii.front(), t.radii.back()}) {
            area += D == 2 ? pi * r : 2.0 * pi * r * r;
        }
    }
    return area;
}

/// Σ F_n of the soil on the root nodes (touching pairs, compression positive) [N] (2D: N/m):
/// the root's nodes as one set, loaded only by the particles of the soil's materials.
template <int D>
double rootContactForce(const WorldState<D>& w, const std::vector<RootTrajectory<D>>& roots,
                        std::size_t soilCount) {
    std::vector<ParticleId> nodes;
    for (const auto& t : roots) nodes.insert(nodes.end(), t.nodes.begin(), t.nodes.end());
    std::sort(nodes.begin(), nodes.end());  // a branch's trajectory repeats its parent's node
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    const BodySet root = BodySet::of(nodes);
    std::vector<ParticleId> grains;
    const auto& ps = w.particles;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (ps.material[p] < soilCount && !root.contains(ps.id[p])) grains.push_back(ps.id[p]);
    }
    const BodySet soil = BodySet::of(grains);
    return normalForceOnSet(w, root, &soil);
}

template <int D>
GrainDisplacements<D> grainDisplacements(const SoilSnapshot<D>& before,
                                         const SoilSnapshot<D>& after) {
    GrainDisplacements<D> g;
    for (std::size_t id = 0; id < before.radius.size() && id < after.radius.size(); ++id) {
        if (before.radius[id] <= 0.0 || after.radius[id] <= 0.0) continue;
        const Vec<D> u = after.position[id] - before.position[id];
        g.id.push_back(static_cast<ParticleId>(id));
        g.position.push_back(before.position[id]);
        g.displacement.push_back(u);
        g.magnitude.push_back(u.norm());
        g.radius.push_back(after.radius[id]);
    }
    return g;
}

template <int D>
double primaryRadius(const RootTrajectory<D>& t) {
    double r = 0.0;
    for (const double x : t.radii) r = std::max(r, x);
    return r;
}

}  // namespace

template <int D>
Result<SoilResponse<D>> measureSoilResponse(const WorldState<D>& before, const WorldState<D>& after,
                                            const std::vector<RootTrajectory<D>>& roots,
                                            const SoilResponseOptions& options) {
    if (roots.empty() || roots.front().positions.empty()) {
        return invalidArgument("soil response: no grown root to measure around");
    }
    const std::size_t soilCount = before.materials.count();
    const SoilSnapshot<D> s0 = takeSoilSnapshot(before, std::vector<std::uint8_t>(soilCount, 1));
    const SoilSnapshot<D> s1 = takeSoilSnapshot(after, soilMaterials(after, soilCount));
    SoilResponse<D> out;
    out.grainDiameter = meanDiameter(s0);
    if (out.grainDiameter <= 0.0) {
        return invalidArgument("soil response: the state before growth has no soil grain");
    }
    out.rootRadius = options.rootRadius > 0.0 ? options.rootRadius : primaryRadius(roots.front());
    if (!(out.rootRadius > 0.0)) {
        return invalidArgument("soil response: the primary root has no radius");
    }
    out.box = wallBox(before);
    out.box.lo += Vec<D>::Constant(out.grainDiameter);
    out.box.hi -= Vec<D>::Constant(out.grainDiameter);
    if (!((out.box.hi - out.box.lo).minCoeff() > 0.0)) {
        return invalidArgument(
            "soil response: the box inset by the mean grain diameter is empty (the specimen is "
            "under two grains across)");
    }
    out.sampleSpacing = spacingFor(out.box, out.grainDiameter, options.sampleSpacing);
    std::vector<std::vector<Vec<D>>> axes;
    for (const auto& t : roots) axes.push_back(t.positions);
    const auto measured = measureGrowthResponse<D>(
        s0, s1, axes, out.box, regionBands(out.rootRadius, out.grainDiameter), out.sampleSpacing);
    out.wallLayer = region(measured.front());
    for (std::size_t k = 1; k + 1 < measured.size(); ++k) out.bands.push_back(region(measured[k]));
    out.farField = region(measured.back());
    measureHeave(s0, s1, upAxis(before), out.grainDiameter, out);
    out.rootContactForce = rootContactForce(after, roots, soilCount);
    out.rootSurfaceArea = rootArea(roots);
    out.rootRadialStress =
        out.rootSurfaceArea > 0.0 ? out.rootContactForce / out.rootSurfaceArea : 0.0;
    out.displacement = grainDisplacements(s0, s1);
    return out;
}

template Result<SoilResponse<2>> measureSoilResponse<2>(const WorldState<2>&, const WorldState<2>&,
                                                        const std::vector<RootTrajectory<2>>&,
                                                        const SoilResponseOptions&);
template Result<SoilResponse<3>> measureSoilResponse<3>(const WorldState<3>&, const WorldState<3>&,
                                                        const std::vector<RootTrajectory<3>>&,
                                                        const SoilResponseOptions&);

}  // namespace rhizo
