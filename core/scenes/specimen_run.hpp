#pragma once
/// The phases of specimen preparation (internal to core/scenes; the method is described at the
/// top of specimen.cpp): a SpecimenRun carries the World being prepared from one phase to the
/// next. Thread-safety: one driving thread per run.

#include <cstdint>
#include <vector>

#include "core/scenes/specimen.hpp"

namespace rhizo {

/// Largest specimen the preparation accepts [particles].
inline constexpr std::int64_t kMaxSpecimenParticles = 5'000'000;

template <int D>
struct SpecimenRun {
    const SpecimenSpec<D>* spec;
    World<D> world;
    double preparationFriction = 0.0;  ///< μ when the target was reached [-]
    double massMin = 0.0;              ///< smallest final body mass [kg] (2D: per metre)
    double stiffnessMax = 0.0;         ///< largest normal stiffness a contact can have [N/m]
    const SpecimenControl* control = nullptr;  ///< hooks (may be empty), owned by the caller
    double fraction = 0.0;                     ///< progress reported last [0, 1]
};

/// Places the bodies at reduced scale and grows them to the target porosity (lowering friction
/// when the packing jams short of it); restores the soil's friction at the end.
template <int D>
Result<SpecimenRun<D>> expandToPorosity(const SpecimenSpec<D>& spec,
                                        const SpecimenControl& control);

/// Generates the bodies layer by layer above the bed, each settled under gravity, then closes
/// the box with a servo lid at the preparation stress.
template <int D>
Result<SpecimenRun<D>> depositLayers(const SpecimenSpec<D>& spec, const SpecimenControl& control);

/// Reports progress through the run's control (fraction kept non-decreasing).
template <int D>
void reportProgress(SpecimenRun<D>& run, const char* phase, double fraction,
                    double unbalancedRatio);

/// Final phase: gravity and confining servos on, cycles with local damping until the
/// unbalanced-force ratio is below the tolerance, then local damping off; checks the bed fills
/// the box and the porosity matches the target.
template <int D>
Status settle(SpecimenRun<D>& run);

}  // namespace rhizo
