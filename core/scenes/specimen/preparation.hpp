#pragma once
/// The phases of specimen preparation (internal to core/scenes; the method is described at the
/// top of specimen.cpp) as a machine of control intervals: a Preparation carries the World being
/// prepared from one interval and one phase to the next, so that prepareSpecimen, resumeSpecimen
/// and SpecimenRun drive the same code. Thread-safety: one driving thread per preparation.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/base/rng.hpp"
#include "core/scenes/specimen/specimen.hpp"

namespace rhizo {

/// Largest specimen the preparation accepts [particles].
inline constexpr std::int64_t kMaxSpecimenParticles = 5'000'000;

/// Where a preparation stands between two control intervals: everything its loops carry from
/// one interval to the next (the checkpoint's preparation state, besides the radii).
struct PreparationState {
    /// kExpansion and kEquilibrium are the phases with restart points (their values are those of
    /// the "RHZOSPEC" buffers); kDeposition is a layered deposition not yet run (its layers have
    /// no restart point, so it runs in one go); kDone: settled and checked.
    enum Phase : std::uint8_t { kExpansion = 0, kEquilibrium = 1, kDeposition = 2, kDone = 3 };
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
    /// Final radii by stable id [m]: of the expansion; of a deposition until its box is closed.
    std::vector<double> radii = {};
    PreparationState prep = {};
    Rng rng = Rng();  ///< the deposition's placement stream, continued from drawing the radii
    /// An extra progress hook for the intervals being run (SpecimenRun::advance), or null.
    const std::function<void(const SpecimenProgress&)>* sliceProgress = nullptr;
};

/// Places the bodies at reduced scale for the radius expansion (phase kExpansion, at its first
/// control interval), or builds the deposition's empty tall box (phase kDeposition).
template <int D>
Result<Preparation<D>> startPreparation(const SpecimenSpec<D>& spec,
                                        const SpecimenControl& control);

/// One step of the machine: one control interval of the expansion or of the equilibrium cycles
/// (with the phase changes at their ends: friction restored and gravity and servos engaged after
/// the expansion; the final checks after the equilibrium), or a whole deposition and the
/// engagement of the equilibrium cycles. kDone afterwards when the specimen is finished.
template <int D>
Status preparationInterval(Preparation<D>& run);

/// The measurements of the world as it is; wall time from `start`.
template <int D>
SpecimenSummary<D> summarizePreparation(const Preparation<D>& run,
                                        std::chrono::steady_clock::time_point start);

/// Reports progress through the run's control (fraction kept non-decreasing).
template <int D>
void reportProgress(Preparation<D>& run, const char* phase, double fraction,
                    double unbalancedRatio);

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
