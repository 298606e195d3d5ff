#pragma once
/// Soil specimen preparation (physics.md §5, DESIGN §4 SpecimenJob): a box of soil grains with a
/// size distribution at a target porosity, cycled to equilibrium, ready for growth, pullout and
/// shear scenes. The method is described at the top of specimen.cpp.
///
/// Defaults follow the reference study where it is specific (diameters 1.5–2.5 mm, density
/// 1800 kg/m³, porosity 0.20 area-based in 2D, box 0.6 m × 0.4 m) and physics.md's typical
/// starting values where it is silent: E* = 100 MPa, κ* = 2, μ = 0.5, μ_r = 0.2, contact
/// dashpots β_n = β_s = 0.15, local damping 0.7 during preparation only (the returned world has
/// local damping 0, "no extra damping"), frictionless rigid walls.
///
/// Errors: a malformed spec → kInvalidArgument naming the field and value; a target porosity
/// the method cannot reach → kFailedPrecondition with the densest (or loosest) porosity reached
/// and advice; the step budget spent → kResourceExhausted; a blow-up → kUnstable (the world's
/// watchdog message); a stop requested through SpecimenControl → kCancelled. A preparation can
/// be checkpointed at its safe points and resumed (`resumeSpecimen`) bit for bit. Thread-safety:
/// `prepareSpecimen` is a pure function of its spec (it owns the World it builds); results are
/// bitwise identical at any thread count for the same seed, with or without a control (the
/// hooks only observe, and a stop check splits World::run calls without changing the steps).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/base/status.hpp"
#include "core/contact/contact_params.hpp"
#include "core/observe/soil_metrics.hpp"
#include "core/world/world.hpp"

namespace rhizo {

/// One sieve fraction: diameters uniform (by number) in [minDiameter, maxDiameter], carrying a
/// share `massFraction` of the solid mass.
struct SieveFraction {
    double minDiameter = 0.0;   ///< [m], > 0
    double maxDiameter = 0.0;   ///< [m], ≥ minDiameter
    double massFraction = 0.0;  ///< [-], > 0; fractions are normalised to sum 1
};

/// Particle size distribution: uniform by number in [minDiameter, maxDiameter] when `fractions`
/// is empty, else the sieve fractions (minDiameter/maxDiameter are then ignored).
struct SizeDistribution {
    double minDiameter = 1.5e-3;           ///< [m]
    double maxDiameter = 2.5e-3;           ///< [m]
    std::vector<SieveFraction> fractions;  ///< optional grading curve
};

enum class PreparationMethod : std::uint8_t {
    /// Grow radii from a sparse random placement to the target porosity (lowering friction if
    /// the packing jams too loose), then cycle to equilibrium.
    kRadiusExpansion = 0,
    /// Generate layers above the bed and let each settle under gravity; a lid then closes the
    /// box at the preparation stress. The porosity is what the friction gives; it is checked
    /// against the target.
    kLayeredDeposition = 1,
};

/// Soil–soil contact parameters of the defaults above (2D and 3D alike: E* is a modulus).
ContactParams defaultSoilContact();

template <int D>
struct SpecimenSpec {
    /// Box size [m], lo corner at the origin; gravity acts along −axis D−1 (y in 2D, z in 3D).
    Vec<D> box = Vec<D>::Constant(0.1);
    SizeDistribution sizes;
    double density = 1800.0;  ///< particle density [kg/m³]
    /// Target porosity [-], in (0, 1); 2D: area-based (t = 1 m). Typical reachable ranges:
    /// 2D 0.16–0.24, 3D 0.36–0.45.
    double porosity = 0.20;
    ContactParams soil = defaultSoilContact();  ///< soil–soil contacts
    /// Soil–wall contacts; default: the soil's springs and dashpots, no friction (smooth walls).
    ContactParams wall = [] {
        ContactParams c = defaultSoilContact();
        c.friction = 0.0;
        c.rollingFriction = 0.0;
        return c;
    }();
    PreparationMethod method = PreparationMethod::kRadiusExpansion;
    /// The contact law of the world (and of every world grown or pulled from it).
    ContactModel contactModel = ContactModel::kRollingResistance;

    /// Equilibrium: mean unbalanced-force ratio below this [-] (physics.md §5 cites 1e-4 as an
    /// example; 1e-3 is reached in a few box-crossing times with local damping 0.7 and leaves
    /// residual velocities far below any growth or pull rate).
    double equilibriumRatio = 1e-3;
    /// Isotropic stress the expansion aims for when the packing jams, and the lid stress of a
    /// deposition [Pa] (≈ the geostatic stress at mid-depth of the reference box: 1800·9.81·0.2).
    double preparationStress = 5e3;
    double localDamping = 0.7;  ///< Cundall α during preparation [-], in [0, 1)
    /// Lower friction (μ and μ_r together, in steps down to 0) when the expansion jams before
    /// the target; the soil's friction is restored before the final equilibrium cycles.
    bool lowerFriction = true;
    bool gravity = true;  ///< gravity on for the final cycles (and the returned world)
    double gravityAcceleration = 9.81;  ///< [m/s²], along −axis D−1
    /// Confining stress [Pa] held by servo walls (the high wall of every axis) in the final
    /// cycles and the returned world; 0 = rigid box.
    double confiningStress = 0.0;

    std::uint64_t seed = 1;
    int threads = 1;                    ///< ≥ 1
    std::int64_t maxSteps = 2'000'000;  ///< step budget of the whole preparation
    /// Δt as a fraction of the world's stable limit (safety factor × critical estimate) [-].
    double timeStepFraction = 0.9;
};

/// What a preparation measured (SpecimenRun::result; SpecimenResult adds the world).
template <int D>
struct SpecimenSummary {
    double porosity = 0.0;             ///< achieved, in the wall box [-]
    double coordination = 0.0;         ///< 2·N_c/N_p [-]
    double meanStress = 0.0;           ///< [Pa], compression positive
    double unbalancedRatio = 0.0;      ///< at the end [-]
    double maxOverlapRatio = 0.0;      ///< largest δ/min(R) [-]
    double preparationFriction = 0.0;  ///< μ of the expansion when it reached the target [-]
    std::int64_t particles = 0;
    std::int64_t steps = 0;  ///< time steps taken
    double wallTime = 0.0;   ///< [s], steady clock
    AxisBox<D> box;          ///< final wall box [m]
};

template <int D>
struct SpecimenResult : SpecimenSummary<D> {
    SpecimenResult(World<D> settled, const SpecimenSummary<D>& summary)
        : SpecimenSummary<D>(summary), world(std::move(settled)) {}

    World<D> world;  ///< the settled specimen; local damping 0
};

/// Where a preparation stands, for a progress hook.
struct SpecimenProgress {
    const char* phase;       ///< "radius expansion", "layered deposition", "equilibrium cycles"
    double fraction;         ///< of the whole preparation [0, 1], non-decreasing (an estimate)
    std::int64_t step;       ///< the world's step (a deposition's closed box starts again at 0)
    double time;             ///< simulated time [s]
    double unbalancedRatio;  ///< at the last control [-]
};

/// A restart point of a preparation in progress: the world and the preparation's own state
/// (phase, radius scale, friction level, window and equilibrium counters, the final radii), both
/// taken at `step` between two control intervals. `resumeSpecimen` continues from the pair.
struct SpecimenCheckpoint {
    std::int64_t step;             ///< the world's step
    const char* phase;             ///< "radius expansion" or "equilibrium cycles"
    std::vector<std::byte> world;  ///< World::saveCheckpoint()
    std::vector<std::byte> state;  ///< versioned, checksummed preparation state ("RHZOSPEC")
};

/// Optional hooks of a preparation, all called on the driving thread.
/// - `progress`: after every control interval (50 steps); must not throw.
/// - `stop`: polled every few steps (kStopPollSteps); returning true ends the preparation with
///   kCancelled between steps, so a stop takes effect within a few steps for any size (the
///   caller's one way to stop a core loop it does not slice: core/exec/exec.hpp).
/// - `checkpoint`: at the safe points, the end of each control interval of the radius
///   expansion and of the equilibrium cycles (a deposition's layers have none), when
///   `checkpointDue(step)` says so (every safe point when it is empty); a non-OK status ends
///   the preparation with it. Taking a checkpoint changes nothing in the run.
struct SpecimenControl {
    std::function<void(const SpecimenProgress&)> progress;
    std::function<bool()> stop;
    std::function<bool(std::int64_t step)> checkpointDue;
    std::function<Status(const SpecimenCheckpoint&)> checkpoint;
};
inline constexpr std::int64_t kStopPollSteps = 8;
/// Steps of one control interval of a preparation (measurement, radius or time-step update,
/// progress, a safe point) [-].
inline constexpr std::int64_t kSpecimenControlSteps = 50;

/// Checks a spec; kInvalidArgument names the field ("spec.porosity = 1.2: must be in (0, 1)").
template <int D>
Status validateSpecimenSpec(const SpecimenSpec<D>& spec);

/// Progress hook of SpecimenRun::advance: called after every control interval.
using SpecimenProgressHook = std::function<void(const SpecimenProgress&)>;

template <int D>
struct SpecimenRunState;

/// A preparation in progress, for callers that run it in slices (the scene-driver shape of
/// core/scenes/scene_run.hpp); `prepareSpecimen` is the same machine run to the end.
/// - The run owns the World it prepares (a deposition replaces it when it closes the box):
///   `world()` is the one to pass to `advance` (another world → kInvalidArgument, nothing runs).
/// - A step budget is a number of whole control intervals: `advance(world, steps)` runs
///   intervals of kSpecimenControlSteps (50) steps until at least `steps` steps have run or the
///   preparation is finished (so it overshoots by less than one interval; steps ≤ 0 runs one).
///   A layered deposition, whose layers have no restart point, runs whole in its first advance.
/// - `control` keeps its meaning (its hooks are copied into the run): `stop` is polled within
///   the intervals, `checkpoint` is offered at the safe points exactly as in prepareSpecimen.
/// - `save` takes the whole run — spec, preparation state and world — in one versioned,
///   checksummed buffer (magic "RHZOSRUN"), at any point between two `advance` calls; `load`
///   continues from it bit for bit (same steps, same state hash as the uninterrupted run).
/// - `result` measures the world as it is (the final measurements once finished()).
/// Errors are those of prepareSpecimen. Thread-safety: one driving thread per run.
template <int D>
class SpecimenRun {
  public:
    using Progress = SpecimenProgressHook;
    /// Validates the spec and places the bodies (radius expansion) or builds the deposition box.
    static Result<SpecimenRun> start(const SpecimenSpec<D>& spec,
                                     const SpecimenControl& control = {});
    /// Runs whole control intervals (see above); `progress` is called after each of them.
    Status advance(World<D>& world, std::int64_t steps, const SpecimenProgressHook& progress = {});
    bool finished() const noexcept;
    SpecimenSummary<D> result() const;
    World<D>& world() noexcept;
    const World<D>& world() const noexcept;
    std::vector<std::byte> save() const;
    /// Restores a run saved by `save`, its world at `threads` (0: the spec's); corrupt,
    /// truncated or wrong-version data → kDataLoss ("specimen run checkpoint: ...").
    static Result<SpecimenRun> load(std::span<const std::byte> bytes,
                                    const SpecimenControl& control = {}, int threads = 0);

    SpecimenRun(SpecimenRun&&) noexcept;
    SpecimenRun& operator=(SpecimenRun&&) noexcept;
    ~SpecimenRun();

  private:
    explicit SpecimenRun(std::unique_ptr<SpecimenRunState<D>> state);
    std::unique_ptr<SpecimenRunState<D>> s_;
};

extern template class SpecimenRun<2>;
extern template class SpecimenRun<3>;

/// Prepares the specimen (see the errors above).
template <int D>
Result<SpecimenResult<D>> prepareSpecimen(const SpecimenSpec<D>& spec,
                                          const SpecimenControl& control = {});

/// Continues a preparation from a checkpoint taken by `control.checkpoint` for the same spec
/// (its thread count may differ): the result is bitwise the uninterrupted one (state hash,
/// steps, porosity), with `steps` counted from the start. A corrupt, truncated or mismatched
/// pair → kDataLoss; a state written for another spec → kInvalidArgument; otherwise the errors
/// of `prepareSpecimen`.
template <int D>
Result<SpecimenResult<D>> resumeSpecimen(const SpecimenSpec<D>& spec,
                                         std::span<const std::byte> world,
                                         std::span<const std::byte> state,
                                         const SpecimenControl& control = {});

/// A small 2D specimen for tests and demos: 0.1 m × 0.08 m, diameters 1.5–2.5 mm, density 1800,
/// porosity 0.20 (≈ 2,000 disks).
SpecimenSpec<2> smallSpecimenSpec();
/// The reference study's specimen: 2D, 0.6 m × 0.4 m, diameters 1.5–2.5 mm, density 1800,
/// porosity 0.20 (≈ 60,000 disks).
SpecimenSpec<2> referenceSpecimenSpec();
/// A small 3D specimen: 25 mm cube, diameters 1.5–2.5 mm, porosity 0.44 (≈ 1,950 spheres; the
/// walls of so small a box loosen the packing: it jams at ≈ 0.43 even without friction).
SpecimenSpec<3> smallSpecimenSpec3();

extern template Status validateSpecimenSpec<2>(const SpecimenSpec<2>&);
extern template Status validateSpecimenSpec<3>(const SpecimenSpec<3>&);
extern template Result<SpecimenResult<2>> prepareSpecimen<2>(const SpecimenSpec<2>&,
                                                             const SpecimenControl&);
extern template Result<SpecimenResult<3>> prepareSpecimen<3>(const SpecimenSpec<3>&,
                                                             const SpecimenControl&);
extern template Result<SpecimenResult<2>> resumeSpecimen<2>(const SpecimenSpec<2>&,
                                                            std::span<const std::byte>,
                                                            std::span<const std::byte>,
                                                            const SpecimenControl&);
extern template Result<SpecimenResult<3>> resumeSpecimen<3>(const SpecimenSpec<3>&,
                                                            std::span<const std::byte>,
                                                            std::span<const std::byte>,
                                                            const SpecimenControl&);

}  // namespace rhizo
