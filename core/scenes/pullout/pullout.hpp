#pragma once
/// Pullout test (physics.md §7, DESIGN §4 PulloutJob): the top node(s) of a root are clamped and
/// moved at constant velocity; the force the clamp transmits against its displacement is the
/// curve. Starts from a grown root–soil world (or any world holding a bonded chain), so
/// growth-induced compaction is part of the result.
///
/// The clamp is a prescribed velocity on the clamped nodes (World::setMotion). The clamp force
/// is the opposite of the sum of the bond and contact forces the clamped nodes receive from the
/// rest of the world (body_forces.hpp), read after every step; the pull force is its component
/// along the pull direction ê (gravity on the clamped nodes is not part of it). Each sample of
/// the series is the mean of the per-step pull forces over one sampling interval of clamp
/// displacement, which filters the step-to-step rattle of a granular contact network.
///
/// Definitions (the soil surface is the highest top of a soil grain along the vertical axis
/// D−1; soil grains are the free bodies that belong to no root; depth is measured down from it):
/// - displacement u: clamp displacement along ê [m]; slip: the deepest node's displacement
///   along ê (a root that stretches has u > slip; a root whose upper part broke off has slip ≈ 0).
/// - peak force: largest sample [N] (2D: N/m); d = 2·radius of the first clamped node.
/// - pullout strength, two readings (they differ in 2D only; in 3D both are peak / (π d²/4)):
///   (A) `strengthWidth`: the 2D force per unit thickness over the root's width, peak / (d·t)
///   with t = 1 m — the section of the 2D slice's root (`strength` is this reading);
///   (B) `strengthSection`: the force of the unit-thickness model over the circular section a
///   lab root has, peak·t / (π d²/4) — the usual root-mechanics definition (peak force over
///   π d²/4). B / A = d·t / (π d²/4) = 4t/(π d) (127 for d = 10 mm) [Pa].
/// - pullout energy: Σ F·Δu over every step [J] (2D: J/m).
/// - initial stiffness: least-squares slope of force against displacement over the samples up
///   to the first one that reaches half the peak (with the origin) [N/m].
/// - residual force: mean of the samples in the last 10 % of the displacement reached [N].
/// - failure mode: sliding out when no bond of the root breaks; breakage when the first break
///   comes before the root has slipped one segment length (the mean node spacing); mixed when
///   it comes later.
/// - inertial number I = (v/d)·d_g·√(ρ_g/p), d the root diameter, d_g the mean grain
///   diameter, ρ_g the soil density, p the soil's mean stress at the start; the result warns
///   when I exceeds `quasiStaticLimit` (physics.md: I ≪ 10⁻³ for a quasi-static pull).
/// - analytic estimates (physics.md §7, domain.md) on the same geometry: interface shear
///   τ_i = p·μ (μ the root–soil friction, no adhesion), embedded length L (the polyline below
///   the surface), slip capacity 2Lτ_i (2D, per metre) or πdLτ_i (3D), break capacity σ̄_c·Ā
///   of the weakest bond (= σ_c·d in 2D, σ_c·πd²/4 in 3D at λ = 1), critical embedment length
///   L_c = L·F_break/F_slip (= σ_c d/(2τ_i) in 2D, σ_c d/(4τ_i) in 3D); predicted mode:
///   breakage when L > L_c, else sliding out.
///
/// Stop rules (checked at every sample): the clamp displacement reaches `maxDisplacement`; the
/// root is out of the soil (its lowest point above the surface); the force fell below
/// `stopForceFraction` × peak after the peak; the step budget is spent (reported, not an error;
/// the series then ends at the last full sampling interval).
/// A caller stops a pull between advance calls (core/exec/exec.hpp).
///
/// Errors: a bad spec → kInvalidArgument naming the field ("pullout.velocity = 0 m/s: must be
/// > 0"); a blow-up → the world's kUnstable status. Determinism: the world's (bitwise at any
/// thread count); the scene control is serial. The world is left at the end of the pull.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/base/status.hpp"
#include "core/scenes/growth/root_trajectory.hpp"
#include "core/world/world.hpp"

namespace rhizo {

/// Which bodies the clamp holds: the top `nodes` nodes (base first) of root `root` of the
/// trajectories, or, when `particles` is non-empty, those stable ids (all on root `root`).
struct ClampSpec {
    std::int32_t root = 0;              ///< index into the trajectories
    std::int32_t nodes = 1;             ///< ≥ 1, fewer than the root's nodes
    std::vector<ParticleId> particles;  ///< explicit clamped ids (optional)
};

enum class PullDirection : std::uint8_t {
    kAlongTopSegment = 0,  ///< from the first free node towards the last clamped node
    kVertical = 1,         ///< +axis D−1 (against gravity)
    kGiven = 2,            ///< PulloutSpec::direction
};

template <int D>
struct PulloutSpec {
    ClampSpec clamp;
    PullDirection directionMode = PullDirection::kAlongTopSegment;
    Vec<D> direction = Vec<D>::Unit(D - 1);  ///< used with kGiven; normalised
    double velocity = 0.01;                  ///< pull velocity [m/s], > 0
    double maxDisplacement = 0.02;           ///< [m], > 0
    bool stopWhenOut = true;                 ///< stop when the root has left the soil
    /// Stop when a sample falls below this fraction of the peak after the peak [-], in [0, 1);
    /// 0 disables the rule.
    double stopForceFraction = 0.1;
    double sampleInterval = 1e-4;        ///< clamp displacement between samples [m], > 0
    std::int64_t maxSteps = 20'000'000;  ///< step budget, ≥ 1
    double quasiStaticLimit = 1e-3;      ///< inertial number above which the result warns [-]
};

struct PulloutSample;
/// Progress hook: called after every sample with it and the fraction of maxDisplacement done;
/// the world is at the end of the sample's interval. Must not mutate the world.
using PulloutProgress = std::function<void(const PulloutSample& sample, double fraction)>;

struct PulloutSample {
    double displacement;       ///< clamp displacement u [m]
    double force;              ///< mean pull force over the interval [N] (2D: N/m)
    double slip;               ///< deepest node's displacement along ê [m]
    std::int32_t brokenBonds;  ///< bonds of the root broken so far
    /// σ_n,shaft [Pa]: the normal load across the pulled root's axis at the sample's end
    /// (lateralNormalForceOnChain, end bearing left out) over the start's embedded lateral area.
    double shaftStress = 0.0;
};

enum class FailureMode : std::uint8_t { kSlidingOut = 0, kBreakage = 1, kMixed = 2 };

/// Whether a pull was quasi-static, and if not, by which measure (quasiStaticVerdict in
/// pullout_analysis.hpp).
enum class QuasiStaticVerdict : std::uint8_t {
    kQuasiStatic,   ///< both inertial numbers ≤ the limit
    kNotInTheBox,   ///< I with the soil's mean stress at the start > the limit
    kNotAtTheRoot,  ///< that passes, but I with the shaft's stress at the peak > the limit
};
const char* failureModeName(FailureMode mode) noexcept;

enum class PulloutStop : std::uint8_t {
    kMaxDisplacement = 0,
    kRootOut = 1,
    kForceDrop = 2,
    kStepBudget = 3,
};
const char* pulloutStopName(PulloutStop stop) noexcept;

template <int D>
struct FirstBreak {
    bool happened = false;
    std::int32_t segment = -1;         ///< bond between nodes segment and segment+1 (base first)
    Vec<D> position = Vec<D>::Zero();  ///< contact point [m]
    double depth = 0.0;                ///< below the soil surface [m]
    BreakMode mode = BreakMode::kNone;
    double force = 0.0;         ///< pull force of the step before the break [N]
    double tension = 0.0;       ///< F̄_n of the broken bond just before the break [N]
    double displacement = 0.0;  ///< clamp displacement at the break [m]
    double slip = 0.0;          ///< deepest node's displacement at the break [m]
};

/// Axial force along the root at one stage.
struct TensionPoint {
    std::int32_t segment;  ///< bond between nodes segment and segment+1
    double arcLength;      ///< from the base to the bond's midpoint [m]
    double depth;          ///< of the midpoint below the soil surface [m]
    double tension;        ///< bond normal force F̄_n [N], tension positive; 0 when broken
    bool broken;
};

struct PulloutEstimates {
    double normalStress = 0.0;    ///< p, the soil's mean stress at the start [Pa]
    double friction = 0.0;        ///< root–soil μ [-]
    double interfaceShear = 0.0;  ///< τ_i [Pa]
    double diameter = 0.0;        ///< mean root diameter over the embedded nodes [m]
    double embeddedLength = 0.0;  ///< L [m]
    double slipCapacity = 0.0;    ///< [N] (2D: N/m), from p (the box's mean stress)
    /// σ_n,root [Pa]: the normal stress the soil exerts on the root at the start — Σ F_n over
    /// the root–soil contacts (compression positive) over the embedded lateral area (2D: 2L per
    /// metre; 3D: π d L). A grown root's expansion locks stress on it that p does not see.
    double rootNormalStress = 0.0;
    /// σ_n,shaft [Pa]: as rootNormalStress with each contact's normal force weighted by the sine
    /// of its normal's angle to the local axis, so the end bearing (the tip pressed into the
    /// soil below, the growth force it still holds) is left out: the stress the shaft's friction
    /// acts on.
    double rootShaftNormalStress = 0.0;
    double rootInterfaceShear = 0.0;  ///< τ_i,root = μ σ_n,root [Pa]
    /// 2L τ_i,root (2D, N/m) or π d L τ_i,root (3D, N): the slip capacity from the measured
    /// stress on the root, the closed form a sliding peak is checked against.
    double rootSlipCapacity = 0.0;
    double breakCapacity = 0.0;   ///< [N] (2D: N/m)
    double criticalLength = 0.0;  ///< L_c [m]
    FailureMode predicted = FailureMode::kSlidingOut;
};

template <int D>
struct PulloutResult {
    std::vector<PulloutSample> series;
    double peakForce = 0.0;           ///< [N] (2D: N/m)
    double displacementAtPeak = 0.0;  ///< [m]
    double strength = 0.0;            ///< = strengthWidth (the older name) [Pa]
    double strengthWidth = 0.0;       ///< (A) peak / (d·t) in 2D, peak / (π d²/4) in 3D [Pa]
    double strengthSection = 0.0;     ///< (B) peak·t / (π d²/4), t = 1 m in 2D [Pa]
    double energy = 0.0;              ///< [J] (2D: J/m)
    double initialStiffness = 0.0;    ///< [N/m] (2D: N/m per m)
    double residualForce = 0.0;       ///< [N]
    FailureMode mode = FailureMode::kSlidingOut;
    FirstBreak<D> firstBreak;
    std::int32_t brokenBonds = 0;  ///< bonds of the root broken by the end
    std::vector<TensionPoint> tensionAtPeak;
    double inertialNumber = 0.0;  ///< [-], with the soil's mean stress p at the start
    /// [-]: the same with the stress on the root's shaft at the peak (rootShaftNormalStressAtPeak)
    /// in place of p. A grown root's locked-in stress relaxes as it starts to move, so the stress
    /// the sliding interface shears under can be a fifteenth to a fiftieth of p, and its inertial
    /// number 4–7× the box's (tests/bench/README.md, session 16). +inf when that stress is ≤ 0
    /// (not checked then).
    double inertialNumberAtPeak = 0.0;
    /// Both inertial numbers against quasiStaticLimit: which one, if either, is over it.
    QuasiStaticVerdict rateCheck = QuasiStaticVerdict::kQuasiStatic;
    std::string warning;  ///< empty when quasi-static; names the inertial number over the limit
    bool quasiStatic() const noexcept { return rateCheck == QuasiStaticVerdict::kQuasiStatic; }
    PulloutEstimates estimates;
    /// The soil's normal load on the root at the peak over the start's embedded lateral area
    /// (as estimates.rootNormalStress) [Pa]: dense soil dilates as the root slides, so the
    /// stress the peak mobilises exceeds the one at the start.
    double rootNormalStressAtPeak = 0.0;
    /// σ_n,shaft at the peak sample (as estimates.rootShaftNormalStress) [Pa]: 2Lμσ_n,shaft with
    /// it is the sliding peak's closed form; a grown root's locked-in stress relaxes before it.
    double rootShaftNormalStressAtPeak = 0.0;
    PulloutStop stop = PulloutStop::kMaxDisplacement;
    bool rootOut = false;               ///< the root left the soil
    Vec<D> direction = Vec<D>::Zero();  ///< ê
    std::vector<ParticleId> clamped;
    double soilSurface = 0.0;    ///< height of the soil surface [m]
    double diameter = 0.0;       ///< d at the clamp [m]
    double segmentLength = 0.0;  ///< mean node spacing [m]
    std::int64_t steps = 0;
};

template <int D>
struct PullState;

/// A pull in progress, for callers that run it in slices (a job that checkpoints, reports
/// progress or yields between slices). `runPullout` is start + advance to the end + result.
/// `save` holds the pull's complete state (spec, resolved clamp and root, the curve so far, the
/// running sums) in a versioned, checksummed buffer; together with World::saveCheckpoint taken
/// at the same step, a loaded pull continues bit for bit as the uninterrupted one.
template <int D>
class PulloutRun {
  public:
    using Progress = PulloutProgress;
    /// Validates (see validatePulloutSpec), resolves the clamp and the root, measures the soil,
    /// and sets the clamp's prescribed velocity.
    static Result<PulloutRun> start(World<D>& world, const std::vector<RootTrajectory<D>>& roots,
                                    const PulloutSpec<D>& spec);
    /// Runs up to `steps` steps; stops early when a stop rule fires (then finished()).
    Status advance(World<D>& world, std::int64_t steps, const PulloutProgress& progress = {});
    bool finished() const noexcept;
    /// The result so far (the final one once finished()).
    PulloutResult<D> result() const;
    std::vector<std::byte> save() const;
    /// Restores a pull saved by `save`; corrupt, truncated or wrong-version data → kDataLoss.
    static Result<PulloutRun> load(std::span<const std::byte> bytes);

    PulloutRun(PulloutRun&&) noexcept;
    PulloutRun& operator=(PulloutRun&&) noexcept;
    ~PulloutRun();

  private:
    explicit PulloutRun(std::unique_ptr<PullState<D>> state);
    std::unique_ptr<PullState<D>> s_;
};

/// Checks the fields that do not depend on the start state (velocity, displacements, sampling,
/// stop fraction, budget, direction); kInvalidArgument names the field. For spec files and
/// queues that validate before the grown state exists.
template <int D>
Status validatePulloutNumbers(const PulloutSpec<D>& spec);

/// Checks a spec against the roots of the world (validatePulloutNumbers, then the clamp);
/// kInvalidArgument names the field.
template <int D>
Status validatePulloutSpec(const World<D>& world, const std::vector<RootTrajectory<D>>& roots,
                           const PulloutSpec<D>& spec);

/// Runs the pull (see the file comment).
template <int D>
Result<PulloutResult<D>> runPullout(World<D>& world, const std::vector<RootTrajectory<D>>& roots,
                                    const PulloutSpec<D>& spec,
                                    const PulloutProgress& progress = {});

/// A straight root's trajectory from its node ids, base first, read from the world (for chains
/// built directly with addParticle/addBond rather than grown).
template <int D>
RootTrajectory<D> chainTrajectory(const World<D>& world, const std::vector<ParticleId>& nodes);

extern template class PulloutRun<2>;
extern template class PulloutRun<3>;
extern template Status validatePulloutNumbers<2>(const PulloutSpec<2>&);
extern template Status validatePulloutNumbers<3>(const PulloutSpec<3>&);
extern template Status validatePulloutSpec<2>(const World<2>&,
                                              const std::vector<RootTrajectory<2>>&,
                                              const PulloutSpec<2>&);
extern template Status validatePulloutSpec<3>(const World<3>&,
                                              const std::vector<RootTrajectory<3>>&,
                                              const PulloutSpec<3>&);
extern template Result<PulloutResult<2>> runPullout<2>(World<2>&,
                                                       const std::vector<RootTrajectory<2>>&,
                                                       const PulloutSpec<2>&,
                                                       const PulloutProgress&);
extern template Result<PulloutResult<3>> runPullout<3>(World<3>&,
                                                       const std::vector<RootTrajectory<3>>&,
                                                       const PulloutSpec<3>&,
                                                       const PulloutProgress&);
extern template RootTrajectory<2> chainTrajectory<2>(const World<2>&,
                                                     const std::vector<ParticleId>&);
extern template RootTrajectory<3> chainTrajectory<3>(const World<3>&,
                                                     const std::vector<ParticleId>&);

}  // namespace rhizo
