#pragma once
/// World<D>: a DEM scene in D = 2 (disks of unit thickness) or D = 3 (spheres). Owns its state
/// and its execution arena; `step()` reads as the list of passes of DESIGN §3.
///
/// Creation validates every input and returns a Status naming the offending field; afterwards
/// the mutators (scenes: growth, clamps) validate theirs. A step that goes unstable, or a time
/// step above the critical estimate × safety factor (unless allowed), returns a kUnstable status
/// saying what, where, and the likely cause; the world is then left as it was at that point.
///
/// Determinism: same inputs ⇒ bitwise identical state at any thread count; a world restored
/// from a checkpoint continues bit for bit as the uninterrupted one.
/// Thread-safety: a World is driven by one thread at a time (passes parallelise inside).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/base/status.hpp"
#include "core/exec/exec.hpp"
#include "core/integrate/time_step.hpp"
#include "core/observe/energy.hpp"
#include "core/world/world_state.hpp"

namespace rhizo {

template <int D>
struct ParticleSpec {
    Vec<D> position = Vec<D>::Zero();  ///< [m]
    Vec<D> velocity = Vec<D>::Zero();  ///< [m/s]; the prescribed velocity when prescribed
    Spin<D> spin = zeroSpin<D>();      ///< [rad/s]; the prescribed spin when prescribed
    double radius = 0.0;               ///< [m], > 0
    MaterialId material = 0;
    double mass = 0.0;     ///< [kg] (2D: per metre); 0 = density × volume, following the radius
    double inertia = 0.0;  ///< [kg·m²]; 0 = ½mR² (disk) or 2/5·mR² (sphere)
    Motion motion = Motion::kFree;
};

struct BondSpec {
    ParticleId a = -1;      ///< stable id of one body
    ParticleId b = -1;      ///< stable id of the other
    std::uint8_t param = 0;  ///< bond parameter set
};

template <int D>
struct WorldSpec {
    WorldSettings<D> settings;
    MaterialTable materials;
    std::vector<ParticleSpec<D>> particles;  ///< stable ids are the indices here
    std::vector<WallSpec<D>> walls;
    std::vector<BondSpec> bonds;
};

template <int D>
class World {
public:
    static Result<World> create(WorldSpec<D> spec, int threads = 1);
    /// Restores a world saved by `saveCheckpoint`; a corrupt, truncated or wrong-version buffer
    /// is refused (kDataLoss) and nothing is half-loaded.
    static Result<World> loadCheckpoint(std::span<const std::byte> bytes, int threads = 1);

    /// One time step: neighbours, contacts, wall contacts, bonds, gather, integrate, wall
    /// forces and motion, the step's bookkeeping, sleeping grains, watchdog.
    Status step();
    /// Up to `steps` steps; stops at the first error (a caller stops a run between calls).
    Status run(std::int64_t steps);

    // --- mutators used by scenes (validated) ---
    /// Adds a body, force-free: its contacts found at the next neighbour build start from their
    /// overlap at that moment (a root node seeded inside a grain pushes it only as it grows).
    Result<ParticleId> addParticle(const ParticleSpec<D>& spec);
    /// New radius [m]; mass and inertia follow when they derive from density.
    Status setRadius(ParticleId id, double radius);
    /// Explicit mass [kg] (2D: per metre) and moment of inertia [kg·m²] of a body from now on,
    /// both finite and > 0: they no longer follow its radius (setRadius leaves them). For a body
    /// that stands for another shape than its disk or sphere (a root node: its share of the
    /// root's capsule). The change of its kinetic and gravitational energy is the caller's
    /// doing (external work in the watchdog's balance).
    Status setMass(ParticleId id, double mass, double inertia);
    Status setMotion(ParticleId id, Motion motion, const Vec<D>& velocity, const Spin<D>& spin);
    /// Constant external load [N] (2D: N/m) on a free body from now on, added to its contact
    /// forces and gravity in every step (a prescribed body ignores it); zero removes it. Its
    /// work counts as external work in the watchdog's energy balance.
    Status setExternalForce(ParticleId id, const Vec<D>& force);
    /// Installs a force-free bond at the current geometry; returns its index.
    Result<std::int32_t> addBond(const BondSpec& bond);
    /// Sets Δt [s], checked against the critical estimate at the next neighbour build.
    Status setTimeStep(double timeStep);
    Status setGravity(const Vec<D>& gravity);
    /// Adds a material of `density` [kg/m³] whose contacts with material k use `withEach[k]`
    /// (k < the current count) and with itself `withEach.back()`; returns its id.
    Result<MaterialId> addMaterial(double density, const std::vector<ContactParams>& withEach);
    /// Adds a bond parameter set; returns its index for BondSpec::param.
    Result<std::uint8_t> addBondParams(const BondParams& params);
    /// Switches to an adaptive time step: from now on, at every neighbour build (and now),
    /// Δt = min(maxTimeStep, safetyFactor × critical estimate) [s], for scenes whose masses and
    /// stiffnesses change (radial growth). `allowUnstableTimeStep` no longer applies.
    Status setAdaptiveTimeStep(double maxTimeStep);
    /// Replaces the contact parameters of the material pair (a, b) and (b, a), validated like
    /// creation; contact history is kept (a lowered friction clips the stored shear forces at the
    /// next step). Scenes use it to prepare soil at a lower friction and restore it afterwards.
    Status setContactParams(MaterialId a, MaterialId b, const ContactParams& params);
    /// Cundall local damping α [-] in [0, 1) from the next step on (preparation phases).
    Status setLocalDamping(double alpha);
    /// Watchdog settings from the next check on (validated like creation); a scene that creates
    /// energy on purpose (radius expansion) relaxes the energy check meanwhile.
    Status setWatchdog(const WatchdogSettings& watchdog);
    /// Replaces the servo of wall `wall` (index in creation order), validated like creation;
    /// scenes switch a confining servo on after preparation. Switching a servo off stops the
    /// wall where it is (velocity 0), instead of leaving it at the servo's last speed.
    Status setWallServo(std::size_t wall, const ServoSettings& servo);
    /// Multiplies every material's density and every body's mass and inertia by `factor` (> 0,
    /// finite): density scaling of a quasi-static stage (core/scenes/fidelity/stage_fidelity.hpp;
    /// gravity is the caller's, which divides it by the factor to keep the weights). The kinetic
    /// energy this adds is booked as external work for the watchdog; Δt is checked again.
    Status scaleMasses(double factor);
    /// WorldSettings::safetyFactor from now on, in (0, 1]; Δt is checked again (adaptive: set).
    Status setSafetyFactor(double safetyFactor);
    /// WorldSettings::skin [m] from now on, ≥ 0 (0: half the smallest radius); the neighbour
    /// lists are rebuilt before the next step.
    Status setSkin(double skin);
    /// WorldSettings::sleep from the next check on, validated like creation (core/world/sleep.hpp).
    /// Switching it off frees every sleeper (at rest, as it slept): nothing would wake it then.
    Status setSleep(const SleepSettings& sleep);

    // --- observers ---
    const WorldState<D>& state() const noexcept { return state_; }
    Exec& exec() noexcept { return *exec_; }
    /// Critical time step of the current configuration (physics.md §4).
    CriticalStep criticalStep() const;
    EnergyReport energy() const;
    /// Hash of positions, velocities, spins, radii, contact and bond history, walls, step.
    std::uint64_t stateHash() const;
    std::vector<std::byte> saveCheckpoint() const;
    /// Particle index of a stable id, or −1.
    std::int32_t indexOf(ParticleId id) const noexcept;

private:
    World(WorldState<D> state, int threads);
    Status updateNeighbors();
    Status checkTimeStep();

    WorldState<D> state_;
    std::unique_ptr<Exec> exec_;
};

extern template class World<2>;
extern template class World<3>;

}  // namespace rhizo
