#pragma once
/// Post-processing of a pullout (internal to core/scenes; definitions in pullout.hpp): curve
/// metrics, the soil state the analytic estimates and the inertial number use, and the
/// estimates themselves. Pure functions; serial and deterministic.

#include <cmath>
#include <vector>

#include "core/observe/body_forces.hpp"
#include "core/scenes/pullout/pullout.hpp"

namespace rhizo {

/// Soil quantities at the start of a pull or a shear.
struct SoilState {
    double surface = 0.0;  ///< highest grain top along axis D−1 [m]
    /// p [Pa], compression positive, in the wall box — or, when soil is dormant
    /// (Motion::kFrozen), in the part of it the free grains span.
    double meanStress = 0.0;
    double grainDiameter = 0.0;  ///< mean grain diameter [m]
    double density = 0.0;        ///< grain density [kg/m³]
};

/// Soil grains: free bodies that are not in `roots`.
template <int D>
SoilState measureSoilState(const WorldState<D>& w, const BodySet& roots);

/// Least-squares slope through the origin and the samples up to half the peak [N/m].
double initialStiffness(const std::vector<PulloutSample>& series, double peak);
/// Mean force of the samples in the last 10 % of the displacement reached [N].
double residualForce(const std::vector<PulloutSample>& series);
/// I = (v/d)·d_g·√(ρ_g/p) [-]; +inf without confining stress.
double pullInertialNumber(double velocity, double rootDiameter, const SoilState& soil);

/// `boxNumber` with the soil's mean stress, `rootNumber` with the stress on the shaft at the peak
/// (not checked when `shaftStressAtPeak` ≤ 0 [Pa]: then the peak is not the shaft's friction).
QuasiStaticVerdict quasiStaticVerdict(double boxNumber, double rootNumber, double shaftStressAtPeak,
                                      double limit) noexcept;

/// The embedded lateral area of the root the estimates describe [m²] (2D: 2L, m²/m; 3D: π d L),
/// over which the soil's normal load on the root gives σ_n,root.
template <int D>
double rootLateralArea(const PulloutEstimates& e) noexcept {
    return D == 2 ? 2.0 * e.embeddedLength : M_PI * e.diameter * e.embeddedLength;
}

/// The physics.md §7 estimates for `root` (see pullout.hpp).
template <int D>
PulloutEstimates pulloutEstimates(const WorldState<D>& w, const RootTrajectory<D>& root,
                                  const std::vector<std::int32_t>& segmentBonds,
                                  const SoilState& soil);

}  // namespace rhizo
