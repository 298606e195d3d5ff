#pragma once
/// The phases of specimen preparation (internal to core/scenes; the method is described at the
/// top of specimen.cpp): a Preparation carries the World being prepared from one phase to the
/// next. Thread-safety: one driving thread per run.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/scenes/specimen/specimen.hpp"

namespace rhizo {

/// Largest specimen the preparation accepts [particles].
inline constexpr std::int64_t kMaxSpecimenParticles = 5'000'000;

/// Where a preparation stands between two control intervals: everything its loops carry from
/// one interval to the next (the checkpoint's preparation state, besides the radii).
struct PreparationState {
    enum Phase : std::uint8_t { kExpansion = 0, kEquilibrium = 1 };
    std::uint8_t phase = kExpansion;
    std::uint32_t level = 0;       ///< index into the friction factors
    double scale = 1.0;            ///< radius multiplier s [-]
    double scale0 = 1.0;           ///< s of the random placement [-]
    double windowStart = 0.0;      ///< s at the start of the jamming window [-]
    std::int64_t windowCount = 0;  ///< controls in the jamming window [-]
    std::int32_t settled = 0;      ///< consecutive controls in equilibrium [-]
};

template <int D>
struct Preparation {
    const SpecimenSpec<D>* spec;
    World<D> world;
    double preparationFriction = 0.0;  ///< μ when the target was reached [-]
    double massMin = 0.0;              ///< smallest final body mass [kg] (2D: per metre)
    double stiffnessMax = 0.0;         ///< largest normal stiffness a contact can have [N/m]
    const SpecimenControl* control = nullptr;  ///< hooks (may be empty), owned by the caller
    double fraction = 0.0;                     ///< progress reported last [0, 1]
    std::vector<double> radii;                 ///< final radii by stable id [m] (expansion)
    PreparationState prep;
};

/// Places the bodies at reduced scale and grows them to the target porosity (lowering friction
/// when the packing jams short of it); restores the soil's friction at the end.
template <int D>
Result<Preparation<D>> expandToPorosity(const SpecimenSpec<D>& spec,
                                        const SpecimenControl& control);

/// Generates the bodies layer by layer above the bed, each settled under gravity, then closes
/// the box with a servo lid at the preparation stress.
template <int D>
Result<Preparation<D>> depositLayers(const SpecimenSpec<D>& spec, const SpecimenControl& control);

/// Reports progress through the run's control (fraction kept non-decreasing).
template <int D>
void reportProgress(Preparation<D>& run, const char* phase, double fraction,
                    double unbalancedRatio);

/// The expansion loop from where `run.prep` stands (a fresh run or a resumed one) to s = 1;
/// restores the soil's friction at the end.
template <int D>
Status continueExpansion(Preparation<D>& run);

/// Final phase: gravity and confining servos on, cycles with local damping until the
/// unbalanced-force ratio is below the tolerance, then local damping off; checks the bed fills
/// the box and the porosity matches the target.
template <int D>
Status settle(Preparation<D>& run);
/// The equilibrium cycles and checks of `settle` from where `run.prep` stands (after the
/// gravity and servos were engaged).
template <int D>
Status continueSettle(Preparation<D>& run);

/// The preparation state of `run` as a versioned, checksummed buffer (specimen_checkpoint.cpp).
template <int D>
std::vector<std::byte> savePreparation(const Preparation<D>& run);
/// Reads a buffer of savePreparation into `run` (whose world is the checkpoint's, already
/// loaded); kDataLoss when corrupt or not of this world's step, kInvalidArgument when written
/// for another spec.
template <int D>
Status loadPreparation(std::span<const std::byte> bytes, Preparation<D>& run);
/// A run continued from a checkpoint pair of `control.checkpoint` (specimen_checkpoint.cpp).
template <int D>
Result<Preparation<D>> resumeRun(const SpecimenSpec<D>& spec, std::span<const std::byte> world,
                                 std::span<const std::byte> state, const SpecimenControl& control);
/// Calls the control's checkpoint hook at a safe point when it is due.
template <int D>
Status offerCheckpoint(Preparation<D>& run, const char* phase);

}  // namespace rhizo
