#pragma once
/// Measurements of a granular specimen (physics.md §5, §6): porosity, coordination number,
/// contact stress tensor and mean stress, unbalanced-force ratio, overlap statistics.
///
/// Conventions:
/// - The specimen box is the axis-aligned box of the world's walls (`wallBox`), or any box the
///   caller passes. In 2D "volume" is area × unit thickness (t = 1 m), so porosity is area-based.
/// - Stress is reported **compression positive** (the soil-mechanics sign, unlike the
///   tension-positive default of physics.md): σ_ab = (1/V) Σ_c f_a l_b over every particle pair
///   in contact (f the force on j, l = x_j − x_i the branch vector) and every particle–wall
///   contact (f the force on the particle, l from the contact point to the particle centre).
///   Mean stress p = tr(σ)/D [Pa].
/// - Unbalanced-force ratio (PFC's "mean ratio"): mean over free particles of |F_contact + m·g|
///   divided by the mean magnitude of the contact forces (pairs and walls) [-]. It uses the
///   forces of the last step, so call it after at least one step; 0 when nothing touches and
///   no net force acts.
///
/// Thread-safety: pure functions of a const state; serial loops in a fixed order (deterministic).
/// Cost: O(particles + pairs), about a millisecond per 10⁵ contacts.

#include <Eigen/Core>
#include <cstdint>

#include "core/world/world_state.hpp"

namespace rhizo {

/// An axis-aligned box [lo, hi] [m].
template <int D>
struct AxisBox {
    Vec<D> lo = Vec<D>::Zero();  ///< [m]
    Vec<D> hi = Vec<D>::Zero();  ///< [m]
    /// Volume [m³] (2D: area [m²] × 1 m).
    double volume() const noexcept { return (hi - lo).prod(); }
};

/// The box bounded by the world's axis-aligned walls at their current positions; an axis
/// without a wall on one side spans the particles' extent on that side.
template <int D>
AxisBox<D> wallBox(const WorldState<D>& w);

/// Solid volume inside `box` [m³]: every body's volume less the caps (2D: circular segments)
/// that stick out through the box faces (walls are penetrated by the contact overlaps).
template <int D>
double solidVolume(const WorldState<D>& w, const AxisBox<D>& box);

/// Porosity 1 − V_solid/V_box [-] (2D: area-based).
template <int D>
double porosity(const WorldState<D>& w, const AxisBox<D>& box);

/// Mean coordination number 2·N_c/N_p [-] over touching particle pairs (walls not counted).
template <int D>
double coordinationNumber(const WorldState<D>& w);

/// Contact stress tensor [Pa], compression positive (see the file comment).
template <int D>
Eigen::Matrix<double, D, D> stressTensor(const WorldState<D>& w, const AxisBox<D>& box);

/// p = tr(σ)/D [Pa], compression positive.
template <int D>
double meanStress(const WorldState<D>& w, const AxisBox<D>& box);

/// Mean |unbalanced force| / mean |contact force| [-] of the last step.
template <int D>
double unbalancedForceRatio(const WorldState<D>& w);

/// Everything above at once (one pass over the contacts).
struct SoilMetrics {
    double porosity = 0.0;          ///< [-]
    double coordination = 0.0;      ///< 2·N_c/N_p [-]
    double meanStress = 0.0;        ///< [Pa], compression positive
    double unbalancedRatio = 0.0;   ///< [-]
    double meanOverlapRatio = 0.0;  ///< mean δ/min(Ri, Rj) over touching pairs [-]
    double maxOverlapRatio = 0.0;   ///< largest δ/min(Ri, Rj) over touching pairs [-]
    std::int64_t contacts = 0;      ///< touching particle pairs
    std::int64_t wallContacts = 0;  ///< touching particle–wall pairs
};

template <int D>
SoilMetrics measureSoil(const WorldState<D>& w, const AxisBox<D>& box);

}  // namespace rhizo
