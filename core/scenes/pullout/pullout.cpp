// The pullout runner. The scene control between steps is serial and reads only the pair-list
// force slots and the bond store, so it adds nothing that depends on the thread count.
//
// Why the clamp force comes from the force slots and not from the clamped bodies' total force:
// the slots are the per-pair record every pass writes (contacts, bonds, walls), so the sum does
// not depend on how the integrator treats prescribed bodies. Pairs between two clamped nodes
// are internal to the clamp and cancel.

#include "core/scenes/pullout/pullout.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/format.hpp"
#include "core/scenes/pullout/pullout_analysis.hpp"
#include "core/scenes/pullout/pullout_state.hpp"
#include "core/scenes/scene_run.hpp"

namespace rhizo {

namespace {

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
    const RootTrajectory<D>& root = roots[spec.clamp.root];
    s.nodes = root.nodes;
    const auto& nodes = s.nodes;
    s.clamp = BodySet::of(clampedIds(root, spec.clamp));
    std::vector<ParticleId> all;
    for (const auto& r : roots) all.insert(all.end(), r.nodes.begin(), r.nodes.end());
    s.roots = BodySet::of(all);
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
    s.estimates = pulloutEstimates(w, root, s.segmentBonds, s.soil);  // the start geometry
    return s;
}

template <int D>
std::vector<TensionPoint> tensionProfile(const WorldState<D>& w, const PullSetup<D>& s) {
    std::vector<TensionPoint> out;
    for (std::size_t k = 0; k < s.segmentBonds.size(); ++k) {
        const std::int32_t b = s.segmentBonds[k];
        const Vec<D> mid = 0.5 * (positionOf(w, s.nodes[k]) + positionOf(w, s.nodes[k + 1]));
        const bool broken = b < 0 || w.bonds.broken[b] != 0;
        out.push_back({static_cast<std::int32_t>(k), s.arcLength[k], s.soil.surface - mid[D - 1],
                       broken ? 0.0 : w.bonds.history[b].normalForce, broken});
    }
    return out;
}

/// The root's lowest point is above the soil surface.
template <int D>
bool rootOut(const WorldState<D>& w, const PullSetup<D>& s) {
    for (ParticleId id : s.nodes) {
        const std::int32_t p = w.particles.indexOf(id);
        if (w.particles.position[p][D - 1] - w.particles.radius[p] <= s.soil.surface) return false;
    }
    return true;
}

template <int D>
double slipOf(const WorldState<D>& w, const PullSetup<D>& s) {
    return (positionOf(w, s.nodes.back()) - s.tipStart).dot(s.direction);
}

template <int D>
void recordBreaks(const WorldState<D>& w, PullState<D>& st) {
    const PullSetup<D>& s = st.setup;
    PulloutResult<D>& r = st.result;
    const auto& breaks = w.bonds.breaks;
    for (; st.seenBreaks < breaks.size(); ++st.seenBreaks) {
        if (st.seenBreaks < s.breaksAtStart) continue;
        const BondBreak<D>& br = breaks[st.seenBreaks];
        if (!s.roots.contains(br.a) || !s.roots.contains(br.b)) continue;
        ++r.brokenBonds;
        if (r.firstBreak.happened) continue;
        FirstBreak<D>& f = r.firstBreak;
        f.happened = true;
        for (std::size_t k = 0; k + 1 < s.nodes.size(); ++k) {
            if (std::min(s.nodes[k], s.nodes[k + 1]) == br.a &&
                std::max(s.nodes[k], s.nodes[k + 1]) == br.b) {
                f.segment = static_cast<std::int32_t>(k);
            }
        }
        f.position = br.position;
        f.depth = s.soil.surface - br.position[D - 1];
        f.mode = br.mode;
        f.tension = br.normalForce;
        f.force = st.lastForce;  // this step's slot of the broken bond is already zero
        f.displacement = st.u;
        f.slip = slipOf(w, s);
    }
}

template <int D>
void afterStep(const WorldState<D>& w, PullState<D>& st) {
    const PullSetup<D>& s = st.setup;
    const double force = -forceOnSet(w, s.clamp).dot(s.direction);
    const double u = (positionOf(w, s.clamp.ids.front()) - s.clampStart).dot(s.direction);
    st.result.energy += force * (u - st.u);
    st.u = u;
    st.forceSum += force;
    ++st.count;
    recordBreaks(w, st);
    st.lastForce = force;
}

/// Closes the current interval; true when a stop rule fires.
template <int D>
bool sample(const WorldState<D>& w, PullState<D>& st) {
    const PulloutSpec<D>& spec = st.spec;
    PulloutResult<D>& r = st.result;
    const double force = st.forceSum / static_cast<double>(st.count);
    const double area = rootLateralArea<D>(st.setup.estimates);
    const double shaft = area > 0.0 ? lateralNormalForceOnChain(w, st.setup.nodes) / area : 0.0;
    r.series.push_back({st.u, force, slipOf(w, st.setup), r.brokenBonds, shaft});
    st.forceSum = 0.0;
    st.count = 0;
    st.sampleStart = st.u;
    if (force > r.peakForce) {
        r.peakForce = force;
        r.displacementAtPeak = st.u;
        r.tensionAtPeak = tensionProfile(w, st.setup);
        r.rootNormalStressAtPeak = area > 0.0 ? normalForceOnSet(w, st.setup.roots) / area : 0.0;
        r.rootShaftNormalStressAtPeak = shaft;
    }
    if (st.u >= spec.maxDisplacement) {
        r.stop = PulloutStop::kMaxDisplacement;
        return true;
    }
    if (spec.stopWhenOut && rootOut(w, st.setup)) {
        r.rootOut = true;
        r.stop = PulloutStop::kRootOut;
        return true;
    }
    if (spec.stopForceFraction > 0.0 && r.peakForce > 0.0 &&
        st.u > r.displacementAtPeak + 1.5 * spec.sampleInterval &&
        force < spec.stopForceFraction * r.peakForce) {
        r.stop = PulloutStop::kForceDrop;
        return true;
    }
    return false;
}

}  // namespace

template <int D>
PulloutRun<D>::PulloutRun(std::unique_ptr<PullState<D>> state) : s_(std::move(state)) {}
template <int D>
PulloutRun<D>::PulloutRun(PulloutRun&&) noexcept = default;
template <int D>
PulloutRun<D>& PulloutRun<D>::operator=(PulloutRun&&) noexcept = default;
template <int D>
PulloutRun<D>::~PulloutRun() = default;

template <int D>
Result<PulloutRun<D>> PulloutRun<D>::start(World<D>& world,
                                           const std::vector<RootTrajectory<D>>& roots,
                                           const PulloutSpec<D>& spec) {
    RHIZO_RETURN_IF_ERROR(validatePulloutSpec(world, roots, spec));
    auto st = std::make_unique<PullState<D>>();
    st->spec = spec;
    st->setup = setUp(world, roots, spec);
    const PullSetup<D>& s = st->setup;
    for (ParticleId id : s.clamp.ids) {
        RHIZO_RETURN_IF_ERROR(
            world.setMotion(id, Motion::kPrescribed, spec.velocity * s.direction, zeroSpin<D>()));
    }
    PulloutResult<D>& r = st->result;
    r.direction = s.direction;
    r.clamped = s.clamp.ids;
    r.soilSurface = s.soil.surface;
    r.diameter = s.diameter;
    r.segmentLength = s.segmentLength;
    r.estimates = s.estimates;
    return PulloutRun(std::move(st));
}

template <int D>
bool PulloutRun<D>::finished() const noexcept {
    return s_->finished;
}

template <int D>
Status PulloutRun<D>::advance(World<D>& world, std::int64_t steps,
                              const PulloutProgress& progress) {
    PullState<D>& st = *s_;
    for (std::int64_t k = 0; k < steps && !st.finished; ++k) {
        if (st.result.steps >= st.spec.maxSteps) {
            st.result.stop = PulloutStop::kStepBudget;
            st.finished = true;
            break;
        }
        RHIZO_RETURN_IF_ERROR(world.run(1));
        ++st.result.steps;
        afterStep(world.state(), st);
        if (st.u - st.sampleStart >= st.spec.sampleInterval) {
            st.finished = sample(world.state(), st);
            if (progress) {
                progress(st.result.series.back(), std::min(1.0, st.u / st.spec.maxDisplacement));
            }
        }
    }
    return Status::ok();
}

template <int D>
PulloutResult<D> PulloutRun<D>::result() const {
    const PullState<D>& st = *s_;
    const PullSetup<D>& s = st.setup;
    PulloutResult<D> r = st.result;
    r.residualForce = residualForce(r.series);
    r.initialStiffness = initialStiffness(r.series, r.peakForce);
    const double circle = 0.25 * M_PI * s.diameter * s.diameter;  // [m²]
    constexpr double kThickness = 1.0;                            // of a 2D slice [m]
    r.strengthWidth = r.peakForce / (D == 2 ? s.diameter * kThickness : circle);
    r.strengthSection = r.peakForce * (D == 2 ? kThickness : 1.0) / circle;
    r.strength = r.strengthWidth;
    if (!r.firstBreak.happened) {
        r.mode = FailureMode::kSlidingOut;
    } else {
        r.mode = r.firstBreak.slip > s.segmentLength ? FailureMode::kMixed : FailureMode::kBreakage;
    }
    r.inertialNumber = pullInertialNumber(st.spec.velocity, s.diameter, s.soil);
    SoilState atPeak = s.soil;
    atPeak.meanStress = r.rootShaftNormalStressAtPeak;
    r.inertialNumberAtPeak = pullInertialNumber(st.spec.velocity, s.diameter, atPeak);
    const double limit = st.spec.quasiStaticLimit;
    r.rateCheck = quasiStaticVerdict(r.inertialNumber, r.inertialNumberAtPeak,
                                     r.rootShaftNormalStressAtPeak, limit);
    if (r.rateCheck == QuasiStaticVerdict::kNotInTheBox) {
        r.warning = "the pull was not quasi-static: inertial number " + fmt(r.inertialNumber) +
                    " > " + fmt(limit) + " (v = " + fmt(st.spec.velocity) +
                    " m/s, mean soil stress " + fmt(s.soil.meanStress) +
                    " Pa); lower the pull velocity";
    } else if (r.rateCheck == QuasiStaticVerdict::kNotAtTheRoot) {
        r.warning = "the pull was not quasi-static at the root: inertial number " +
                    fmt(r.inertialNumberAtPeak) + " > " + fmt(limit) +
                    " with the stress on the root's shaft at the peak (" +
                    fmt(r.rootShaftNormalStressAtPeak) + " Pa, against the soil's mean " +
                    fmt(s.soil.meanStress) + " Pa at the start; v = " + fmt(st.spec.velocity) +
                    " m/s); lower the pull velocity";
    }
    return r;
}

template <int D>
Result<PulloutResult<D>> runPullout(World<D>& world, const std::vector<RootTrajectory<D>>& roots,
                                    const PulloutSpec<D>& spec, const PulloutProgress& progress) {
    auto pull = PulloutRun<D>::start(world, roots, spec);
    if (!pull) return pull.status();
    while (!pull->finished()) {
        RHIZO_RETURN_IF_ERROR(pull->advance(world, spec.maxSteps, progress));
    }
    return pull->result();
}

template class PulloutRun<2>;
template class PulloutRun<3>;

static_assert(SceneRun<PulloutRun<2>, 2>);
static_assert(SceneRun<PulloutRun<3>, 3>);
template Result<PulloutResult<2>> runPullout<2>(World<2>&, const std::vector<RootTrajectory<2>>&,
                                                const PulloutSpec<2>&, const PulloutProgress&);
template Result<PulloutResult<3>> runPullout<3>(World<3>&, const std::vector<RootTrajectory<3>>&,
                                                const PulloutSpec<3>&, const PulloutProgress&);

}  // namespace rhizo
