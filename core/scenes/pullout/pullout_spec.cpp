// Validation of pullout specs, the names of the enums, and chain trajectories for roots built
// directly (pullout.hpp).

#include <algorithm>
#include <cmath>

#include "core/base/format.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/pullout/pullout_state.hpp"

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

}  // namespace

template <int D>
Status validatePulloutNumbers(const PulloutSpec<D>& s) {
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

template <int D>
Status validatePulloutSpec(const World<D>& world, const std::vector<RootTrajectory<D>>& roots,
                           const PulloutSpec<D>& spec) {
    RHIZO_RETURN_IF_ERROR(validatePulloutNumbers(spec));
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

template Status validatePulloutNumbers<2>(const PulloutSpec<2>&);
template Status validatePulloutNumbers<3>(const PulloutSpec<3>&);
template Status validatePulloutSpec<2>(const World<2>&, const std::vector<RootTrajectory<2>>&,
                                       const PulloutSpec<2>&);
template Status validatePulloutSpec<3>(const World<3>&, const std::vector<RootTrajectory<3>>&,
                                       const PulloutSpec<3>&);
template RootTrajectory<2> chainTrajectory<2>(const World<2>&, const std::vector<ParticleId>&);
template RootTrajectory<3> chainTrajectory<3>(const World<3>&, const std::vector<ParticleId>&);

}  // namespace rhizo
