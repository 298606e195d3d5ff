#pragma once
/// The soil's response to a growth, as a growth job reports it (physics.md §6, last bullet; the
/// reference study's §3: porosity reduction ratio PRR, stress increase ratio SIR, heave, the
/// displacement contours of its Figure 3). Everything is measured against the soil before
/// growth (the specimen's final state): the same regions of space, the same grains by stable id.
///
/// Definitions (r the primary root's radius, d̄ the soil's mean grain diameter before growth):
/// - Soil: the bodies of the materials the world had before growth (ids below
///   `before.materials.count()`; GrowthRun::start registers the root materials after them).
///   Root nodes are the trajectories' nodes.
/// - Measurement box: the before-state's wall box (`wallBox`) inset by d̄ on every side, leaving
///   out the first grain layer against the walls, which is looser than the bulk.
/// - Regions: points whose distance to the nearest root axis polyline (all roots, after growth)
///   lies in a band, inside the measurement box (core/observe/growth_response.hpp measures them:
///   porosity by grid sampling, σ_m from the grains' contact stress shares, by centre).
///   - the wall layer [r, r + d̄): the first grain layer on the root, looser than the bulk for
///     the same geometric reason; reported apart and never part of a band;
///   - the bands [1, 2), [2, 4), [4, 8), [8, 16) × r, each starting no nearer than r + d̄ (so the
///     first band is empty when d̄ ≥ r);
///   - the far field [16 r, ∞).
///   A region is `measured` when it has volume in the box, pore space and stress before growth;
///   otherwise its ratios are not defined (the job leaves them out).
/// - PRR = (n₀ − n)/n₀ (> 0: compaction) and SIR = σ_m/σ_m0 (compression positive).
/// - Heave: the top grains are the soil grains whose top (centre + radius along the up axis û =
///   −ĝ, or the last axis without gravity) lay within d̄/2 of the highest grain top before
///   growth — the grains at the surface (under the lid if there is one), one layer deep. A grain's
///   heave is its displacement along û; heaveMean is their mean, heaveMax the largest (either may
///   be < 0: the surface settled). Top grains that left the soil (none does today) are skipped.
/// - Root radial stress: Σ F_n over the soil–root contacts (normal force of a touching pair,
///   compression positive; soil on any root node) divided by the roots' surface area: per
///   segment of length s with end radii r₁, r₂ the lateral area (2D: 2s per metre of depth; 3D:
///   π(r₁ + r₂)s), plus each root's two end caps (2D: π r; 3D: 2π r², a half disk/sphere each).
///   Overlap between roots and at branch points is not subtracted. 2D: Pa (N/m over m²/m).
/// - Displacement: per soil grain present before and after, by stable id: its position before,
///   the vector after − before and its magnitude.
///
/// Cost: the grid sampling holds at most kResponseMaxSamples points (the spacing is d̄/10 or
/// coarser), each tested against every root segment; O(samples × segments + particles + pairs):
/// ~4 s for 60,000 disks in a 0.6 m × 0.4 m box around a root of 100 segments (loaded machine).
/// Thread-safety: a pure function of const states, serial loops in a fixed order.

#include <cstdint>
#include <vector>

#include "core/observe/growth_response.hpp"
#include "core/scenes/growth/root_trajectory.hpp"
#include "core/world/world_state.hpp"

namespace rhizo {

/// Per soil grain, by ascending stable id (struct of arrays).
template <int D>
struct GrainDisplacements {
    std::vector<ParticleId> id;
    std::vector<Vec<D>> position;      ///< centre before growth [m]
    std::vector<Vec<D>> displacement;  ///< after − before [m]
    std::vector<double> magnitude;     ///< |displacement| [m]
    std::vector<double> radius;        ///< after growth [m]
    std::size_t size() const noexcept { return id.size(); }
};

/// One region's response and whether its ratios are defined.
struct ResponseRegion {
    RegionResponse response;  ///< band [m], porosities, stresses and ratios
    bool measured = false;    ///< volume > 0, n₀ > 0 and σ_m0 > 0
};

template <int D>
struct SoilResponse {
    double rootRadius = 0.0;            ///< r [m]
    double grainDiameter = 0.0;         ///< d̄ [m], the wall layer's thickness
    AxisBox<D> box;                     ///< measurement box [m]
    double sampleSpacing = 0.0;         ///< [m]
    ResponseRegion wallLayer;           ///< [r, r + d̄)
    std::vector<ResponseRegion> bands;  ///< [1, 2), [2, 4), [4, 8), [8, 16) × r, clipped
    ResponseRegion farField;            ///< [16 r, ∞)
    std::int64_t topGrains = 0;
    double heaveMean = 0.0;         ///< [m]
    double heaveMax = 0.0;          ///< [m]
    double rootContactForce = 0.0;  ///< Σ F_n soil on roots [N] (2D: N/m)
    double rootSurfaceArea = 0.0;   ///< [m²] (2D: m² per m of depth)
    double rootRadialStress = 0.0;  ///< rootContactForce / rootSurfaceArea [Pa]
    GrainDisplacements<D> displacement;
};

/// The band edges, in multiples of r, of SoilResponse::bands (before clipping to r + d̄).
inline constexpr double kResponseBandEdges[] = {1.0, 2.0, 4.0, 8.0, 16.0};
/// The largest number of grid samples the porosity measurement takes over the box.
inline constexpr std::int64_t kResponseMaxSamples = std::int64_t{1} << 22;

struct SoilResponseOptions {
    /// r [m]; ≤ 0: the primary root's (the first's) largest node radius.
    double rootRadius = 0.0;
    /// Grid spacing [m]; ≤ 0: d̄/10, coarsened to at most kResponseMaxSamples points.
    double sampleSpacing = 0.0;
};

/// The response of the soil in `after` to the roots `roots` (their trajectories in `after`),
/// against `before`, the state growth started from. kInvalidArgument when there is no root, no
/// soil grain before growth, or the measurement box is empty.
template <int D>
Result<SoilResponse<D>> measureSoilResponse(const WorldState<D>& before, const WorldState<D>& after,
                                            const std::vector<RootTrajectory<D>>& roots,
                                            const SoilResponseOptions& options = {});

}  // namespace rhizo
