#include "core/scenes/root_growth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/format.hpp"

namespace rhizo {

namespace {

/// Axis-aligned bounds of the walls (a wall with normal ±e_a bounds axis a) [m].
template <int D>
void wallBox(const WallStore<D>& walls, Vec<D>& lo, Vec<D>& hi) {
    lo = Vec<D>::Constant(-std::numeric_limits<double>::infinity());
    hi = Vec<D>::Constant(std::numeric_limits<double>::infinity());
    for (const auto& w : walls.spec) {
        for (int a = 0; a < D; ++a) {
            if (w.normal[a] == 1.0) lo[a] = std::max(lo[a], w.point[a]);
            if (w.normal[a] == -1.0) hi[a] = std::min(hi[a], w.point[a]);
        }
    }
}

template <int D>
double crossSection(double radius) {
    return D == 2 ? 2.0 * radius : M_PI * radius * radius;
}

Vec2 turnBy(const Vec2& v, double angle, int) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}
/// 3D: tilts v by `angle` away from its axis, in a plane set by the branch count (golden angle).
Vec3 turnBy(const Vec3& v, double angle, int count) {
    const Vec3 t = v.normalized();
    const Vec3 ref = std::fabs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 e1 = t.cross(ref).normalized();
    const Vec3 e2 = t.cross(e1);
    const double phi = 2.39996322972865332 * count;  // golden angle [rad]
    const Vec3 side = std::cos(phi) * e1 + std::sin(phi) * e2;
    return (std::cos(angle) * t + std::sin(angle) * side).normalized();
}

}  // namespace

template <int D>
Result<RootGrower<D>> RootGrower<D>::create(World<D>& world, const GrowthSpec<D>& spec) {
    Vec<D> lo, hi;
    wallBox(world.state().walls, lo, hi);
    RHIZO_RETURN_IF_ERROR(validateGrowthSpec(spec, lo, hi));
    RootGrower grower;
    grower.spec_ = spec;
    grower.isRootMaterial_.assign(world.state().materials.count(), 0);
    for (const RootSpec<D>& rs : spec.roots) {
        Root root;
        root.spec = rs;
        root.segment = rs.segmentLength;
        root.heading = rs.direction.normalized();
        root.nextBranchAt = rs.branching.basalZone;
        ContactParams rootSoil = world.state().materials.pair(0, 0);
        rootSoil.friction = rs.material.soilFriction;
        rootSoil.rollingFriction = rs.material.soilRollingFriction;
        std::vector<ContactParams> withEach(world.state().materials.count() + 1, rootSoil);
        auto mat = world.addMaterial(rs.material.density, withEach);
        if (!mat) return mat.status();
        root.material = *mat;
        grower.isRootMaterial_.push_back(1);
        auto bond = world.addBondParams(rs.material.bond);
        if (!bond) return bond.status();
        root.bondParam = *bond;
        grower.roots_.push_back(root);
        RHIZO_RETURN_IF_ERROR(
            grower.placeNode(world, grower.roots_.back(), rs.seed, 0.5 * rs.diameter, -1));
    }
    RHIZO_RETURN_IF_ERROR(world.setAdaptiveTimeStep(spec.maxTimeStep));
    return grower;
}

template <int D>
Status RootGrower<D>::placeNode(World<D>& world, Root& root, const Vec<D>& position,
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
    return Status::ok();
}

template <int D>
double RootGrower<D>::soilGap(const World<D>& world, const Vec<D>& x) const {
    const auto& ps = world.state().particles;
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (isRootMaterial_[ps.material[p]]) continue;
        gap = std::min(gap, (ps.position[p] - x).norm() - ps.radius[p]);
    }
    return gap;
}

template <int D>
bool RootGrower<D>::tipReady(const Root& root) const noexcept {
    return root.done.back() != 0;
}

template <int D>
bool RootGrower<D>::complete() const noexcept {
    for (const Root& r : roots_) {
        if (r.length + 0.5 * r.segment < r.spec.totalLength) return false;
        for (auto d : r.done) {
            if (!d) return false;
        }
    }
    return true;
}

template <int D>
Status RootGrower<D>::expand(World<D>& world, bool& changedMass) {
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
                RHIZO_RETURN_IF_ERROR(world.setRadius(root.nodes[k], next));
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
double RootGrower<D>::radialPressure(const World<D>& world, ParticleId node) const {
    const auto& w = world.state();
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    const std::int32_t k = world.indexOf(node);
    if (static_cast<std::size_t>(k) + 1 >= pl.iBegin.size()) return 0.0;  // not listed yet
    double sum = 0.0;
    for (std::int32_t c = pl.iBegin[k]; c < pl.iBegin[k + 1]; ++c) {
        const std::int32_t j = pl.j[c];
        if (isRootMaterial_[ps.material[j]]) continue;
        const Vec<D> n = (ps.position[j] - ps.position[k]).normalized();
        sum += std::fmax(0.0, pl.forceOnJ[c].dot(n));
    }
    for (std::int32_t m = pl.jBegin[k]; m < pl.jBegin[k + 1]; ++m) {
        const std::int32_t c = pl.jPairs[m];
        const std::int32_t i = pl.i[c];
        if (isRootMaterial_[ps.material[i]]) continue;
        const Vec<D> n = (ps.position[k] - ps.position[i]).normalized();
        sum += std::fmax(0.0, pl.forceOnJ[c].dot(n));
    }
    const double r = ps.radius[k];
    const double surface = D == 2 ? 2.0 * M_PI * r : 4.0 * M_PI * r * r;
    return sum / surface;
}

template <int D>
Vec<D> RootGrower<D>::tipResistance(const World<D>& world, const Root& root) const {
    const auto& w = world.state();
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    const std::int32_t tip = world.indexOf(root.nodes.back());
    Vec<D> r = Vec<D>::Zero();
    for (std::int32_t c = pl.iBegin[tip]; c < pl.iBegin[tip + 1]; ++c) {
        if (!isRootMaterial_[ps.material[pl.j[c]]]) r -= pl.forceOnJ[c];
    }
    for (std::int32_t k = pl.jBegin[tip]; k < pl.jBegin[tip + 1]; ++k) {
        const std::int32_t c = pl.jPairs[k];
        if (!isRootMaterial_[ps.material[pl.i[c]]]) r += pl.forceOnJ[c];
    }
    for (std::int32_t c = w.wallPairs.begin[tip]; c < w.wallPairs.begin[tip + 1]; ++c) {
        r -= w.wallPairs.forceOnWall[c];
    }
    if (root.spec.rule.lookAhead <= 0.0) return r;
    // Look-ahead: the lateral part of the force the soil would exert on a node of the size
    // about to be placed, one segment ahead (its axial part does not stall the tip: the node
    // is not there yet).
    const Vec<D> probe = ps.position[tip] + root.segment * root.heading;
    const double rp = root.spec.expansion.initialFraction * root.target.back();
    Vec<D> virtualForce = Vec<D>::Zero();
    const ContactParams& prm = w.materials.pair(root.material, 0);
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (isRootMaterial_[ps.material[p]]) continue;
        const Vec<D> d = probe - ps.position[p];
        const double dist = d.norm();
        const double overlap = rp + ps.radius[p] - dist;
        if (overlap <= 0.0 || dist == 0.0) continue;
        const ContactSprings s = resolveSprings<D>(prm, rp, ps.radius[p], 0.0, ps.invMass[p]);
        virtualForce += s.kn * overlap * d / dist;
    }
    const Vec<D> lateral = virtualForce - virtualForce.dot(root.heading) * root.heading;
    return r + root.spec.rule.lookAhead * lateral;
}

template <int D>
Status RootGrower<D>::growTips(World<D>& world, bool& placed) {
    Vec<D> lo, hi;
    wallBox(world.state().walls, lo, hi);
    for (std::size_t index = 0; index < roots_.size(); ++index) {
        Root& root = roots_[index];
        if (root.length + 0.5 * root.segment >= root.spec.totalLength || !tipReady(root)) continue;
        const auto& ps = world.state().particles;
        const std::int32_t tip = world.indexOf(root.nodes.back());
        const double rTip = root.target.back();
        const BondSection<D> section = bondSection<D>(root.spec.material.bond, rTip, rTip);
        const double bendingStiffness = root.spec.material.bond.modulus * section.inertia;
        const double growthForce = root.spec.rule.growthPressure * crossSection<D>(rTip);
        const bool deflect = root.stalls >= root.spec.rule.stallLimit;
        const HeadingChoice<D> choice =
            chooseHeading<D>(root.heading, spec_.gravitropismDirection, tipResistance(world, root),
                             root.segment, bendingStiffness, growthForce,
                             root.spec.rule.gravitropism, root.spec.rule, deflect, root.side);
        root.tipHistory.push_back(
            {world.state().step, root.length, choice.axial, choice.lateral, choice.stalled});
        if (choice.stalled) {
            ++root.stalls;
            root.wait.back() = std::max(1, root.spec.expansion.relaxSteps);
            root.done.back() = 0;
            continue;
        }
        // A node needs room to start: step back from a full segment (down to half of it) until
        // the nearest soil surface leaves it 10 % of its final radius; no room is a stall.
        double advanceBy = 0.0;
        Vec<D> next = ps.position[tip];
        for (int tryK = 0; tryK <= 5 && advanceBy == 0.0; ++tryK) {
            const double s = root.segment * (1.0 - 0.1 * tryK);
            const Vec<D> x = ps.position[tip] + s * choice.heading;
            if (soilGap(world, x) >= 0.1 * rTip) {
                advanceBy = s;
                next = x;
            }
        }
        if (advanceBy == 0.0) {
            ++root.stalls;
            root.wait.back() = std::max(1, root.spec.expansion.relaxSteps);
            root.done.back() = 0;
            root.tipHistory.back().stalled = true;
            continue;
        }
        if (deflect) root.side = -root.side;
        root.stalls = 0;
        const double diameter = root.spec.diameter - root.spec.taper * (root.length + advanceBy);
        bool inside = true;
        for (int a = 0; a < D; ++a)
            inside = inside && next[a] - lo[a] > rTip && hi[a] - next[a] > rTip;
        if (!inside) {  // the root reached the box: it stops growing there
            root.spec.totalLength = root.length;
            continue;
        }
        root.heading = choice.heading;
        RHIZO_RETURN_IF_ERROR(placeNode(world, root, next, 0.5 * diameter, root.nodes.back()));
        root.length += advanceBy;
        root.growthWork += std::max(0.0, choice.axial) * advanceBy;
        placed = true;
        if (root.spec.branching.enabled && root.order < root.spec.branching.maxOrder) {
            RHIZO_RETURN_IF_ERROR(branch(world, index));
        }
    }
    return Status::ok();
}

template <int D>
Status RootGrower<D>::branch(World<D>& world, std::size_t parentIndex) {
    for (;;) {
        Root& parent = roots_[parentIndex];
        const Branching& b = parent.spec.branching;
        if (parent.nextBranchAt > parent.length - b.apicalZone) return Status::ok();
        const auto k = static_cast<std::size_t>(
            std::clamp<long>(std::lround(parent.nextBranchAt / parent.segment), 0,
                             static_cast<long>(parent.nodes.size()) - 2));
        const int count = static_cast<int>((parent.nextBranchAt - b.basalZone) / b.spacing + 0.5);
        parent.nextBranchAt += b.spacing;
        const auto& ps = world.state().particles;
        const Vec<D> xk = ps.position[world.indexOf(parent.nodes[k])];
        const Vec<D> axis = (ps.position[world.indexOf(parent.nodes[k + 1])] - xk).normalized();
        const double side = (count % 2 == 0) ? 1.0 : -1.0;
        Root lateral;
        lateral.spec = parent.spec;
        lateral.spec.diameter = b.diameterRatio * 2.0 * parent.target[k];
        lateral.spec.taper = parent.spec.taper * b.diameterRatio;
        lateral.spec.totalLength = b.lateralLength;
        lateral.spec.rule.gravitropism = b.lateralGravitropism;
        lateral.spec.branching.enabled = parent.order + 1 < b.maxOrder;
        lateral.spec.anchorBase = false;
        lateral.segment = parent.segment * b.diameterRatio;
        lateral.spec.segmentLength = lateral.segment;
        lateral.material = parent.material;
        lateral.bondParam = parent.bondParam;
        lateral.order = parent.order + 1;
        lateral.parent = static_cast<std::int32_t>(parentIndex);
        lateral.attachNode = static_cast<std::int32_t>(k);
        lateral.nextBranchAt = b.basalZone;
        lateral.heading = turnBy(axis, side * b.insertionAngle, count);
        const double rLat = 0.5 * lateral.spec.diameter;
        const Vec<D> start = xk + (parent.target[k] + rLat) * lateral.heading;
        const ParticleId attach = parent.nodes[k];
        roots_.push_back(std::move(lateral));
        RHIZO_RETURN_IF_ERROR(placeNode(world, roots_.back(), start, rLat, attach));
    }
}

template <int D>
Status RootGrower<D>::advance(World<D>& world, std::int64_t steps) {
    for (std::int64_t k = 0; k < steps && !complete(); ++k) {
        if (world.exec().cancelRequested()) {
            return cancelled("growth cancelled at step " + std::to_string(world.state().step));
        }
        bool changedMass = false, placed = false;
        RHIZO_RETURN_IF_ERROR(expand(world, changedMass));
        RHIZO_RETURN_IF_ERROR(growTips(world, placed));
        RHIZO_RETURN_IF_ERROR(world.step());
    }
    return Status::ok();
}

template <int D>
Status RootGrower<D>::growAll(World<D>& world) {
    const std::int64_t start = world.state().step;
    RHIZO_RETURN_IF_ERROR(advance(world, spec_.maxSteps));
    if (!complete()) {
        return failedPrecondition(
            "growth did not complete within growth.maxSteps = " + std::to_string(spec_.maxSteps) +
            " steps (ran " + std::to_string(world.state().step - start) + ")");
    }
    return Status::ok();
}

template <int D>
std::vector<RootTrajectory<D>> RootGrower<D>::trajectories(const World<D>& world) const {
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
        t.length = 0.0;
        t.maxCurvature = 0.0;
        for (std::size_t k = 0; k < root.nodes.size(); ++k) {
            const std::int32_t i = world.indexOf(root.nodes[k]);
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
        out.push_back(std::move(t));
    }
    return out;
}

template class RootGrower<2>;
template class RootGrower<3>;

}  // namespace rhizo
