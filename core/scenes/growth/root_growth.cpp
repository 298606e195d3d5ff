#include "core/scenes/growth/root_growth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/base/format.hpp"
#include "core/scenes/growth/root_geometry.hpp"
#include "core/scenes/growth/root_seed.hpp"
#include "core/scenes/scene_run.hpp"
#include "core/walls/lid.hpp"

namespace rhizo {

using root_geometry::crossSection;

namespace {

/// Turns the lid (lid.hpp) into a servo platen holding `stress` [Pa] over the box's cross-section.
template <int D>
Status holdSurface(World<D>& world, double stress, const Vec<D>& lo, const Vec<D>& hi) {
    const std::optional<std::size_t> lid = lidWall(world.state().walls);
    if (!lid) {
        return invalidArgument("growth.surcharge = " + fmt(stress) +
                               " Pa needs a top wall (normal -e_" + std::to_string(D - 1) +
                               ") to hold it; the world has none");
    }
    ServoSettings servo;
    servo.enabled = true;
    servo.targetStress = stress;
    servo.area = lidArea<D>(lo, hi);
    return world.setWallServo(*lid, servo);
}

/// The spec with every unset seed placed by the one rule, rootSeedNear in the world as it is
/// before the first node, and checked like a given one.
template <int D>
Result<GrowthSpec<D>> resolveSeeds(const World<D>& world, GrowthSpec<D> spec, const Vec<D>& lo,
                                   const Vec<D>& hi) {
    for (std::size_t k = 0; k < spec.roots.size(); ++k) {
        RootSpec<D>& r = spec.roots[k];
        if (r.seed) continue;
        r.seed = rootSeedNear(world, r.diameter);
        RHIZO_RETURN_IF_ERROR(validateRootSeed(k, *r.seed, lo, hi));
    }
    return spec;
}

}  // namespace

template <int D>
Result<GrowthRun<D>> GrowthRun<D>::start(World<D>& world, const GrowthSpec<D>& given) {
    Vec<D> lo, hi;
    root_geometry::wallBounds(world.state().walls, lo, hi);
    RHIZO_RETURN_IF_ERROR(validateGrowthSpec(given, lo, hi));
    Result<GrowthSpec<D>> resolved = resolveSeeds(world, given, lo, hi);
    if (!resolved) return resolved.status();
    const GrowthSpec<D>& spec = *resolved;
    GrowthRun grower;
    grower.spec_ = spec;
    grower.isRootMaterial_.assign(world.state().materials.count(), 0);
    std::vector<ContactParams> rootSoil;
    for (const RootSpec<D>& rs : spec.roots) {
        Root root;
        root.spec = rs;
        root.segment = rs.segmentLength;
        root.heading = rs.direction.normalized();
        root.segmentHeading = root.heading;
        root.nextBranchAt = rs.branching.basalZone;
        ContactParams params = world.state().materials.pair(0, 0);
        params.friction = rs.material.soilFriction;
        params.rollingFriction = rs.material.soilRollingFriction;
        rootSoil.push_back(params);
        std::vector<ContactParams> withEach(world.state().materials.count() + 1, params);
        auto mat = world.addMaterial(rs.material.density, withEach);
        if (!mat) return mat.status();
        root.material = *mat;
        grower.isRootMaterial_.push_back(1);
        // The chain's stiffness is the root's: Ē* = E·d/s (root_spec.hpp, RootMaterial).
        BondParams chainBond = rs.material.bond;
        chainBond.modulus *= rs.diameter / rs.segmentLength;
        auto bond = world.addBondParams(chainBond);
        if (!bond) return bond.status();
        root.bondParam = *bond;
        grower.roots_.push_back(root);
    }
    // Caps last, so that each is inert with every root material: cap and chain are one body.
    for (std::size_t r = 0; r < grower.roots_.size(); ++r) {
        std::vector<ContactParams> withEach;
        for (std::uint8_t isRoot : grower.isRootMaterial_)
            withEach.push_back(isRoot ? inertContact() : rootSoil[r]);
        withEach.push_back(inertContact());
        auto mat = world.addMaterial(spec.roots[r].material.density, withEach);
        if (!mat) return mat.status();
        grower.roots_[r].capMaterial = *mat;
        grower.isRootMaterial_.push_back(1);
    }
    for (Root& root : grower.roots_) {
        const RootSpec<D>& rs = root.spec;
        const Vec<D> seed = *rs.seed;
        RHIZO_RETURN_IF_ERROR(grower.placeNode(world, root, seed, 0.5 * rs.diameter, -1));
        root.lastNode = root.nodes.back();
        // Just ahead of the seed (never on it: a pair needs a direction).
        RHIZO_RETURN_IF_ERROR(
            grower.placeCap(world, root, seed + 1e-3 * root.segment * root.heading));
    }
    if (spec.surcharge > 0.0) RHIZO_RETURN_IF_ERROR(holdSurface(world, spec.surcharge, lo, hi));
    RHIZO_RETURN_IF_ERROR(world.setAdaptiveTimeStep(spec.maxTimeStep));
    grower.last_ = grower.trajectories(world);
    return grower;
}

template <int D>
Status GrowthRun<D>::placeNode(World<D>& world, Root& root, const Vec<D>& position,
                               double targetRadius, ParticleId bondTo) {
    const double gap = soilGap(world, position);
    // Start at the initial fraction, or at the nearest soil surface if closer (never below 5 %).
    const double r0 = std::max(0.05 * targetRadius,
                               std::min(root.spec.expansion.initialFraction * targetRadius, gap));
    ParticleSpec<D> node;
    node.position = position;
    node.radius = r0;
    node.material = root.material;
    node.motion = (bondTo < 0 && root.spec.anchorBase && root.parent < 0) ? Motion::kPrescribed
                                                                          : Motion::kFree;
    auto id = world.addParticle(node);
    if (!id) return id.status();
    if (bondTo >= 0) {
        auto bond = world.addBond({bondTo, *id, root.bondParam});
        if (!bond) return bond.status();
    }
    root.nodes.push_back(*id);
    root.target.push_back(targetRadius);
    root.level.push_back(r0);
    root.wait.push_back(root.spec.expansion.relaxSteps);
    root.done.push_back(0);
    root.held.push_back(0);
    const std::size_t last = root.nodes.size() - 1;
    if (last > 0) RHIZO_RETURN_IF_ERROR(refreshMass(world, root, last - 1));  // now interior
    return refreshMass(world, root, last);
}

template <int D>
Status GrowthRun<D>::refreshMass(World<D>& world, const Root& root, std::size_t k) {
    const auto& ps = world.state().particles;
    const std::int32_t i = world.indexOf(root.nodes[k]);
    const std::size_t n = root.nodes.size();
    auto half = [&](std::size_t m) {  // half the distance to chain neighbour m [m]
        return 0.5 * (ps.position[world.indexOf(root.nodes[m])] - ps.position[i]).norm();
    };
    const double share = (k > 0 ? half(k - 1) : 0.0) + (k + 1 < n ? half(k + 1) : 0.0);  // ℓ
    const int ends = (k == 0 ? 1 : 0) + (k + 1 == n ? 1 : 0);
    const double r = ps.radius[i];
    // The world's density of the root's material (its spec's, × a stage's mass scale: World::
    // scaleMasses scales it, so nodes grown under a fidelity mass scale carry it as well).
    const double density = world.state().materials.density[root.material];
    const double mass = density * (crossSection<D>(r) * share + 0.5 * ends * bodyVolume<D>(r));
    return world.setMass(root.nodes[k], mass, kInertiaFactor<D> * mass * r * r);
}

template <int D>
double GrowthRun<D>::soilGap(const World<D>& world, const Vec<D>& x) const {
    const auto& ps = world.state().particles;
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (isRootMaterial_[ps.material[p]]) continue;
        gap = std::min(gap, (ps.position[p] - x).norm() - ps.radius[p]);
    }
    return gap;
}

template <int D>
double GrowthRun<D>::diameterAt(const Root& root, double length) const noexcept {
    return root.spec.diameter - root.spec.taper * length;
}

template <int D>
bool GrowthRun<D>::finished() const noexcept {
    for (const Root& r : roots_) {
        if (r.cap >= 0) return false;
        for (auto d : r.done) {
            if (!d) return false;
        }
    }
    return true;
}

template <int D>
Status GrowthRun<D>::expand(World<D>& world, bool& changedMass) {
    for (Root& root : roots_) {
        const ExpansionSchedule& e = root.spec.expansion;
        for (std::size_t k = 0; k < root.nodes.size(); ++k) {
            const double r = world.state().particles.radius[world.indexOf(root.nodes[k])];
            if (r < root.level[k] &&
                radialPressure(world, root.nodes[k]) >= root.spec.rule.growthPressure) {
                if (++root.held[k] > 20 * std::max(1, e.relaxSteps)) {  // the soil wins
                    root.target[k] = root.level[k] = r;
                    root.wait[k] = e.relaxSteps;
                }
                continue;
            }
            if (r < root.level[k]) {
                const double next = std::min(root.level[k], r * (1.0 + e.maxStrainPerStep));
                RHIZO_RETURN_IF_ERROR(expandBody(world, root, root.nodes[k], next));
                RHIZO_RETURN_IF_ERROR(refreshMass(world, root, k));
                changedMass = true;
                if (next >= root.level[k]) root.wait[k] = e.relaxSteps;
            } else if (root.wait[k] > 0) {
                --root.wait[k];
            } else if (root.level[k] < root.target[k]) {
                root.level[k] =
                    std::min(root.target[k], root.level[k] + e.increment * root.target[k]);
            } else {
                root.done[k] = 1;
            }
        }
    }
    return Status::ok();
}

template <int D>
Status GrowthRun<D>::expandBody(World<D>& world, Root& root, ParticleId body, double radius) {
    const double r = world.state().particles.radius[world.indexOf(body)];
    const double work = normalLoad(world, body) * (radius - r);
    root.growthWork += work;
    root.expansionWork += work;
    return world.setRadius(body, radius);
}

template <int D>
double GrowthRun<D>::normalLoad(const World<D>& world, ParticleId body) const {
    const auto& w = world.state();
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    const std::int32_t k = world.indexOf(body);
    double sum = 0.0;
    if (static_cast<std::size_t>(k) + 1 < pl.iBegin.size()) {  // listed already
        auto add = [&](std::int32_t c, std::int32_t from, std::int32_t to) {
            if (pl.bond[c] >= 0) return;  // a bond is the root itself, not its surroundings
            sum += std::fmax(
                0.0, pl.forceOnJ[c].dot((ps.position[to] - ps.position[from]).normalized()));
        };
        for (std::int32_t c = pl.iBegin[k]; c < pl.iBegin[k + 1]; ++c) add(c, k, pl.j[c]);
        for (std::int32_t m = pl.jBegin[k]; m < pl.jBegin[k + 1]; ++m) {
            const std::int32_t c = pl.jPairs[m];
            add(c, pl.i[c], k);
        }
    }
    const auto& wp = w.wallPairs;
    if (static_cast<std::size_t>(k) + 1 < wp.begin.size()) {
        for (std::int32_t c = wp.begin[k]; c < wp.begin[k + 1]; ++c) {
            sum += std::fmax(0.0, -wp.forceOnWall[c].dot(w.walls.spec[wp.wall[c]].normal));
        }
    }
    return sum;
}

template <int D>
double GrowthRun<D>::radialPressure(const World<D>& world, ParticleId node) const {
    const auto& w = world.state();
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    const std::int32_t k = world.indexOf(node);
    if (static_cast<std::size_t>(k) + 1 >= pl.iBegin.size()) return 0.0;  // not listed yet
    double sum = 0.0;
    double local = 0.0;  // the largest F_n over its grain's cross-section [Pa]
    auto add = [&](std::int32_t grain, double normalForce) {
        const double f = std::fmax(0.0, normalForce);
        sum += f;
        local = std::fmax(local, f / crossSection<D>(ps.radius[grain]));
    };
    for (std::int32_t c = pl.iBegin[k]; c < pl.iBegin[k + 1]; ++c) {
        const std::int32_t j = pl.j[c];
        if (isRootMaterial_[ps.material[j]]) continue;
        add(j, pl.forceOnJ[c].dot((ps.position[j] - ps.position[k]).normalized()));
    }
    for (std::int32_t m = pl.jBegin[k]; m < pl.jBegin[k + 1]; ++m) {
        const std::int32_t c = pl.jPairs[m];
        const std::int32_t i = pl.i[c];
        if (isRootMaterial_[ps.material[i]]) continue;
        add(i, pl.forceOnJ[c].dot((ps.position[k] - ps.position[i]).normalized()));
    }
    const double r = ps.radius[k];
    const double surface = D == 2 ? 2.0 * M_PI * r : 4.0 * M_PI * r * r;
    return std::fmax(sum / surface, local);
}

template <int D>
Status GrowthRun<D>::advance(World<D>& world, std::int64_t steps, const GrowthProgress& progress) {
    auto nodeCount = [this] {
        std::int32_t n = 0;
        for (const Root& r : roots_) n += static_cast<std::int32_t>(r.nodes.size());
        return n;
    };
    Status status = Status::ok();
    for (std::int64_t k = 0; k < steps && !finished() && status; ++k) {
        const std::int32_t before = progress ? nodeCount() : 0;
        bool changedMass = false;
        status = expand(world, changedMass);
        if (status) status = growTips(world);
        if (status) status = world.step();
        if (status && progress && nodeCount() != before) {
            double grown = 0.0;
            for (const Root& r : roots_) grown += r.length;
            progress({world.state().step, nodeCount(), grown});
        }
    }
    last_ = trajectories(world);
    return status;
}

template <int D>
Status GrowthRun<D>::growAll(World<D>& world, const GrowthProgress& progress) {
    const std::int64_t start = world.state().step;
    RHIZO_RETURN_IF_ERROR(advance(world, spec_.maxSteps, progress));
    if (!finished()) {
        return failedPrecondition(
            "growth did not complete within growth.maxSteps = " + std::to_string(spec_.maxSteps) +
            " steps (ran " + std::to_string(world.state().step - start) + ")");
    }
    return Status::ok();
}

template <int D>
std::vector<RootTrajectory<D>> GrowthRun<D>::trajectories(const World<D>& world) const {
    std::vector<RootTrajectory<D>> out;
    const auto& ps = world.state().particles;
    for (std::size_t r = 0; r < roots_.size(); ++r) {
        const Root& root = roots_[r];
        RootTrajectory<D> t;
        t.root = static_cast<std::int32_t>(r);
        t.parent = root.parent;
        t.attachNode = root.attachNode;
        t.order = root.order;
        t.nodes = root.nodes;
        t.stoppedBySoil = root.stopped != 0;
        if (root.cap >= 0) t.nodes.push_back(root.cap);  // a growing root's tip
        t.length = 0.0;
        t.maxCurvature = 0.0;
        for (std::size_t k = 0; k < t.nodes.size(); ++k) {
            const std::int32_t i = world.indexOf(t.nodes[k]);
            t.positions.push_back(ps.position[i]);
            t.radii.push_back(ps.radius[i]);
            if (k > 0) t.length += (t.positions[k] - t.positions[k - 1]).norm();
            if (k > 1) {
                const Vec<D> a = (t.positions[k - 1] - t.positions[k - 2]).normalized();
                const Vec<D> b = (t.positions[k] - t.positions[k - 1]).normalized();
                const double turn = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
                t.maxCurvature = std::max(t.maxCurvature, turn / root.segment);
            }
        }
        const double chord =
            t.positions.size() > 1 ? (t.positions.back() - t.positions.front()).norm() : 0.0;
        t.tortuosity = chord > 0.0 ? t.length / chord : 1.0;
        t.tipHistory = root.tipHistory;
        t.growthWork = root.growthWork;
        t.expansionWork = root.expansionWork;
        out.push_back(std::move(t));
    }
    return out;
}

template class GrowthRun<2>;
template class GrowthRun<3>;

static_assert(SceneRun<GrowthRun<2>, 2>);
static_assert(SceneRun<GrowthRun<3>, 3>);

}  // namespace rhizo
