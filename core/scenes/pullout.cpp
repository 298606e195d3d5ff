// The pullout runner. The scene control between steps is serial and reads only the pair-list
// force slots and the bond store, so it adds nothing that depends on the thread count.
//
// Why the clamp force comes from the force slots and not from the clamped bodies' total force:
// the slots are the per-pair record every pass writes (contacts, bonds, walls), so the sum does
// not depend on how the integrator treats prescribed bodies. Pairs between two clamped nodes
// are internal to the clamp and cancel.

#include "core/scenes/pullout.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/format.hpp"
#include "core/scenes/pullout_analysis.hpp"

namespace rhizo {

const char* failureModeName(FailureMode mode) noexcept {
    switch (mode) {
        case FailureMode::kSlidingOut:
            return "sliding out";
        case FailureMode::kBreakage:
            return "breakage";
        case FailureMode::kMixed:
            return "mixed";
    }
    return "?";
}

const char* pulloutStopName(PulloutStop stop) noexcept {
    switch (stop) {
        case PulloutStop::kMaxDisplacement:
            return "max displacement";
        case PulloutStop::kRootOut:
            return "root out of the soil";
        case PulloutStop::kForceDrop:
            return "force fell below the fraction of the peak";
        case PulloutStop::kStepBudget:
            return "step budget";
    }
    return "?";
}

namespace {

Status badField(const std::string& field, double value, const std::string& unit,
                const std::string& rule) {
    return invalidArgument("pullout." + field + " = " + fmt(value) +
                           (unit.empty() ? "" : " " + unit) + ": " + rule);
}

template <int D>
Status validateNumbers(const PulloutSpec<D>& s) {
    if (!std::isfinite(s.velocity) || s.velocity <= 0.0) {
        return badField("velocity", s.velocity, "m/s", "must be finite and > 0");
    }
    if (!std::isfinite(s.maxDisplacement) || s.maxDisplacement <= 0.0) {
        return badField("maxDisplacement", s.maxDisplacement, "m", "must be finite and > 0");
    }
    if (!std::isfinite(s.sampleInterval) || s.sampleInterval <= 0.0 ||
        s.sampleInterval > s.maxDisplacement) {
        return badField("sampleInterval", s.sampleInterval, "m", "must be in (0, maxDisplacement]");
    }
    if (!(s.stopForceFraction >= 0.0 && s.stopForceFraction < 1.0)) {
        return badField("stopForceFraction", s.stopForceFraction, "", "must be in [0, 1)");
    }
    if (s.maxSteps < 1)
        return badField("maxSteps", static_cast<double>(s.maxSteps), "", "must be >= 1");
    if (!(s.quasiStaticLimit > 0.0)) {
        return badField("quasiStaticLimit", s.quasiStaticLimit, "", "must be > 0");
    }
    if (s.directionMode == PullDirection::kGiven &&
        (!s.direction.allFinite() || s.direction.norm() == 0.0)) {
        return invalidArgument("pullout.direction: must be finite and non-zero");
    }
    return Status::ok();
}

/// The clamped ids of a valid spec.
template <int D>
std::vector<ParticleId> clampedIds(const RootTrajectory<D>& root, const ClampSpec& c) {
    if (!c.particles.empty()) return c.particles;
    return {root.nodes.begin(), root.nodes.begin() + c.nodes};
}

}  // namespace

template <int D>
Status validatePulloutSpec(const World<D>& world, const std::vector<RootTrajectory<D>>& roots,
                           const PulloutSpec<D>& spec) {
    RHIZO_RETURN_IF_ERROR(validateNumbers(spec));
    const ClampSpec& c = spec.clamp;
    if (roots.empty()) {
        return invalidArgument("pullout.clamp.root = " + std::to_string(c.root) +
                               ": the start state has no root to pull");
    }
    if (c.root < 0 || c.root >= static_cast<std::int32_t>(roots.size())) {
        return invalidArgument("pullout.clamp.root = " + std::to_string(c.root) +
                               ": must be in [0, " + std::to_string(roots.size()) + ")");
    }
    const RootTrajectory<D>& root = roots[c.root];
    const auto nodeCount = static_cast<std::int32_t>(root.nodes.size());
    if (nodeCount < 2) {
        return invalidArgument("pullout.clamp.root = " + std::to_string(c.root) +
                               ": the root has " + std::to_string(nodeCount) +
                               " node(s); a pull needs at least 2");
    }
    for (ParticleId id : root.nodes) {
        if (world.indexOf(id) < 0) {
            return invalidArgument("pullout.clamp.root = " + std::to_string(c.root) + ": node id " +
                                   std::to_string(id) + " is not in the world");
        }
    }
    if (c.particles.empty()) {
        if (c.nodes < 1 || c.nodes >= nodeCount) {
            return invalidArgument("pullout.clamp.nodes = " + std::to_string(c.nodes) +
                                   ": must be in [1, " + std::to_string(nodeCount) +
                                   ") (the root has " + std::to_string(nodeCount) + " nodes)");
        }
        return Status::ok();
    }
    if (c.particles.size() >= root.nodes.size()) {
        return invalidArgument("pullout.clamp.particles: " + std::to_string(c.particles.size()) +
                               " ids clamp the whole root; leave at least one node free");
    }
    for (std::size_t k = 0; k < c.particles.size(); ++k) {
        if (std::find(root.nodes.begin(), root.nodes.end(), c.particles[k]) == root.nodes.end()) {
            return invalidArgument("pullout.clamp.particles[" + std::to_string(k) +
                                   "] = " + std::to_string(c.particles[k]) +
                                   ": not a node of root " + std::to_string(c.root));
        }
    }
    return Status::ok();
}

namespace {

/// Everything the pull resolves once at the start.
template <int D>
struct PullSetup {
    const RootTrajectory<D>* root = nullptr;
    BodySet clamp;
    BodySet roots;                           ///< every node of every root
    BodySet pulled;                          ///< the nodes of the pulled root
    std::vector<std::int32_t> segmentBonds;  ///< bond per consecutive pair, −1 if none intact
    std::vector<double> arcLength;           ///< of each segment's midpoint from the base [m]
    Vec<D> direction = Vec<D>::Zero();
    SoilState soil;
    double segmentLength = 0.0;
    double diameter = 0.0;
    Vec<D> clampStart = Vec<D>::Zero();
    Vec<D> tipStart = Vec<D>::Zero();
    std::size_t breaksAtStart = 0;
    PulloutEstimates estimates;
};

template <int D>
Vec<D> positionOf(const WorldState<D>& w, ParticleId id) {
    return w.particles.position[w.particles.indexOf(id)];
}

template <int D>
std::int32_t findBond(const WorldState<D>& w, ParticleId x, ParticleId y) {
    const ParticleId a = std::min(x, y), b = std::max(x, y);
    const auto& bs = w.bonds;
    for (std::size_t k = bs.size(); k-- > 0;) {
        if (bs.a[k] == a && bs.b[k] == b && !bs.broken[k]) return static_cast<std::int32_t>(k);
    }
    return -1;
}

template <int D>
PullSetup<D> setUp(const World<D>& world, const std::vector<RootTrajectory<D>>& roots,
                   const PulloutSpec<D>& spec) {
    const WorldState<D>& w = world.state();
    PullSetup<D> s;
    s.root = &roots[spec.clamp.root];
    const auto& nodes = s.root->nodes;
    s.clamp = BodySet::of(clampedIds(*s.root, spec.clamp));
    std::vector<ParticleId> all;
    for (const auto& r : roots) all.insert(all.end(), r.nodes.begin(), r.nodes.end());
    s.roots = BodySet::of(all);
    s.pulled = BodySet::of(nodes);
    double length = 0.0;
    for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
        s.segmentBonds.push_back(findBond(w, nodes[k], nodes[k + 1]));
        const double seg = (positionOf(w, nodes[k + 1]) - positionOf(w, nodes[k])).norm();
        s.arcLength.push_back(length + 0.5 * seg);
        length += seg;
    }
    s.segmentLength = length / static_cast<double>(nodes.size() - 1);
    switch (spec.directionMode) {
        case PullDirection::kAlongTopSegment:
            s.direction = (positionOf(w, nodes[0]) - positionOf(w, nodes[1])).normalized();
            break;
        case PullDirection::kVertical:
            s.direction = Vec<D>::Unit(D - 1);
            break;
        case PullDirection::kGiven:
            s.direction = spec.direction.normalized();
            break;
    }
    s.soil = measureSoilState(w, s.roots);
    s.diameter = 2.0 * w.particles.radius[w.particles.indexOf(s.clamp.ids.front())];
    s.clampStart = positionOf(w, s.clamp.ids.front());
    s.tipStart = positionOf(w, nodes.back());
    s.breaksAtStart = w.bonds.breaks.size();
    s.estimates = pulloutEstimates(w, *s.root, s.segmentBonds, s.soil);  // the start geometry
    return s;
}

template <int D>
std::vector<TensionPoint> tensionProfile(const WorldState<D>& w, const PullSetup<D>& s) {
    std::vector<TensionPoint> out;
    const auto& nodes = s.root->nodes;
    for (std::size_t k = 0; k < s.segmentBonds.size(); ++k) {
        const std::int32_t b = s.segmentBonds[k];
        const Vec<D> mid = 0.5 * (positionOf(w, nodes[k]) + positionOf(w, nodes[k + 1]));
        const bool broken = b < 0 || w.bonds.broken[b] != 0;
        out.push_back({static_cast<std::int32_t>(k), s.arcLength[k], s.soil.surface - mid[D - 1],
                       broken ? 0.0 : w.bonds.history[b].normalForce, broken});
    }
    return out;
}

/// The root's lowest point is above the soil surface.
template <int D>
bool rootOut(const WorldState<D>& w, const PullSetup<D>& s) {
    for (ParticleId id : s.root->nodes) {
        const std::int32_t p = w.particles.indexOf(id);
        if (w.particles.position[p][D - 1] - w.particles.radius[p] <= s.soil.surface) return false;
    }
    return true;
}

/// The pull in progress.
template <int D>
class PullRun {
  public:
    PullRun(const PulloutSpec<D>& spec, PullSetup<D> setup) : spec_(spec), s_(std::move(setup)) {}

    Status clampNodes(World<D>& world) {
        for (ParticleId id : s_.clamp.ids) {
            RHIZO_RETURN_IF_ERROR(world.setMotion(id, Motion::kPrescribed,
                                                  spec_.velocity * s_.direction, zeroSpin<D>()));
        }
        return Status::ok();
    }

    Status run(World<D>& world, const PulloutProgress& progress) {
        r_.direction = s_.direction;
        r_.clamped = s_.clamp.ids;
        r_.soilSurface = s_.soil.surface;
        r_.diameter = s_.diameter;
        r_.segmentLength = s_.segmentLength;
        while (true) {
            if (r_.steps >= spec_.maxSteps) {
                r_.stop = PulloutStop::kStepBudget;
                return Status::ok();
            }
            RHIZO_RETURN_IF_ERROR(world.run(1));
            ++r_.steps;
            afterStep(world.state());
            if (u_ - sampleStart_ >= spec_.sampleInterval) {
                const bool stop = sample(world.state());
                if (progress) progress(r_.series.back(), std::min(1.0, u_ / spec_.maxDisplacement));
                if (stop) return Status::ok();
            }
        }
    }

    PulloutResult<D> finish(const WorldState<D>& w) {
        if (count_ > 0) {  // the interval cut short by the step budget
            const PulloutStop stop = r_.stop;
            sample(w);
            r_.stop = stop;
        }
        r_.residualForce = residualForce(r_.series);
        r_.initialStiffness = initialStiffness(r_.series, r_.peakForce);
        const double area = D == 2 ? s_.diameter : 0.25 * M_PI * s_.diameter * s_.diameter;
        r_.strength = r_.peakForce / area;
        if (!r_.firstBreak.happened) {
            r_.mode = FailureMode::kSlidingOut;
        } else {
            r_.mode = r_.firstBreak.slip > s_.segmentLength ? FailureMode::kMixed
                                                            : FailureMode::kBreakage;
        }
        r_.inertialNumber = pullInertialNumber(spec_.velocity, s_.diameter, s_.soil);
        r_.quasiStatic = r_.inertialNumber <= spec_.quasiStaticLimit;
        if (!r_.quasiStatic) {
            r_.warning = "the pull was not quasi-static: inertial number " +
                         fmt(r_.inertialNumber) + " > " + fmt(spec_.quasiStaticLimit) +
                         " (v = " + fmt(spec_.velocity) + " m/s, mean soil stress " +
                         fmt(s_.soil.meanStress) + " Pa); lower the pull velocity";
        }
        r_.estimates = s_.estimates;
        return std::move(r_);
    }

  private:
    void afterStep(const WorldState<D>& w) {
        const double force = -forceOnSet(w, s_.clamp).dot(s_.direction);
        const double u = (positionOf(w, s_.clamp.ids.front()) - s_.clampStart).dot(s_.direction);
        r_.energy += force * (u - u_);
        u_ = u;
        forceSum_ += force;
        ++count_;
        recordBreaks(w);
        lastForce_ = force;
    }

    void recordBreaks(const WorldState<D>& w) {
        const auto& breaks = w.bonds.breaks;
        for (; seenBreaks_ < breaks.size(); ++seenBreaks_) {
            if (seenBreaks_ < s_.breaksAtStart) continue;
            const BondBreak<D>& br = breaks[seenBreaks_];
            if (!s_.roots.contains(br.a) || !s_.roots.contains(br.b)) continue;
            ++r_.brokenBonds;
            if (r_.firstBreak.happened) continue;
            FirstBreak<D>& f = r_.firstBreak;
            f.happened = true;
            const auto& nodes = s_.root->nodes;
            for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
                if (std::min(nodes[k], nodes[k + 1]) == br.a &&
                    std::max(nodes[k], nodes[k + 1]) == br.b) {
                    f.segment = static_cast<std::int32_t>(k);
                }
            }
            f.position = br.position;
            f.depth = s_.soil.surface - br.position[D - 1];
            f.mode = br.mode;
            f.tension = br.normalForce;
            f.force = lastForce_;  // this step's slot of the broken bond is already zero
            f.displacement = u_;
            f.slip = slip(w);
        }
    }

    double slip(const WorldState<D>& w) const {
        return (positionOf(w, s_.root->nodes.back()) - s_.tipStart).dot(s_.direction);
    }

    /// Closes the current interval; true when a stop rule fires.
    bool sample(const WorldState<D>& w) {
        const double force = forceSum_ / static_cast<double>(count_);
        r_.series.push_back({u_, force, slip(w), r_.brokenBonds});
        forceSum_ = 0.0;
        count_ = 0;
        sampleStart_ = u_;
        if (force > r_.peakForce) {
            r_.peakForce = force;
            r_.displacementAtPeak = u_;
            r_.tensionAtPeak = tensionProfile(w, s_);
        }
        if (u_ >= spec_.maxDisplacement) {
            r_.stop = PulloutStop::kMaxDisplacement;
            return true;
        }
        if (spec_.stopWhenOut && rootOut(w, s_)) {
            r_.rootOut = true;
            r_.stop = PulloutStop::kRootOut;
            return true;
        }
        if (spec_.stopForceFraction > 0.0 && r_.peakForce > 0.0 &&
            u_ > r_.displacementAtPeak + 1.5 * spec_.sampleInterval &&
            force < spec_.stopForceFraction * r_.peakForce) {
            r_.stop = PulloutStop::kForceDrop;
            return true;
        }
        return false;
    }

    const PulloutSpec<D>& spec_;
    PullSetup<D> s_;
    PulloutResult<D> r_;
    double u_ = 0.0;            ///< clamp displacement [m]
    double sampleStart_ = 0.0;  ///< u at the start of the interval [m]
    double forceSum_ = 0.0;     ///< Σ pull force over the interval [N]
    std::int64_t count_ = 0;    ///< steps in the interval
    double lastForce_ = 0.0;    ///< pull force of the previous step [N]
    std::size_t seenBreaks_ = 0;
};

}  // namespace

template <int D>
Result<PulloutResult<D>> runPullout(World<D>& world, const std::vector<RootTrajectory<D>>& roots,
                                    const PulloutSpec<D>& spec, const PulloutProgress& progress) {
    RHIZO_RETURN_IF_ERROR(validatePulloutSpec(world, roots, spec));
    PullRun<D> pull(spec, setUp(world, roots, spec));
    RHIZO_RETURN_IF_ERROR(pull.clampNodes(world));
    RHIZO_RETURN_IF_ERROR(pull.run(world, progress));
    return pull.finish(world.state());
}

template <int D>
RootTrajectory<D> chainTrajectory(const World<D>& world, const std::vector<ParticleId>& nodes) {
    RootTrajectory<D> t{};
    t.root = 0;
    t.parent = -1;
    t.attachNode = -1;
    t.order = 0;
    t.nodes = nodes;
    t.length = 0.0;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        const std::int32_t p = world.indexOf(nodes[k]);
        if (p < 0) continue;  // validatePulloutSpec reports it
        t.positions.push_back(world.state().particles.position[p]);
        t.radii.push_back(world.state().particles.radius[p]);
        if (t.positions.size() > 1) {
            t.length += (t.positions.back() - t.positions[t.positions.size() - 2]).norm();
        }
    }
    const double chord =
        t.positions.size() > 1 ? (t.positions.back() - t.positions.front()).norm() : 0.0;
    t.tortuosity = chord > 0.0 ? t.length / chord : 1.0;
    t.maxCurvature = 0.0;
    t.growthWork = 0.0;
    return t;
}

template Status validatePulloutSpec<2>(const World<2>&, const std::vector<RootTrajectory<2>>&,
                                       const PulloutSpec<2>&);
template Status validatePulloutSpec<3>(const World<3>&, const std::vector<RootTrajectory<3>>&,
                                       const PulloutSpec<3>&);
template Result<PulloutResult<2>> runPullout<2>(World<2>&, const std::vector<RootTrajectory<2>>&,
                                                const PulloutSpec<2>&, const PulloutProgress&);
template Result<PulloutResult<3>> runPullout<3>(World<3>&, const std::vector<RootTrajectory<3>>&,
                                                const PulloutSpec<3>&, const PulloutProgress&);
template RootTrajectory<2> chainTrajectory<2>(const World<2>&, const std::vector<ParticleId>&);
template RootTrajectory<3> chainTrajectory<3>(const World<3>&, const std::vector<ParticleId>&);

}  // namespace rhizo
