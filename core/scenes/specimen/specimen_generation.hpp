#pragma once
/// Building blocks of specimen preparation (internal to core/scenes): drawing radii from a size
/// distribution and placing bodies at random without overlap. Deterministic for a given Rng
/// state. Thread-safety: pure functions of their arguments.

#include <vector>

#include "core/base/rng.hpp"
#include "core/base/status.hpp"
#include "core/math/vec.hpp"
#include "core/observe/soil_metrics.hpp"
#include "core/scenes/specimen/specimen.hpp"

namespace rhizo {

/// Radii [m] drawn from `sizes` (diameters uniform by number within a fraction, fractions
/// chosen with probability ∝ mass fraction / mean body volume) until their volume reaches
/// `solidVolume` [m³]; then all are scaled by one common factor (≈ 1 − 1/(N·D)) so the volume is
/// exactly `solidVolume`. Returns an empty list if `maxCount` would be exceeded.
template <int D>
std::vector<double> drawRadii(const SizeDistribution& sizes, double solidVolume,
                              std::size_t maxCount, Rng& rng);

/// Random sequential placement of bodies of radii `radii[k]·scale` inside `region` (each body
/// wholly inside), no two overlapping; larger bodies first. Positions in the order of `radii`.
/// kFailedPrecondition when a body finds no free spot in `attempts` tries.
template <int D>
Result<std::vector<Vec<D>>> placeWithoutOverlap(const std::vector<double>& radii, double scale,
                                                const AxisBox<D>& region, Rng& rng,
                                                int attempts = 4000);

}  // namespace rhizo
