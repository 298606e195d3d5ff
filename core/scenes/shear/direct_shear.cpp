// Validation and the shear phase of the direct shear test (direct_shear.hpp). The box is built
// in direct_shear_box.cpp.

#include "core/scenes/shear/direct_shear.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/base/format.hpp"
#include "core/scenes/scene_run.hpp"
#include "core/scenes/shear/direct_shear_layout.hpp"
#include "core/scenes/shear/direct_shear_state.hpp"

namespace rhizo {

namespace {

Status badField(const std::string& field, double value, const std::string& unit,
                const std::string& rule) {
    return invalidArgument("shear." + field + " = " + fmt(value) +
                           (unit.empty() ? "" : " " + unit) + ": " + rule);
}

template <int D>
Status validateNumbers(const DirectShearSpec<D>& s) {
    if (!std::isfinite(s.normalStress) || s.normalStress < 0.0) {
        return badField("normalStress", s.normalStress, "Pa", "must be finite and >= 0");
    }
    if (!std::isfinite(s.shearVelocity) || s.shearVelocity <= 0.0) {
        return badField("shearVelocity", s.shearVelocity, "m/s", "must be finite and > 0");
    }
    if (!std::isfinite(s.maxDisplacement) || s.maxDisplacement <= 0.0) {
        return badField("maxDisplacement", s.maxDisplacement, "m", "must be finite and > 0");
    }
    if (!std::isfinite(s.sampleInterval) || s.sampleInterval <= 0.0 ||
        s.sampleInterval > s.maxDisplacement) {
        return badField("sampleInterval", s.sampleInterval, "m", "must be in (0, maxDisplacement]");
    }
    if (!std::isfinite(s.frameRadius) || s.frameRadius < 0.0) {
        return badField("frameRadius", s.frameRadius, "m", "must be >= 0 (0 = automatic)");
    }
    if (!std::isfinite(s.platenFriction) || s.platenFriction < 0.0) {
        return badField("platenFriction", s.platenFriction, "", "must be >= 0");
    }
    if (!(s.servoRelaxation > 0.0 && s.servoRelaxation <= 1.0)) {
        return badField("servoRelaxation", s.servoRelaxation, "", "must be in (0, 1]");
    }
    if (!std::isfinite(s.platenMass) || s.platenMass < 0.0) {
        return badField("platenMass", s.platenMass, "kg",
                        "must be finite and >= 0 (0 = automatic)");
    }
    if (!std::isfinite(s.servoMaxSpeed) || s.servoMaxSpeed < 0.0) {
        return badField("servoMaxSpeed", s.servoMaxSpeed, "m/s", "must be finite and >= 0");
    }
    if (s.consolidationSteps < 0) {
        return badField("consolidationSteps", static_cast<double>(s.consolidationSteps), "",
                        "must be >= 0");
    }
    if (!(s.consolidationDamping >= 0.0 && s.consolidationDamping < 1.0)) {
        return badField("consolidationDamping", s.consolidationDamping, "", "must be in [0, 1)");
    }
    if (s.maxSteps < 1)
        return badField("maxSteps", static_cast<double>(s.maxSteps), "", "must be >= 1");
    if (s.threads < 1) return badField("threads", s.threads, "", "must be >= 1");
    return Status::ok();
}

}  // namespace

template <int D>
Status validateDirectShearSpec(const World<D>& specimen, const DirectShearSpec<D>& spec) {
    RHIZO_RETURN_IF_ERROR(validateNumbers(spec));
    const ShearLayout<D> l = shearLayout(specimen.state(), spec);
    if (l.bottom < 0 || l.top < 0) {
        return invalidArgument(
            "shear.specimen: the specimen needs a bottom and a top wall (normals ±axis " +
            std::to_string(D - 1) + ") to split; it has " +
            std::to_string(specimen.state().walls.size()) + " walls");
    }
    const double lo = l.box.lo[D - 1] + 2.0 * l.frameRadius;
    const double hi = l.box.hi[D - 1] - 2.0 * l.frameRadius;
    if (!std::isfinite(spec.splitHeight) || spec.splitHeight <= lo || spec.splitHeight >= hi) {
        return badField("splitHeight", spec.splitHeight, "m",
                        "must lie inside the box, in (" + fmt(lo) + ", " + fmt(hi) + ")");
    }
    const double width = l.box.hi[0] - l.box.lo[0];
    if (spec.maxDisplacement >= 0.5 * width) {
        return badField("maxDisplacement", spec.maxDisplacement, "m",
                        "must be below half the box width " + fmt(width) + " m");
    }
    return Status::ok();
}

namespace {

/// Intact bonds crossing the shear plane and their Σ σ̄_c·Ā [N] (2D: N/m).
template <int D>
void crossingBonds(const WorldState<D>& w, double split, std::int32_t& count, double& capacity) {
    const auto& ps = w.particles;
    const auto& bs = w.bonds;
    count = 0;
    capacity = 0.0;
    for (std::size_t b = 0; b < bs.size(); ++b) {
        if (bs.broken[b]) continue;
        const std::int32_t ia = ps.indexOf(bs.a[b]), ib = ps.indexOf(bs.b[b]);
        const double ya = ps.position[ia][D - 1] - split, yb = ps.position[ib][D - 1] - split;
        if (!((ya < 0.0) != (yb < 0.0))) continue;
        const BondParams& p = w.materials.bond[bs.param[b]];
        capacity += p.tensileStrength * bondSection<D>(p, ps.radius[ia], ps.radius[ib]).area;
        ++count;
    }
}

double meanOfLastTenth(const std::vector<ShearSample>& series) {
    if (series.empty()) return 0.0;
    const double from = 0.9 * series.back().displacement;
    double sum = 0.0;
    int n = 0;
    for (const ShearSample& s : series) {
        if (s.displacement < from) continue;
        sum += s.shearStress;
        ++n;
    }
    return sum / n;
}

/// σ on the platen [Pa], compression positive, from the last step.
template <int D>
double platenStressOf(const WorldState<D>& w, std::size_t platen, double area) {
    return -w.walls.force[platen].dot(w.walls.spec[platen].normal) / area;
}

}  // namespace

template <int D>
ShearRun<D>::ShearRun(std::unique_ptr<ShearState<D>> state) : s_(std::move(state)) {}
template <int D>
ShearRun<D>::ShearRun(ShearRun&&) noexcept = default;
template <int D>
ShearRun<D>& ShearRun<D>::operator=(ShearRun&&) noexcept = default;
template <int D>
ShearRun<D>::~ShearRun() = default;

template <int D>
Result<ShearRun<D>> ShearRun<D>::start(ShearBox<D>& box, const DirectShearSpec<D>& spec) {
    RHIZO_RETURN_IF_ERROR(validateNumbers(spec));
    World<D>& world = box.world;
    if (box.upperFrame.ids.empty() || box.platen >= world.state().walls.size()) {
        return invalidArgument("shear.box: no upper frame or platen; build it with buildShearBox");
    }
    auto st = std::make_unique<ShearState<D>>();
    st->spec = spec;
    st->lowerFrame = box.lowerFrame;
    st->upperFrame = box.upperFrame;
    st->platen = box.platen;
    st->area = box.area;
    st->splitHeight = box.splitHeight;
    DirectShearResult& r = st->result;
    double capacity = 0.0;
    crossingBonds(world.state(), box.splitHeight, r.crossingBonds, capacity);
    r.area = box.area;
    r.wuWaldron = 1.2 * capacity / box.area;
    if (r.crossingBonds > 0) startRootWatch(world.state(), *st);
    for (ParticleId id : box.upperFrame.ids) {
        RHIZO_RETURN_IF_ERROR(world.setMotion(id, Motion::kPrescribed,
                                              spec.shearVelocity * Vec<D>::Unit(0), zeroSpin<D>()));
    }
    const WorldState<D>& w = world.state();
    st->x0 = w.particles.position[w.particles.indexOf(box.upperFrame.ids.front())][0];
    st->y0 = w.walls.spec[box.platen].point[D - 1];
    r.platenMass = platenMass(w, box.platen, box.splitHeight, spec);
    boxSize(w, box, r.boxWidth, r.boxHeight);
    r.largestGrain = largestGrain(w);
    st->load = PlatenLoad(box, spec, r.platenMass);
    RHIZO_RETURN_IF_ERROR(world.setWallServo(box.platen, st->load.servo()));
    return ShearRun(std::move(st));
}

template <int D>
bool ShearRun<D>::finished() const noexcept {
    return s_->finished;
}

template <int D>
Status ShearRun<D>::advance(World<D>& world, std::int64_t steps, const ShearProgress& progress) {
    ShearState<D>& st = *s_;
    const DirectShearSpec<D>& spec = st.spec;
    DirectShearResult& r = st.result;
    const WorldState<D>& w = world.state();
    const ParticleId probe = st.upperFrame.ids.front();
    if (world.indexOf(probe) < 0 || world.indexOf(st.upperFrame.ids.back()) < 0 ||
        st.platen >= w.walls.size()) {
        return invalidArgument("shear.box: the world does not hold this shear's upper frame (ids " +
                               std::to_string(probe) + "…" +
                               std::to_string(st.upperFrame.ids.back()) + ") and platen (wall " +
                               std::to_string(st.platen) +
                               "); advance the box's world or one restored from its checkpoint");
    }
    for (std::int64_t k = 0; k < steps && !st.finished; ++k) {
        if (st.u >= spec.maxDisplacement) {
            st.finished = true;
            break;
        }
        if (r.steps >= spec.maxSteps) {
            r.stepBudgetSpent = true;
            st.finished = true;
            break;
        }
        RHIZO_RETURN_IF_ERROR(world.run(1));
        ++r.steps;
        st.tauSum += -forceOnSet(w, st.upperFrame).x() / st.area;
        const double sigma = platenStressOf(w, st.platen, st.area);
        st.sigmaSum += sigma;
        if (!st.rootAll.ids.empty()) addRootForces(w, st);
        ++st.count;
        RHIZO_RETURN_IF_ERROR(st.load.update(world));
        st.u = w.particles.position[w.particles.indexOf(probe)][0] - st.x0;
        if (st.u - st.sampleStart >= spec.sampleInterval || st.u >= spec.maxDisplacement) {
            const double n = static_cast<double>(st.count);
            double rise = 0.0, slip = 0.0;
            if (!st.rootAll.ids.empty()) rootMovement(w, st, rise, slip);
            r.series.push_back({st.u, st.tauSum / n, st.sigmaSum / n,
                                w.walls.spec[st.platen].point[D - 1] - st.y0, st.bondShearSum / n,
                                st.bondNormalSum / n, st.rootShearSum / n, st.rootNormalSum / n,
                                rise, slip});
            st.tauSum = st.sigmaSum = 0.0;
            st.bondShearSum = st.bondNormalSum = st.rootShearSum = st.rootNormalSum = 0.0;
            st.count = 0;
            st.sampleStart = st.u;
            if (progress) progress(r.series.back(), std::min(1.0, st.u / spec.maxDisplacement));
        }
        if (st.u >= spec.maxDisplacement) st.finished = true;
    }
    return Status::ok();
}

template <int D>
DirectShearResult ShearRun<D>::result() const {
    const DirectShearSpec<D>& spec = s_->spec;
    DirectShearResult r = s_->result;
    double sigmaAtPeak = 0.0;
    for (const ShearSample& s : r.series) {
        if (s.shearStress > r.peakShear) {
            r.peakShear = s.shearStress;
            r.displacementAtPeak = s.displacement;
            sigmaAtPeak = s.normalStress;
        }
        if (spec.normalStress > 0.0) {
            r.normalStressError =
                std::max(r.normalStressError,
                         std::fabs(s.normalStress - spec.normalStress) / spec.normalStress);
        }
    }
    r.residualShear = meanOfLastTenth(r.series);
    if (sigmaAtPeak > 0.0) {
        r.peakRatio = r.peakShear / sigmaAtPeak;
        r.frictionAngle = std::atan(r.peakRatio);
    }
    return r;
}

template <int D>
std::int32_t ShearRun<D>::escapedBodies(const World<D>& world) const {
    const ShearState<D>& st = *s_;
    const auto& ps = world.state().particles;
    double lo = 0.0, hi = 0.0;
    lowerFaces(world.state(), st.lowerFrame, lo, hi);
    std::int32_t out = 0;
    for (std::size_t k = 0; k < ps.size(); ++k) {
        if (ps.motion[k] != Motion::kFree) continue;
        const Vec<D>& x = ps.position[k];
        const double shift = x[D - 1] >= st.splitHeight ? st.u : 0.0;
        if (x[0] + ps.radius[k] < lo + shift || x[0] - ps.radius[k] > hi + shift) ++out;
    }
    return out;
}

template <int D>
Result<DirectShearResult> runDirectShear(ShearBox<D>& box, const DirectShearSpec<D>& spec,
                                         const ShearProgress& progress) {
    auto run = ShearRun<D>::start(box, spec);
    if (!run) return run.status();
    while (!run->finished())
        RHIZO_RETURN_IF_ERROR(run->advance(box.world, spec.maxSteps, progress));
    return run->result();
}

template class ShearRun<2>;
template class ShearRun<3>;

static_assert(SceneRun<ShearRun<2>, 2>);
static_assert(SceneRun<ShearRun<3>, 3>);
template Status validateDirectShearSpec<2>(const World<2>&, const DirectShearSpec<2>&);
template Status validateDirectShearSpec<3>(const World<3>&, const DirectShearSpec<3>&);
template Result<DirectShearResult> runDirectShear<2>(ShearBox<2>&, const DirectShearSpec<2>&,
                                                     const ShearProgress&);
template Result<DirectShearResult> runDirectShear<3>(ShearBox<3>&, const DirectShearSpec<3>&,
                                                     const ShearProgress&);

}  // namespace rhizo
