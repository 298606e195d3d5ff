#pragma once
/// The soil's response to root growth (physics.md §6): porosity reduction ratio (n₀ − n)/n₀ and
/// stress increase ratio σ_m/σ_m0 in bands around the root axis and in a far-field control
/// region, each against the same region of space before growth; and the soil displacement field
/// on a regular grid (for contour plots).
///
/// Method. A `SoilSnapshot` records, per stable id, each soil grain's position, solid volume and
/// its share of the contact stress, s_p = Σ_c F_n,c·a_p,c (normal force times the lever from the
/// centre to the contact point: the trace of Σ f⊗l, compression positive). A region is the set
/// of points whose distance to the nearest root axis polyline lies in [inner, outer), inside the
/// measurement box (pass the wall box inset away from wall effects). Porosity is measured by
/// sampling points on a grid: n = the fraction of a region's sample points that no grain covers
/// (exact in the limit of fine sampling, and insensitive to grains straddling the region's
/// boundary, unlike counting grains by centre). Stress: a grain belongs to a region by its
/// centre, σ_m = Σ s_p/(D·V).

#include <cstdint>
#include <vector>

#include "core/observe/soil_metrics.hpp"
#include "core/world/world_state.hpp"

namespace rhizo {

template <int D>
struct SoilSnapshot {
    std::vector<Vec<D>> position;     ///< by stable id [m]
    std::vector<double> volume;       ///< solid volume by id [m³] (2D: m² × 1 m); 0 if not soil
    std::vector<double> radius;       ///< by id [m]; 0 if not soil
    std::vector<double> stressShare;  ///< s_p by id [N·m], compression positive
};

/// Snapshot of the grains whose material is flagged in `soilMaterial` (by material id; missing
/// ids count as soil). Uses the contact forces of the last step.
template <int D>
SoilSnapshot<D> takeSoilSnapshot(const WorldState<D>& w,
                                 const std::vector<std::uint8_t>& soilMaterial);

struct ResponseBand {
    double inner;  ///< [m] from the root axis
    double outer;  ///< [m]; +inf for an open band
};

struct RegionResponse {
    double inner = 0.0, outer = 0.0;                       ///< band [m]
    double volume = 0.0;                                   ///< region volume [m³] (2D: m² × 1 m)
    std::int64_t grains = 0;                               ///< grains in the region after growth
    double porosityBefore = 0.0, porosityAfter = 0.0;      ///< [-]
    double porosityReductionRatio = 0.0;                   ///< (n₀ − n)/n₀ [-]
    double meanStressBefore = 0.0, meanStressAfter = 0.0;  ///< [Pa], compression positive
    double stressIncreaseRatio = 0.0;                      ///< σ_m/σ_m0 [-]
};

/// One response per band; bands may overlap (a point belongs to every band containing it). `axes` are the root polylines [m]; `sampleSpacing` [m] sets the grid
/// that measures region volumes.
template <int D>
std::vector<RegionResponse> measureGrowthResponse(const SoilSnapshot<D>& before,
                                                  const SoilSnapshot<D>& after,
                                                  const std::vector<std::vector<Vec<D>>>& axes,
                                                  const AxisBox<D>& box,
                                                  const std::vector<ResponseBand>& bands,
                                                  double sampleSpacing);

/// Mean soil displacement (after − before, by stable id) of the grains whose initial centre lies
/// in each cell of a regular grid over `box` with cells of `cell` [m]; cells without grains hold 0.
template <int D>
struct DisplacementField {
    Vec<D> lo = Vec<D>::Zero();        ///< grid origin [m]
    double cell = 0.0;                 ///< cell size [m]
    std::vector<std::int32_t> dims;    ///< cells per axis
    std::vector<Vec<D>> displacement;  ///< [m], x fastest
    std::vector<std::int32_t> grains;  ///< grains per cell
};

template <int D>
DisplacementField<D> displacementField(const SoilSnapshot<D>& before, const SoilSnapshot<D>& after,
                                       const AxisBox<D>& box, double cell);

}  // namespace rhizo
