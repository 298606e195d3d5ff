#pragma once
/// Root growth in a World (physics.md §6): roots are chains of bonded nodes that grow at the
/// tip, steered by the direction rule (direction_rule.hpp), expand radially and branch.
///
/// The tip. Each growing root has a *cap*: a sphere of `initialFraction` × the next node's final
/// radius that moves kinematically (prescribed velocity `elongationRate`) along the heading and
/// opens the channel the root grows into, the way a root cap and its elongation zone push
/// through soil. The cap advances only while the axial soil resistance on it (its own contact
/// forces projected on −t̂) stays below the growth force F_g = p_g·A_cap. When it cannot, the
/// stall is decided from the cap's motion: the cap stops for one relaxation period
/// (`expansion.relaxSteps`), in which a dynamic peak of its force decays; if the force persists
/// the tip re-chooses its heading then (a jammed packing does not relax by waiting longer), the
/// candidates fanning out from the heading it stalled
/// on, without the headings it has stalled on since it last moved a quarter of its radius,
/// passable ones first (direction_rule.hpp); after `deflectLimit` re-choices in a row without
/// the cap moving at all, or when every candidate has been tried, the root ends where it is
/// (RootTrajectory::stoppedBySoil). When the cap has
/// passed the next node point (x_last + s·t̂) by a quarter of its radius, a node is inserted there —
/// in the channel the cap has just opened — at the cap's radius (less if the soil has closed in),
/// bonded force-free to the last node; the tip then chooses its next heading with the rule. The
/// final node of a root is the cap itself, which stops exactly on its node point, is bonded and
/// becomes a free node. The cap and the chain are one body: their pair is inert (no force).
/// Inserting nodes into dense soil would otherwise create overlaps of the order of the grain
/// size, which no time step survives.
///
/// Mass. A node stands for its share of the root, not for its own disk or sphere: nodes overlap
/// (s = 0.6 d), and a disk of radius R at that spacing would weigh ρπR² against the ρ·d·s of the
/// root it stands for (× 1.31 in 2D; a sphere × 1.11 in 3D). The root is a capsule: a cylinder
/// of the node radii along the chain with a half disk (half sphere) beyond each end node, so
/// node k of radius r weighs m = ρ·(A(r)·ℓ + e·V(r)/2) with A the section (2D: 2r per metre,
/// 3D: πr²), V the disk or sphere (πr², 4πr³/3), ℓ half the distance to its chain neighbours
/// (an interior node: s) and e the chain's ends at it (0, 1; 2 for a lone node: its full disk
/// or sphere). Its moment of inertia keeps the body's radius of gyration, I = ½mr² (disk) or
/// 2/5·mr² (sphere): the segment's own (2D: a d × s rectangle about its centre, m(d² + s²)/12
/// = 0.45mr²; 3D: a cylinder about a diameter, m(3r² + s²)/12 = 0.37mr²) is within 10 % of it,
/// and a chain's bending inertia is dominated by its nodes' masses at their lever arms. A
/// lateral's base node is an end: it sits outside its parent node, touching it.
///
/// Expansion. Every node still expanding grows by at most `maxStrainPerStep` per step towards
/// its current increment level; a node at its level waits `relaxSteps` before the next
/// increment. Radial expansion is limited by the same growth pressure p_g as the tip: a node
/// whose mean radial soil pressure exceeds p_g holds its radius while the soil relaxes, and one
/// held for 20 relaxation periods in all stays at the radius it reached (a root is thinner
/// where the soil is too hard to push aside). Δt follows the critical estimate as masses and
/// stiffnesses change. Laterals emerge behind the tip at the branching rule's positions, each
/// with its own cap starting inside the parent node, and grow in the same soil at the same time.
/// The chain makes no force by itself: bonds are installed force-free, bonded neighbours do not
/// touch as contacts, and node spacing (0.6·d by default) keeps next-but-one nodes apart while
/// the chain is straight.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/scenes/growth/direction_rule.hpp"
#include "core/scenes/growth/root_spec.hpp"
#include "core/scenes/growth/root_trajectory.hpp"
#include "core/world/world.hpp"

namespace rhizo {

/// Where a growth stands, for a progress hook.
struct GrowthSample {
    std::int64_t step;   ///< the world's step
    std::int32_t nodes;  ///< chain nodes of all roots so far
    double grownLength;  ///< Σ of the roots' grown lengths [m]
};
/// Progress hook of GrowthRun::advance: called after every step in which a node was inserted.
using GrowthProgress = std::function<void(const GrowthSample& sample)>;

template <int D>
class GrowthRun {
  public:
    using Progress = GrowthProgress;
    /// Validates the spec, places every root without a seed at rootSeedNear(world, diameter)
    /// (root_seed.hpp, the world as given) and checks that seed too, registers root materials
    /// and bond parameters with the world and places each primary root's first node. The
    /// world's material 0 self-contact is the base of the root–soil contact parameters
    /// (friction and rolling friction from the root material). The run keeps the resolved spec.
    static Result<GrowthRun> start(World<D>& world, const GrowthSpec<D>& spec);

    /// Runs up to `steps` steps with growth control between them; stops early when all roots are
    /// complete and fully expanded, or on error (a caller stops a growth between calls).
    Status advance(World<D>& world, std::int64_t steps, const GrowthProgress& progress = {});
    /// Grows to completion within the spec's step budget (`progress` as for advance).
    Status growAll(World<D>& world, const GrowthProgress& progress = {});

    bool finished() const noexcept;
    /// The grower's complete state (specs, node lists, expansion and tip state, histories) in a
    /// versioned, checksummed buffer. Together with World::saveCheckpoint taken at the same step,
    /// a resumed growth continues bit for bit.
    std::vector<std::byte> save() const;
    /// Restores a grower saved by `save`; corrupt, truncated or wrong-version data → kDataLoss.
    static Result<GrowthRun> load(std::span<const std::byte> bytes);
    std::size_t rootCount() const noexcept { return roots_.size(); }
    /// The roots as they are in `world`.
    std::vector<RootTrajectory<D>> trajectories(const World<D>& world) const;
    /// The roots as they were at the end of the last `start` or `advance` (a loaded run has none
    /// until its first advance, which reads them from its world; advance(world, 0) runs none).
    const std::vector<RootTrajectory<D>>& result() const noexcept { return last_; }

  private:
    struct Root {
        RootSpec<D> spec;
        double segment = 0.0;  ///< s [m]
        MaterialId material = 0;
        MaterialId capMaterial = 0;
        std::uint8_t bondParam = 0;
        std::vector<ParticleId> nodes;   ///< chain nodes, base first (the cap joins last)
        std::vector<double> target;      ///< final radius per node [m]
        std::vector<double> level;       ///< current increment level per node [m]
        std::vector<std::int32_t> wait;  ///< relaxation steps left per node
        std::vector<std::uint8_t> done;  ///< 1 once a node is at full size and relaxed
        std::vector<std::int32_t> held;  ///< steps a node's expansion was held by soil pressure
        ParticleId cap = -1;             ///< the moving tip cap, −1 once the root is complete
        double capRadius = 0.0;          ///< the cap's full radius [m]
        ParticleId lastNode = -1;        ///< node the next one bonds to (a lateral: its parent's)
        Vec<D> nextPoint = Vec<D>::Zero();    ///< where the next node goes [m]
        Vec<D> goal = Vec<D>::Zero();         ///< where the cap is heading [m]
        Vec<D> capVelocity = Vec<D>::Zero();  ///< the cap's prescribed velocity [m/s]
        bool finalSegment = false;            ///< the cap becomes the last node at `goal`
        bool stalling = false;         ///< stalled since the cap last moved a quarter of its radius
        std::int32_t heldSteps = 0;    ///< steps the stalled cap has held still
        std::int32_t deflections = 0;  ///< re-choices since the cap last moved
        Vec<D> stallFrom = Vec<D>::Zero();       ///< where the cap stood when it stalled [m]
        std::vector<Vec<D>> tried;               ///< headings it stalled on since it last moved
        std::uint8_t stopped = 0;                ///< 1: the soil stopped it short of totalLength
        std::int32_t capHeld = 0;                ///< steps the cap's expansion was held
        bool headingPending = true;              ///< the first heading is still to be chosen
        Vec<D> heading = Vec<D>::Zero();         ///< the heading the cap follows now
        Vec<D> segmentHeading = Vec<D>::Zero();  ///< direction of the last segment placed
        double length = 0.0;                     ///< grown length [m]
        std::int32_t order = 0, parent = -1, attachNode = -1;
        double nextBranchAt = 0.0;
        std::vector<TipSample> tipHistory;
        double growthWork = 0.0;     ///< [J] (RootTrajectory::growthWork)
        double expansionWork = 0.0;  ///< [J] (RootTrajectory::expansionWork)
    };

    /// Adds a chain node at `position`, starting at the initial fraction of `targetRadius` (less
    /// if a soil surface is closer), bonded force-free to `bondTo` (none if −1).
    Status placeNode(World<D>& world, Root& root, const Vec<D>& position, double targetRadius,
                     ParticleId bondTo);
    Status placeCap(World<D>& world, Root& root, const Vec<D>& position);
    /// Sets the radius of `body` (a node or the cap of `root`) to `radius` [m], adding the
    /// expansion work, normalLoad × Δr, to the root's growth work.
    Status expandBody(World<D>& world, Root& root, ParticleId body, double radius);
    /// Σ of the compressive normal forces of the unbonded contacts (pairs and walls) of `body`
    /// [N] (2D: N/m), from the last contact pass.
    double normalLoad(const World<D>& world, ParticleId body) const;
    /// Sets the mass of node `k` of `root` to its share of the root's volume × density (see
    /// "Mass" above): called whenever its radius or its chain neighbours change.
    Status refreshMass(World<D>& world, const Root& root, std::size_t k);
    Status expand(World<D>& world, bool& changedMass);
    Status growTips(World<D>& world);
    Status moveCap(World<D>& world, std::size_t index);
    /// The cap reached its goal: insert the node there (or make the cap the last node).
    Status capArrived(World<D>& world, std::size_t index);
    /// Chooses the heading after the last node (direction_rule.hpp) and sets the next node point
    /// and the cap's goal; `stalled`: a re-choice after the cap stalled, fanning out from the
    /// heading it stalled on, without those it has stalled on (none left: the root ends there).
    Status decideHeading(World<D>& world, Root& root, bool stalled);
    Status finishRoot(World<D>& world, Root& root);
    Status setCapVelocity(World<D>& world, Root& root, const Vec<D>& velocity);
    Status branch(World<D>& world, std::size_t parentIndex);
    /// Sum of the soil's contact forces on the cap [N] (2D: N/m).
    Vec<D> tipResistance(const World<D>& world, const Root& root) const;
    /// The impedance I [N] (2D: N/m) ahead of the cap along each candidate heading t̂: the
    /// largest resistance along its path — the cap's own contact force on −t̂, and probes of the
    /// cap's radius half a segment and a segment ahead, each grain a probe overlaps resisting
    /// with the contact law's normal spring at the virtual overlap projected on −t̂, the free
    /// ones together no more than packingHold (a body that cannot move: its full spring).
    std::vector<double> impedanceAhead(const World<D>& world, const Root& root,
                                       const std::vector<Vec<D>>& candidates) const;
    /// How hard the packing around the free grains `set` (dense indices) holds them against a
    /// push along t̂ [N] (2D: N/m): over the set's contacts with soil grains outside it and with
    /// walls, the sum of each contact force's part on the member that points along −t̂. Contacts
    /// inside the set do not count: grains in series along a force chain carry its force once.
    double packingHold(const World<D>& world, const std::vector<std::int32_t>& set,
                       const Vec<D>& t) const;
    /// Stress the soil resists a node's expansion with [Pa]: the larger of the mean normal stress
    /// on its surface (Σ F_n over its soil contacts / 2πR·t in 2D, 4πR² in 3D) and the largest
    /// contact's F_n over its grain's cross-section (2r·t, πr²). The local term stops a node
    /// from pressing one grain harder than p_g — a grain caught between the node and a wall
    /// would otherwise be crushed while the mean stays low (0.24 m reference box, watchdog).
    double radialPressure(const World<D>& world, ParticleId node) const;
    /// Distance from x to the nearest soil (non-root) surface [m]; negative inside a grain.
    double soilGap(const World<D>& world, const Vec<D>& x) const;
    /// Diameter of a root at `length` along it [m].
    double diameterAt(const Root& root, double length) const noexcept;

    GrowthSpec<D> spec_;
    std::vector<Root> roots_;
    std::vector<RootTrajectory<D>> last_;       ///< trajectories at the end of start / advance
    std::vector<std::uint8_t> isRootMaterial_;  ///< by material id
};

extern template class GrowthRun<2>;
extern template class GrowthRun<3>;

}  // namespace rhizo
