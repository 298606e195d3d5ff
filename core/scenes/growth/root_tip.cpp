/// GrowthRun<D>: the moving tip cap — its motion under the growth force, node insertion in the
/// channel it opens, heading decisions, the end of a root, and branching (root_growth.hpp).

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/contact/contact_law.hpp"
#include "core/scenes/growth/direction_rule.hpp"
#include "core/scenes/growth/root_geometry.hpp"
#include "core/scenes/growth/root_growth.hpp"

namespace rhizo {

using root_geometry::crossSection;

namespace {

/// The contact law's normal force [N] (2D: N/m) between a probe of radius `rp` and a grain of
/// radius `rg` at a virtual overlap `overlap` > 0 at rest (fresh history, no relative motion).
template <class Law, int D>
double virtualNormalForce(const ContactParams& p, double rp, double rg, double invMassP,
                          double invMassG, double overlap) noexcept {
    const ContactSprings springs = Law::springs(p, rp, rg, invMassP, invMassG);
    ContactGeometry<D> g;
    g.normal = Vec<D>::Unit(0);
    g.overlap = overlap;
    g.armI = rp - 0.5 * overlap;
    g.armJ = rg - 0.5 * overlap;
    g.effRadius = effectiveRadius(rp, rg);
    const ContactMotion<D> still{Vec<D>::Zero(), zeroSpin<D>()};
    typename Law::History h = Law::History::zero();
    return Law::evaluate(springs, p, g, still, h, 0.0).forceOnJ.dot(g.normal);
}

/// What a probe of radius `rp` at `probe` overlaps among the grains `near` (dense indices): the
/// contact law's normal spring at each virtual overlap times the share of its push that points
/// against t̂, summed separately over free grains and over bodies that cannot move, and the free
/// grains it overlaps. `tip` (dense index) is the cap, whose material and mass the probe takes.
template <int D>
struct ProbeOverlap {
    double freeSpring = 0.0;   ///< [N] (2D: N/m)
    double fixedSpring = 0.0;  ///< [N] (2D: N/m)
    std::vector<std::int32_t> members;
};

template <class Law, int D>
ProbeOverlap<D> probeOverlap(const WorldState<D>& w, std::int32_t tip, double rp,
                             const std::vector<std::int32_t>& near, const Vec<D>& probe,
                             const Vec<D>& t) {
    const auto& ps = w.particles;
    ProbeOverlap<D> out;
    for (const std::int32_t p : near) {
        const Vec<D> d = probe - ps.position[p];  // from the grain to the probe
        const double dist = d.norm();
        const double overlap = rp + ps.radius[p] - dist;
        if (overlap <= 0.0 || dist == 0.0) continue;
        const double against = -d.dot(t) / dist;  // share of its push along −t̂
        if (against <= 0.0) continue;
        const ContactParams& prm = w.materials.pair(ps.material[tip], ps.material[p]);
        const double spring =
            against * virtualNormalForce<Law, D>(prm, rp, ps.radius[p], ps.invMass[tip],
                                                 ps.invMass[p], overlap);
        if (ps.motion[p] == Motion::kFree) {
            out.freeSpring += spring;
            out.members.push_back(p);
        } else {
            out.fixedSpring += spring;
        }
    }
    return out;
}

/// The soil grains (dense indices) within `reach` [m] of `x` plus their own radius.
template <int D>
std::vector<std::int32_t> grainsNear(const WorldState<D>& w,
                                     const std::vector<std::uint8_t>& isRoot, const Vec<D>& x,
                                     double reach) {
    const auto& ps = w.particles;
    std::vector<std::int32_t> near;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (isRoot[ps.material[p]]) continue;
        const double r = reach + ps.radius[p];
        if ((ps.position[p] - x).squaredNorm() < r * r)
            near.push_back(static_cast<std::int32_t>(p));
    }
    return near;
}

/// How far the cap runs past a node point before the node is inserted there [m]: far enough
/// that the node lies in the channel the cap swept, short enough that the soil has no time to
/// flow back into the cap's wake (in loose soil it does within a few millimetres of travel).
double capLead(double capRadius) { return 0.25 * capRadius; }

}  // namespace

template <int D>
Status GrowthRun<D>::placeCap(World<D>& world, Root& root, const Vec<D>& position) {
    root.capRadius = root.spec.expansion.initialFraction * 0.5 * diameterAt(root, root.length);
    const double gap = soilGap(world, position);
    ParticleSpec<D> cap;
    cap.position = position;
    cap.radius = std::clamp(gap, 0.05 * root.capRadius, root.capRadius);
    cap.material = root.capMaterial;
    cap.motion = Motion::kPrescribed;
    auto id = world.addParticle(cap);
    if (!id) return id.status();
    root.cap = *id;
    root.capVelocity = Vec<D>::Zero();
    return Status::ok();
}

template <int D>
Status GrowthRun<D>::setCapVelocity(World<D>& world, Root& root, const Vec<D>& velocity) {
    if (velocity == root.capVelocity) return Status::ok();
    root.capVelocity = velocity;
    return world.setMotion(root.cap, Motion::kPrescribed, velocity, zeroSpin<D>());
}

template <int D>
Status GrowthRun<D>::growTips(World<D>& world) {
    // Index loop: branching appends roots (a new lateral's cap starts moving next step).
    const std::size_t count = roots_.size();
    for (std::size_t index = 0; index < count; ++index) {
        if (roots_[index].cap >= 0) RHIZO_RETURN_IF_ERROR(moveCap(world, index));
    }
    return Status::ok();
}

template <int D>
Status GrowthRun<D>::moveCap(World<D>& world, std::size_t index) {
    Root& root = roots_[index];
    const ExpansionSchedule& e = root.spec.expansion;
    const auto& ps = world.state().particles;
    const std::int32_t k = world.indexOf(root.cap);
    const double r = ps.radius[k];
    if (r < root.capRadius) {  // a cap that started in a narrow pore opens it first
        if (radialPressure(world, root.cap) >= root.spec.rule.growthPressure) {
            if (++root.capHeld > 20 * std::max(1, e.relaxSteps)) root.capRadius = r;
            return Status::ok();
        }
        return expandBody(world, root, root.cap,
                          std::min(root.capRadius, r * (1.0 + e.maxStrainPerStep)));
    }
    if (root.headingPending) {
        root.headingPending = false;
        RHIZO_RETURN_IF_ERROR(decideHeading(world, root, false));
        if (root.cap < 0) return Status::ok();
    }
    const Vec<D> resistance = tipResistance(world, root);
    const double axial = -resistance.dot(root.heading);
    if (axial >= root.spec.rule.growthPressure * crossSection<D>(root.capRadius)) {
        // The cap cannot advance. It stops for one relaxation period, in which a dynamic peak
        // of its force decays; a force that persists is a jam: re-choose, or end there.
        if (!root.stalling) {  // a stall's onset: logged once until the cap moves on
            root.stalling = true;
            root.stallFrom = ps.position[k];
            const double lateral = (resistance + axial * root.heading).norm();
            root.tipHistory.push_back({world.state().step, root.length, axial, lateral, true, 0.0});
        }
        if (root.heldSteps == 0) RHIZO_RETURN_IF_ERROR(setCapVelocity(world, root, Vec<D>::Zero()));
        if (++root.heldSteps <= e.relaxSteps) return Status::ok();
        root.heldSteps = 0;
        root.tried.push_back(root.heading);
        if (root.deflections >= root.spec.rule.deflectLimit) {
            root.stopped = 1;
            return finishRoot(world, root);
        }
        ++root.deflections;
        return decideHeading(world, root, true);
    }
    root.heldSteps = 0;    // the soil let go while the cap held
    root.deflections = 0;  // the cap moves: the re-choices in a row end here
    if (root.stalling && (ps.position[k] - root.stallFrom).norm() >= 0.25 * r) {
        root.stalling = false;  // the cap has moved on: every heading may be tried again
        root.tried.clear();
    }
    const Vec<D> remaining = root.goal - ps.position[k];
    const double distance = remaining.norm();
    if (distance <= 1e-9 * root.segment) {
        RHIZO_RETURN_IF_ERROR(setCapVelocity(world, root, Vec<D>::Zero()));
        return capArrived(world, index);
    }
    // The velocity is set when the cap (re)starts and on the final approach only: the cap runs
    // straight at its goal, and a velocity change costs a neighbour rebuild.
    const double dt = world.state().settings.timeStep;
    const double speed = std::min(root.spec.elongationRate, distance / dt);
    root.growthWork += std::max(0.0, axial) * speed * dt;
    if (root.capVelocity == Vec<D>::Zero() || speed < root.spec.elongationRate) {
        return setCapVelocity(world, root, remaining * (speed / distance));
    }
    return Status::ok();
}

template <int D>
Status GrowthRun<D>::capArrived(World<D>& world, std::size_t index) {
    Root& root = roots_[index];
    if (root.finalSegment) return finishRoot(world, root);
    const bool first = root.nodes.empty();  // a lateral's base node adds no length
    const double along = root.length + (first ? 0.0 : root.segment);
    RHIZO_RETURN_IF_ERROR(
        placeNode(world, root, root.nextPoint, 0.5 * diameterAt(root, along), root.lastNode));
    root.length = along;
    root.lastNode = root.nodes.back();
    root.segmentHeading = root.heading;
    RHIZO_RETURN_IF_ERROR(decideHeading(world, root, false));
    if (root.spec.branching.enabled && root.order < root.spec.branching.maxOrder) {
        RHIZO_RETURN_IF_ERROR(branch(world, index));  // may reallocate roots_
    }
    return Status::ok();
}

template <int D>
Status GrowthRun<D>::decideHeading(World<D>& world, Root& root, bool stalled) {
    const DirectionRule& rule = root.spec.rule;
    const double rNext = 0.5 * diameterAt(root, root.length + root.segment);
    const BondSection<D> section = bondSection<D>(root.spec.material.bond, rNext, rNext);
    const double tipStiffness =
        rule.growingZoneStiffness * root.spec.material.bond.modulus * section.inertia;
    const double growthForce = rule.growthPressure * crossSection<D>(root.capRadius);
    const Vec<D> free = freeGrowthHeading<D>(root.segmentHeading, spec_.gravitropismDirection,
                                             rule.gravitropism, root.segment, rule.maxTurn);
    // After a stall the fan turns on from the heading the cap stalled on.
    const std::vector<Vec<D>> candidates = candidateHeadings<D>(
        stalled ? root.heading : root.segmentHeading, free, spec_.gravitropismDirection, rule);
    const std::vector<double> impedance = impedanceAhead(world, root, candidates);
    std::vector<double> offFree(candidates.size());
    std::vector<std::uint8_t> excluded(candidates.size(), 0);
    const double halfStep = 0.5 * rule.maxTurn / rule.candidates;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
        offFree[c] = angleBetween<D>(candidates[c], free);
        for (const Vec<D>& t : root.tried) {
            if (angleBetween<D>(candidates[c], t) < halfStep) excluded[c] = 1;
        }
    }
    const HeadingPick pick =
        leastCostHeading(impedance, offFree, excluded, growthForce,
                         bendingCoefficient(tipStiffness, growthForce, root.segment));
    if (pick.index < 0) {  // it has stalled on every candidate: the soil has won
        root.stopped = 1;
        return finishRoot(world, root);
    }
    const Vec<D> chosen = candidates[static_cast<std::size_t>(pick.index)];
    {  // the soil's force on the cap as the new heading starts, and the turn to it
        const Vec<D> r = tipResistance(world, root);
        const double axial = -r.dot(chosen);
        double turn = angleBetween<D>(root.heading, chosen);
        if constexpr (D == 2) {
            if (root.heading.x() * chosen.y() - root.heading.y() * chosen.x() < 0.0) turn = -turn;
        }
        root.tipHistory.push_back(
            {world.state().step, root.length, axial, (r + axial * chosen).norm(), false, turn});
    }
    root.heading = chosen;
    const Vec<D> next = world.state().particles.position[world.indexOf(root.lastNode)] +
                        root.segment * root.heading;
    root.finalSegment = root.length + 1.5 * root.segment >= root.spec.totalLength;
    const Vec<D> goal = root.finalSegment ? next : next + capLead(root.capRadius) * root.heading;
    Vec<D> lo, hi;
    root_geometry::wallBounds(world.state().walls, lo, hi);
    if (!root_geometry::insideBounds<D>(next, rNext, lo, hi) ||
        !root_geometry::insideBounds<D>(goal, root.capRadius, lo, hi)) {
        return finishRoot(world, root);  // the root reached the box: it stops growing there
    }
    root.nextPoint = next;
    root.goal = goal;
    return setCapVelocity(world, root, Vec<D>::Zero());  // restarts towards the new goal
}

template <int D>
Status GrowthRun<D>::finishRoot(World<D>& world, Root& root) {
    RHIZO_RETURN_IF_ERROR(setCapVelocity(world, root, Vec<D>::Zero()));
    RHIZO_RETURN_IF_ERROR(world.setMotion(root.cap, Motion::kFree, Vec<D>::Zero(), zeroSpin<D>()));
    auto bond = world.addBond({root.lastNode, root.cap, root.bondParam});
    if (!bond) return bond.status();
    const auto& ps = world.state().particles;
    const std::int32_t k = world.indexOf(root.cap);
    if (!root.nodes.empty()) {
        root.length += (ps.position[k] - ps.position[world.indexOf(root.lastNode)]).norm();
    }
    root.nodes.push_back(root.cap);
    root.target.push_back(std::max(ps.radius[k], 0.5 * diameterAt(root, root.length)));
    root.level.push_back(ps.radius[k]);
    root.wait.push_back(root.spec.expansion.relaxSteps);
    root.done.push_back(0);
    root.held.push_back(0);
    if (root.nodes.size() > 1)
        RHIZO_RETURN_IF_ERROR(refreshMass(world, root, root.nodes.size() - 2));
    RHIZO_RETURN_IF_ERROR(refreshMass(world, root, root.nodes.size() - 1));
    root.lastNode = root.cap;
    root.cap = -1;
    root.spec.totalLength = root.length;
    return Status::ok();
}

template <int D>
Vec<D> GrowthRun<D>::tipResistance(const World<D>& world, const Root& root) const {
    const auto& w = world.state();
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    const std::int32_t tip = world.indexOf(root.cap);
    Vec<D> r = Vec<D>::Zero();
    if (static_cast<std::size_t>(tip) + 1 < pl.iBegin.size()) {  // listed already
        for (std::int32_t c = pl.iBegin[tip]; c < pl.iBegin[tip + 1]; ++c) {
            if (!isRootMaterial_[ps.material[pl.j[c]]]) r -= pl.forceOnJ[c];
        }
        for (std::int32_t k = pl.jBegin[tip]; k < pl.jBegin[tip + 1]; ++k) {
            const std::int32_t c = pl.jPairs[k];
            if (!isRootMaterial_[ps.material[pl.i[c]]]) r += pl.forceOnJ[c];
        }
    }
    if (static_cast<std::size_t>(tip) + 1 < w.wallPairs.begin.size()) {
        for (std::int32_t c = w.wallPairs.begin[tip]; c < w.wallPairs.begin[tip + 1]; ++c) {
            r -= w.wallPairs.forceOnWall[c];
        }
    }
    return r;
}

template <int D>
std::vector<double> GrowthRun<D>::impedanceAhead(const World<D>& world, const Root& root,
                                                 const std::vector<Vec<D>>& candidates) const {
    const auto& w = world.state();
    const auto& ps = w.particles;
    const std::int32_t tip = world.indexOf(root.cap);
    const Vec<D> x = ps.position[tip];
    const double rp = root.capRadius;
    // The grains a probe can reach.
    const std::vector<std::int32_t> near = grainsNear<D>(w, isRootMaterial_, x, root.segment + rp);
    // Station 0 is the cap itself: the force its contacts carry now, along −t̂.
    const Vec<D> onCap = tipResistance(world, root);
    std::vector<double> impedance(candidates.size(), 0.0);
    for (std::size_t c = 0; c < candidates.size(); ++c) {
        impedance[c] = std::max(0.0, -onCap.dot(candidates[c]));
    }
    // The density factor exp(C2·D_r) of the soil in a window one root diameter in radius just
    // ahead of the cap along each candidate (direction_rule.hpp).
    const DirectionRule& rule = root.spec.rule;
    std::vector<double> factor(candidates.size(), 1.0);
    if (rule.densityExponent > 0.0) {
        const double window = diameterAt(root, root.length + root.segment);
        const double ahead = rp + window;
        const PackingLimits limits = packingLimits<D>(rule);
        const std::vector<std::int32_t> around =
            grainsNear<D>(w, isRootMaterial_, x, ahead + window);
        for (std::size_t c = 0; c < candidates.size(); ++c) {
            const double phi =
                windowSolidFraction<D>(std::span<const Vec<D>>(ps.position.data(), ps.size()),
                                       std::span<const double>(ps.radius.data(), ps.size()), around,
                                       x + ahead * candidates[c], window);
            factor[c] = densityFactor(relativeDensity(phi, limits.loosest, limits.densest),
                                      rule.densityExponent);
        }
    }
    withLaw<D>(w.settings.contactModel, [&](auto law) {
        using Law = typename decltype(law)::type;
        for (std::size_t c = 0; c < candidates.size(); ++c) {
            for (double station : {0.5, 1.0}) {
                const Vec<D> probe = x + station * root.segment * candidates[c];
                const ProbeOverlap<D> o =
                    probeOverlap<Law, D>(w, tip, rp, near, probe, candidates[c]);
                const double free =
                    o.members.empty()
                        ? 0.0
                        : std::min(o.freeSpring, packingHold(world, o.members, candidates[c]));
                impedance[c] = std::max(impedance[c], o.fixedSpring + factor[c] * free);
            }
        }
    });
    return impedance;
}

template <int D>
double GrowthRun<D>::packingHold(const World<D>& world, const std::vector<std::int32_t>& set,
                                 const Vec<D>& t) const {
    const auto& w = world.state();
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    auto inSet = [&](std::int32_t p) { return std::find(set.begin(), set.end(), p) != set.end(); };
    // The part of a contact force on a member that pushes it back against t̂.
    auto against = [&](const Vec<D>& onMember) { return std::max(0.0, -onMember.dot(t)); };
    double sum = 0.0;
    for (const std::int32_t g : set) {
        const auto q = static_cast<std::size_t>(g);
        if (q + 1 < pl.iBegin.size()) {
            for (std::int32_t c = pl.iBegin[q]; c < pl.iBegin[q + 1]; ++c) {
                const std::int32_t other = pl.j[c];
                if (isRootMaterial_[ps.material[other]] || inSet(other)) continue;
                sum += against(-pl.forceOnJ[c]);
            }
            for (std::int32_t k = pl.jBegin[q]; k < pl.jBegin[q + 1]; ++k) {
                const std::int32_t c = pl.jPairs[k];
                const std::int32_t other = pl.i[c];
                if (isRootMaterial_[ps.material[other]] || inSet(other)) continue;
                sum += against(pl.forceOnJ[c]);
            }
        }
        if (q + 1 < w.wallPairs.begin.size()) {
            for (std::int32_t c = w.wallPairs.begin[q]; c < w.wallPairs.begin[q + 1]; ++c) {
                sum += against(-w.wallPairs.forceOnWall[c]);
            }
        }
    }
    return sum;
}

template <int D>
Status GrowthRun<D>::branch(World<D>& world, std::size_t parentIndex) {
    for (;;) {
        Root& parent = roots_[parentIndex];
        const Branching& b = parent.spec.branching;
        if (parent.nodes.size() < 2 || parent.nextBranchAt > parent.length - b.apicalZone) {
            return Status::ok();
        }
        const auto k = static_cast<std::size_t>(
            std::clamp<long>(std::lround(parent.nextBranchAt / parent.segment), 0,
                             static_cast<long>(parent.nodes.size()) - 2));
        const int count = static_cast<int>((parent.nextBranchAt - b.basalZone) / b.spacing + 0.5);
        parent.nextBranchAt += b.spacing;
        const auto& ps = world.state().particles;
        const std::int32_t base = world.indexOf(parent.nodes[k]);
        const Vec<D> xk = ps.position[base];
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
        lateral.capMaterial = parent.capMaterial;
        lateral.bondParam = parent.bondParam;
        lateral.order = parent.order + 1;
        lateral.parent = static_cast<std::int32_t>(parentIndex);
        lateral.attachNode = static_cast<std::int32_t>(k);
        lateral.nextBranchAt = b.basalZone;
        lateral.heading = root_geometry::turnBy(axis, side * b.insertionAngle, count);
        lateral.segmentHeading = lateral.heading;
        lateral.headingPending = false;  // the insertion angle sets the first segment
        lateral.lastNode = parent.nodes[k];
        const double rLat = 0.5 * lateral.spec.diameter;
        lateral.nextPoint = xk + (parent.target[k] + rLat) * lateral.heading;
        lateral.goal = lateral.nextPoint +
                       capLead(lateral.spec.expansion.initialFraction * rLat) * lateral.heading;
        // The cap starts inside the parent node, touching its surface from within.
        const double rParent = ps.radius[base];
        const double capRadius = lateral.spec.expansion.initialFraction * rLat;
        const Vec<D> start = xk + std::max(0.1 * rParent, rParent - capRadius) * lateral.heading;
        roots_.push_back(std::move(lateral));
        RHIZO_RETURN_IF_ERROR(placeCap(world, roots_.back(), start));
    }
}

// Explicit instantiations (the class is instantiated in root_growth.cpp; these members live here).
template Status GrowthRun<2>::placeCap(World<2>&, Root&, const Vec2&);
template Status GrowthRun<2>::setCapVelocity(World<2>&, Root&, const Vec2&);
template Status GrowthRun<2>::growTips(World<2>&);
template Status GrowthRun<2>::moveCap(World<2>&, std::size_t);
template Status GrowthRun<2>::capArrived(World<2>&, std::size_t);
template Status GrowthRun<2>::decideHeading(World<2>&, Root&, bool);
template Status GrowthRun<2>::finishRoot(World<2>&, Root&);
template Vec2 GrowthRun<2>::tipResistance(const World<2>&, const Root&) const;
template Status GrowthRun<2>::branch(World<2>&, std::size_t);
template std::vector<double> GrowthRun<2>::impedanceAhead(const World<2>&, const Root&,
                                                          const std::vector<Vec2>&) const;
template double GrowthRun<2>::packingHold(const World<2>&, const std::vector<std::int32_t>&,
                                          const Vec2&) const;
template Status GrowthRun<3>::placeCap(World<3>&, Root&, const Vec3&);
template Status GrowthRun<3>::setCapVelocity(World<3>&, Root&, const Vec3&);
template Status GrowthRun<3>::growTips(World<3>&);
template Status GrowthRun<3>::moveCap(World<3>&, std::size_t);
template Status GrowthRun<3>::capArrived(World<3>&, std::size_t);
template Status GrowthRun<3>::decideHeading(World<3>&, Root&, bool);
template Status GrowthRun<3>::finishRoot(World<3>&, Root&);
template Vec3 GrowthRun<3>::tipResistance(const World<3>&, const Root&) const;
template Status GrowthRun<3>::branch(World<3>&, std::size_t);
template std::vector<double> GrowthRun<3>::impedanceAhead(const World<3>&, const Root&,
                                                          const std::vector<Vec3>&) const;
template double GrowthRun<3>::packingHold(const World<3>&, const std::vector<std::int32_t>&,
                                          const Vec3&) const;

}  // namespace rhizo
