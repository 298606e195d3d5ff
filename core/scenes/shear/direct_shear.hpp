#pragma once
/// Direct shear test (physics.md §7, DESIGN §4 ShearJob) on a specimen with or without roots.
///
/// The split box. Walls are infinite planes, so they cannot be split at a height; the box is
/// rebuilt in a new World from the specimen's bodies:
/// - the bottom wall and, in 3D, the two walls normal to axis 1 (parallel to the shear
///   direction) are the specimen's own planes, fixed;
/// - the top wall is the platen, a servo wall (ServoSettings) holding the normal stress σ_n on
///   the nominal horizontal area A (2D: the box width × 1 m); during the shear with a dead
///   load's integral added (PlatenLoad, direct_shear_layout.hpp);
/// - the two faces normal to the shear axis 0 are *frames* of prescribed bodies (disks, or
///   spheres on a square grid in 3D) of radius r_f, spaced r_f, just outside the specimen's old
///   side walls: below the split height the lower frame, fixed; above it the upper frame, which
///   reaches up to the platen and moves along +x at the shear velocity. Each frame has a shelf
///   along the plane, one row as long as maxDisplacement, outward of one face: the lower box's
///   at its far side (+x), under the part of the upper box that overhangs it; the upper box's
///   at its near side (−x), over the part of the lower box it has moved off. They are the rims
///   of a lab box; without them a 2D box lost 29 % of its grains by 12 mm of shear. The frame's contacts
///   with every material are those the specimen's walls had (smooth walls by default); frame
///   bodies do not touch each other (inert pair).
/// The platen does not move sideways, and it is frictionless by default, so the shear force is
/// the force the upper frame transmits: T = −(force the soil and roots exert on it)·x̂, read
/// from the pair slots every step (body_forces.hpp). Shear stress τ = T/A and normal stress
/// σ = platen force/A on the nominal area (the overlap of the halves shrinks by the horizontal
/// displacement; the ratio τ/σ is unaffected). Vertical displacement is the platen's rise.
///
/// What is not carried over to the new World: the contact history (shear springs restart at
/// zero) and the bond history (intact bonds are re-installed force-free at the current
/// geometry); a consolidation phase under the platen's servo, with local damping, lets the
/// specimen settle again before shearing. Broken bonds are not carried over. A prescribed body of
/// the specimen (a grown root's anchored base) is released, at rest: held in place it would stop
/// the soil the upper frame moves.
///
/// The platen servo is proportional (ServoSettings). While the box consolidates the scene adds
/// integral action by shifting the servo target with the mean stress error every 100 steps.
/// While it shears, the platen behaves as a loading cap of mass M under the dead load σ_n·A
/// (PlatenLoad): the servo's target carries the dead load's integral, so that the mean normal
/// stress over a sample is σ_n up to M·Δv/T however the soil dilates or collapses; the
/// proportional servo alone lagged every collapse of the top grains (up to 67 % off in a sample
/// of a 10-grain box).
///
/// Results (sampled every `sampleInterval` of horizontal displacement, each sample the mean of
/// the per-step values over its interval): shear stress and vertical displacement against
/// horizontal displacement, peak shear strength, residual strength (mean of the samples in the
/// last 10 % of the displacement), the largest deviation of the sampled normal stress from its
/// target, and for rooted specimens the roots crossing the shear plane and the Wu–Waldron
/// estimate Δc = k'·Σ σ̄_c·Ā / A with k' = 1.2 over the bonds that cross it (domain.md). The
/// reinforcement is the peak over that of the unrooted control (`reinforcement`).
///
/// Errors: bad specs → kInvalidArgument naming the field ("shear.normalStress = -1 Pa: must be
/// ≥ 0"); a blow-up → the world's kUnstable status (a caller stops a run between advance
/// calls, or through buildShearBox's stop hook: core/exec/exec.hpp). Determinism: the world's; the
/// scene control is serial.
///
/// Running in slices and resuming (ShearRun): `runDirectShear` is ShearRun::start + advance to
/// the end + result. A caller that checkpoints a shear in progress saves two buffers taken
/// between the same two steps — the box's world (World::saveCheckpoint) and the shear's state
/// (ShearRun::save: the spec, the box's frame sets, platen index, area and split height, the
/// curve so far, the running sums and the platen's integral action) — and resumes with
///   auto world = World<D>::loadCheckpoint(worldBytes, threads);   // any thread count
///   auto run = ShearRun<D>::load(shearBytes);
///   while (!run->finished()) run->advance(*world, slice);
/// which continues bit for bit as the uninterrupted shear (same series, same state hash).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/base/status.hpp"
#include "core/observe/body_forces.hpp"
#include "core/world/world.hpp"

namespace rhizo {

template <int D>
struct DirectShearSpec {
    /// Height of the shear plane [m] (axis D−1), strictly inside the specimen's wall box and at
    /// least one frame spacing from its bottom and top.
    double splitHeight = 0.0;
    double normalStress = 10e3;      ///< σ_n held by the platen [Pa], ≥ 0
    double shearVelocity = 0.02;     ///< upper frame speed [m/s], > 0
    double maxDisplacement = 0.004;  ///< horizontal displacement at the end [m], > 0
    double sampleInterval = 5e-5;    ///< [m], in (0, maxDisplacement]
    /// Frame body radius [m]; 0 = half the smallest body radius of the specimen.
    double frameRadius = 0.0;
    double platenFriction = 0.0;  ///< μ of the platen against every material [-], ≥ 0
    /// Mass of the dead load during shear [kg] (2D: kg/m), ≥ 0; 0 = automatic: the mass of the
    /// free bodies above the split height, raised if the platen on its contacts would oscillate
    /// at ω·Δt > 0.25 (PlatenLoad, platenMass in direct_shear_layout.hpp).
    double platenMass = 0.0;
    double servoRelaxation = 0.2;  ///< of the platen servo [-], (0, 1]
    /// Cap of the platen servo's speed [m/s], ≥ 0; 0 = the shear velocity while consolidating
    /// and 20 × the shear velocity while shearing (where the dead load, not the cap, must decide
    /// how fast the platen follows the soil).
    double servoMaxSpeed = 0.0;
    /// Consolidation before shear: at most this many steps, with local damping
    /// `consolidationDamping`, until the platen stress is within 1 % of σ_n at 5 checks in a row
    /// (the mean over each 200 steps).
    std::int64_t consolidationSteps = 50'000;
    double consolidationDamping = 0.5;   ///< Cundall α [-], in [0, 1)
    std::int64_t maxSteps = 20'000'000;  ///< step budget of the shear, ≥ 1
    int threads = 1;                     ///< of the new World, ≥ 1
};

/// The rebuilt World and what the scene needs to know about it. Frame ids are consecutive
/// after the specimen's ids, lower frame first.
template <int D>
struct ShearBox {
    World<D> world;
    BodySet lowerFrame;
    BodySet upperFrame;
    std::size_t platen = 0;               ///< wall index of the platen
    double area = 0.0;                    ///< nominal horizontal area A [m²] (2D: m per m)
    double splitHeight = 0.0;             ///< [m]
    std::int64_t consolidationSteps = 0;  ///< steps the consolidation took
};

struct ShearSample {
    double displacement;          ///< horizontal [m]
    double shearStress;           ///< τ [Pa]
    double normalStress;          ///< σ measured on the platen [Pa]
    double verticalDisplacement;  ///< platen rise since the start of shear [m] (dilation > 0)
    // Rooted specimens (an intact bond crosses the plane at the start; else all 0). Root
    // nodes: the bodies of intact bonds. Forces [N] (2D: N/m), means over the interval; along x
    // positive when they resist the shear, along axis D−1 positive when they pull the halves
    // together.
    /// The bonds' share: the force on the nodes that started above the plane from those that
    /// started below, through their bonds, negated.
    double bondShearForce;
    double bondNormalForce;
    /// All the roots carry across the plane: the force the grains of the upper half exert on the
    /// root nodes — the grains that have moved along x by more than half the upper frame's
    /// displacement, since a grain's height says little inside a shear band several grains
    /// thick; the roots take it from the upper half and hand it to the lower one through their
    /// bonds and their contacts with the other grains.
    double rootShearForce;
    double rootNormalForce;
    /// The roots' movement since the start of shear [m], at the end of the interval: the mean
    /// rise of the root nodes (axis D−1, up positive), and the interfacial slip — the mean over
    /// the nodes of their displacement less the mean displacement of the grains touching them,
    /// along the roots' axis at the start (their lowest node to their highest, unit: positive
    /// when the roots move up along it relative to the soil around them).
    double rootRise;
    double rootSlip;
};

/// Progress hook: called after every sample with it and the fraction of maxDisplacement done.
using ShearProgress = std::function<void(const ShearSample& sample, double fraction)>;

struct DirectShearResult {
    std::vector<ShearSample> series;
    double peakShear = 0.0;           ///< [Pa]
    double displacementAtPeak = 0.0;  ///< [m]
    double residualShear = 0.0;       ///< [Pa]
    double peakRatio = 0.0;           ///< peak / σ measured at the peak sample [-]
    double frictionAngle = 0.0;       ///< atan(peakRatio) [rad] (no cohesion)
    double normalStressError = 0.0;   ///< max |σ_sample − σ_n| / σ_n over the samples [-]
    std::int32_t crossingBonds = 0;   ///< intact bonds crossing the shear plane at the start
    double wuWaldron = 0.0;           ///< Δc = 1.2·Σ σ̄_c·Ā / A [Pa]
    double area = 0.0;                ///< nominal horizontal area A [m²] (2D: m per m)
    double platenMass = 0.0;          ///< M of the dead load [kg] (2D: kg/m)
    double boxWidth = 0.0;            ///< along the shear axis 0 [m]
    double boxHeight = 0.0;           ///< bottom to platen at the start [m]
    double largestGrain = 0.0;        ///< largest diameter of the unbonded free bodies [m]
    std::int64_t steps = 0;           ///< of the shear
    bool stepBudgetSpent = false;
};

/// Checks a spec against the specimen's wall box; kInvalidArgument names the field.
template <int D>
Status validateDirectShearSpec(const World<D>& specimen, const DirectShearSpec<D>& spec);

/// Rebuilds the specimen in the split box and consolidates it under the platen. `stop`, when
/// set, is polled before every consolidation step; once it returns true the build ends with
/// kCancelled (a job's cooperative cancellation or shutdown).
template <int D>
Result<ShearBox<D>> buildShearBox(const World<D>& specimen, const DirectShearSpec<D>& spec,
                                  const std::function<bool()>& stop = {});

template <int D>
struct ShearState;

/// A shear in progress, for callers that run it in slices (a job that checkpoints, reports
/// progress or yields between slices); see the file comment for the resume recipe.
/// Thread-safety: one ShearRun drives one world from one thread at a time.
template <int D>
class ShearRun {
  public:
    using Progress = ShearProgress;
    /// Validates the spec's numbers and the box (an upper frame and a platen), counts the bonds
    /// crossing the shear plane, and sets the upper frame moving at the shear velocity. The
    /// box's frame sets, platen, area and split height are copied into the run, so `advance`
    /// needs only the world (the box's, or one restored from a checkpoint of it).
    static Result<ShearRun> start(ShearBox<D>& box, const DirectShearSpec<D>& spec);
    /// Runs up to `steps` steps of shear; stops early at maxDisplacement or when the step budget
    /// is spent (then finished()). A world without the run's frame bodies or platen →
    /// kInvalidArgument ("shear.box: ..."); nothing runs then.
    Status advance(World<D>& world, std::int64_t steps, const ShearProgress& progress = {});
    bool finished() const noexcept;
    /// The result so far (the final one once finished()): peak, residual, ratio, stress error
    /// are computed from the samples taken so far.
    DirectShearResult result() const;
    /// The free bodies of `world` (this run's box) wholly outside the split box now [-]: below
    /// the plane beyond the lower box's faces, or above it beyond the upper box's faces where
    /// the shear has moved them. The shelves along the plane (buildShearBox) keep it 0 in a
    /// shear as long as maxDisplacement; a grain that is out no longer loads the box.
    std::int32_t escapedBodies(const World<D>& world) const;
    /// The run's complete state in a versioned, checksummed buffer (magic "RHZOSHER", format
    /// version kShearCheckpointVersion); a restart file for this build, not an exchange format.
    std::vector<std::byte> save() const;
    /// Restores a run saved by `save`; corrupt, truncated or wrong-version data → kDataLoss
    /// ("shear checkpoint: ...").
    static Result<ShearRun> load(std::span<const std::byte> bytes);

    ShearRun(ShearRun&&) noexcept;
    ShearRun& operator=(ShearRun&&) noexcept;
    ~ShearRun();

  private:
    explicit ShearRun(std::unique_ptr<ShearState<D>> state);
    std::unique_ptr<ShearState<D>> s_;
};

/// The format version ShearRun::save writes and ShearRun::load reads.
inline constexpr std::uint32_t kShearCheckpointVersion = 2;  ///< 2: the dead load (PlatenLoad)

/// Shears a consolidated box (built by buildShearBox, possibly restored from a checkpoint of
/// its world with the same frame sets): ShearRun::start, advance to the end, result. The box's
/// world is left at the end of the shear.
template <int D>
Result<DirectShearResult> runDirectShear(ShearBox<D>& box, const DirectShearSpec<D>& spec,
                                         const ShearProgress& progress = {});

/// Root reinforcement: peak of the rooted specimen less the peak of the control [Pa].
inline double reinforcement(const DirectShearResult& rooted, const DirectShearResult& control) {
    return rooted.peakShear - control.peakShear;
}

extern template Status validateDirectShearSpec<2>(const World<2>&, const DirectShearSpec<2>&);
extern template Status validateDirectShearSpec<3>(const World<3>&, const DirectShearSpec<3>&);
extern template Result<ShearBox<2>> buildShearBox<2>(const World<2>&, const DirectShearSpec<2>&,
                                                     const std::function<bool()>&);
extern template Result<ShearBox<3>> buildShearBox<3>(const World<3>&, const DirectShearSpec<3>&,
                                                     const std::function<bool()>&);
extern template class ShearRun<2>;
extern template class ShearRun<3>;
extern template Result<DirectShearResult> runDirectShear<2>(ShearBox<2>&, const DirectShearSpec<2>&,
                                                            const ShearProgress&);
extern template Result<DirectShearResult> runDirectShear<3>(ShearBox<3>&, const DirectShearSpec<3>&,
                                                            const ShearProgress&);

}  // namespace rhizo
