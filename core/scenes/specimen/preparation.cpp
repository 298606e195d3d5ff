/// Phases of specimen preparation; the method and its reasons are at the top of specimen.cpp.

#include "core/scenes/specimen/preparation.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/format.hpp"
#include "core/scenes/specimen/specimen_generation.hpp"

namespace rhizo {

template <int D>
void reportProgress(Preparation<D>& run, const char* phase, double fraction,
                    double unbalancedRatio) {
    run.fraction = std::fmax(run.fraction, std::clamp(fraction, 0.0, 1.0));
    const WorldState<D>& s = run.world.state();
    const SpecimenProgress p{phase, run.fraction, s.step, s.time, unbalancedRatio};
    if (run.control != nullptr && run.control->progress) run.control->progress(p);
    if (run.sliceProgress != nullptr && *run.sliceProgress) (*run.sliceProgress)(p);
}

template <int D>
Status offerCheckpoint(Preparation<D>& run, const char* phase) {
    const SpecimenControl* c = run.control;
    if (c == nullptr || !c->checkpoint) return Status::ok();
    const std::int64_t step = run.world.state().step;
    if (c->checkpointDue && !c->checkpointDue(step)) return Status::ok();
    return c->checkpoint({step, phase, run.world.saveCheckpoint(), savePreparation(run)});
}

namespace {

constexpr double kMaxGrowthPerStep = 5e-5;  ///< radial strain cap per step [-]
constexpr std::int64_t kStallWindow = 20;   ///< controls per jamming check [-]
constexpr double kCloseEnough = 2e-3;       ///< porosity gap accepted as reached [-]
constexpr double kFrictionFactors[] = {1.0, 0.7, 0.5, 0.35, 0.25, 0.15, 0.1, 0.05, 0.02, 0.0};
constexpr double kDepositionGravityFactor = 10.0;  ///< deposition runs at 10 g [-]
/// Share of the whole preparation the expansion or deposition is reported as; the rest is the
/// equilibrium cycles [-].
constexpr double kPlacementShare = 0.8;

Status budgetSpent(std::int64_t steps, const std::string& phase) {
    return {StatusCode::kResourceExhausted, "spec.maxSteps = " + std::to_string(steps) +
                                                " spent during " + phase +
                                                "; raise maxSteps or loosen equilibriumRatio"};
}

/// Height of one deposition layer [m].
double depositionLayerHeight(double dmax) { return 6.0 * dmax; }

template <int D>
Vec<D> downward(double g) {
    Vec<D> v = Vec<D>::Zero();
    v[D - 1] = -g;
    return v;
}

template <int D>
AxisBox<D> specBox(const SpecimenSpec<D>& spec) {
    AxisBox<D> box;
    box.hi = spec.box;
    return box;
}

double maxDiameter(const SizeDistribution& sz) {
    double d = sz.maxDiameter;
    if (!sz.fractions.empty()) {
        d = 0.0;
        for (const SieveFraction& f : sz.fractions) d = std::fmax(d, f.maxDiameter);
    }
    return d;
}

template <int D>
Result<Preparation<D>> makeRun(const SpecimenSpec<D>& spec, const SpecimenControl& control,
                               const std::vector<double>& radii,
                               std::vector<ParticleSpec<D>> particles, const AxisBox<D>& box,
                               double scale, double fraction) {
    const double rmin = *std::min_element(radii.begin(), radii.end());
    const double rmax = *std::max_element(radii.begin(), radii.end());
    const double modulus = std::fmax(spec.soil.effectiveModulus, spec.wall.effectiveModulus);
    const double explicitK = std::fmax(spec.soil.normalStiffness, spec.wall.normalStiffness);
    // Ball–ball k_n = E*·A/L ≤ E*·1 m (2D) or E*·π·R_max/2 (3D); a wall contact (L = R) doubles
    // the 2D bound.
    const double kmax = explicitK + (D == 2 ? 2.0 * modulus : M_PI * rmax * modulus);
    const double mmin = spec.density * bodyVolume<D>(rmin);
    WorldSpec<D> ws;
    ws.settings.timeStep = 0.25 * scale * std::sqrt(mmin / kmax);
    ws.settings.localDamping = spec.localDamping;
    ws.settings.contactModel = spec.contactModel;
    ws.settings.seed = spec.seed;
    // Growing radii and dropping layers create energy on purpose: the energy check is relaxed
    // until `settle` restores the defaults (non-finite values and overlaps are still checked).
    ws.settings.watchdog.energyGrowthRatio = 1e12;
    ws.materials.density = {spec.density, spec.density};  // 0: soil, 1: walls
    ws.materials.contact = {spec.soil, spec.wall, spec.wall, spec.wall};
    ws.particles = std::move(particles);
    ws.walls = boxWalls<D>(box.lo, box.hi, 1);
    Result<World<D>> world = World<D>::create(std::move(ws), spec.threads);
    if (!world) return world.status();
    return Preparation<D>{.spec = &spec,
                          .world = std::move(world.value()),
                          .preparationFriction = spec.soil.friction,
                          .massMin = mmin,
                          .stiffnessMax = kmax,
                          .control = &control,
                          .fraction = fraction,
                          .radii = {},
                          .prep = {}};
}

/// Δt = fraction × the world's stable limit, capped for contacts that have not formed yet.
template <int D>
Status adjustTimeStep(Preparation<D>& run, double scale) {
    const double cap = 0.25 * scale * std::sqrt(run.massMin / run.stiffnessMax);
    const double limit = run.spec->timeStepFraction * run.world.state().settings.safetyFactor *
                         run.world.criticalStep().timeStep;
    const double dt = std::fmin(cap, limit);
    const double current = run.world.state().timeStep;
    if (std::fabs(dt - current) > 0.02 * current) return run.world.setTimeStep(dt);
    return Status::ok();
}

/// `steps` more steps within the budget; a time step found too large at a neighbour rebuild
/// is lowered to the new limit and the run goes on. With a stop hook the steps are run in
/// slices of kStopPollSteps with the hook polled before each (World::run is a plain loop of
/// steps, so slicing changes nothing else).
template <int D>
Status cycle(Preparation<D>& run, std::int64_t steps, const std::string& phase) {
    World<D>& w = run.world;
    const std::int64_t target = w.state().step + steps;
    const bool polled = run.control != nullptr && static_cast<bool>(run.control->stop);
    while (w.state().step < target) {
        if (w.state().step >= run.spec->maxSteps) return budgetSpent(run.spec->maxSteps, phase);
        std::int64_t slice = std::min(target, run.spec->maxSteps) - w.state().step;
        if (polled) {
            if (run.control->stop()) {
                return cancelled("specimen preparation cancelled at step " +
                                 std::to_string(w.state().step) + " (" + phase + ")");
            }
            slice = std::min(slice, kStopPollSteps);
        }
        const Status st = w.run(slice);
        if (st.isOk()) continue;
        if (st.code() != StatusCode::kUnstable) return st;
        const double limit = run.spec->timeStepFraction * w.state().settings.safetyFactor *
                             w.criticalStep().timeStep;
        if (!(limit < 0.999 * w.state().timeStep)) return st;  // not the time step: a blow-up
        RHIZO_RETURN_IF_ERROR(w.setTimeStep(limit));
    }
    return Status::ok();
}

template <int D>
Status setFriction(Preparation<D>& run, double factor) {
    ContactParams soil = run.spec->soil;
    soil.friction *= factor;
    soil.rollingFriction *= factor;
    ContactParams wall = run.spec->wall;
    wall.friction *= factor;
    wall.rollingFriction *= factor;
    RHIZO_RETURN_IF_ERROR(run.world.setContactParams(0, 0, soil));
    RHIZO_RETURN_IF_ERROR(run.world.setContactParams(0, 1, wall));
    run.preparationFriction = soil.friction;
    return Status::ok();
}

template <int D>
Status setScale(World<D>& w, const std::vector<double>& radii, double scale) {
    for (std::size_t id = 0; id < radii.size(); ++id) {
        RHIZO_RETURN_IF_ERROR(w.setRadius(static_cast<ParticleId>(id), radii[id] * scale));
    }
    return Status::ok();
}

/// dp/dε of a jammed packing under homogeneous radial strain ε [Pa] (specimen.cpp essay).
template <int D>
double packingModulus(double coordination, double solidFraction, const ContactParams& c) {
    const double z = std::fmax(coordination, 0.01);
    return D == 2 ? z * solidFraction * c.effectiveModulus / M_PI
                  : z * solidFraction * c.effectiveModulus / 4.0;
}

template <int D>
Result<Preparation<D>> startExpansion(const SpecimenSpec<D>& spec, const SpecimenControl& control) {
    const AxisBox<D> box = specBox(spec);
    const double solidFraction = 1.0 - spec.porosity;
    Rng rng(spec.seed);
    const std::vector<double> radii =
        drawRadii<D>(spec.sizes, solidFraction * box.volume(),
                     static_cast<std::size_t>(kMaxSpecimenParticles), rng);
    if (radii.empty()) return invalidArgument("spec.box: too many particles for the limit");
    double scale = std::fmin(1.0, std::pow((D == 2 ? 0.40 : 0.25) / solidFraction, 1.0 / D));
    Result<std::vector<Vec<D>>> placed = placeWithoutOverlap<D>(radii, scale, box, rng);
    for (int retry = 0; retry < 4 && !placed; ++retry) {
        scale *= 0.9;
        placed = placeWithoutOverlap<D>(radii, scale, box, rng);
    }
    if (!placed) return placed.status();
    std::vector<ParticleSpec<D>> particles(radii.size());
    for (std::size_t k = 0; k < radii.size(); ++k) {
        particles[k].position = placed.value()[k];
        particles[k].radius = radii[k] * scale;
    }
    Result<Preparation<D>> made =
        makeRun(spec, control, radii, std::move(particles), box, scale, 0.0);
    if (!made) return made.status();
    Preparation<D>& run = made.value();
    run.radii = radii;
    run.prep.phase = PreparationState::kExpansion;
    run.prep.level = 0;
    run.prep.scale = scale;
    run.prep.scale0 = scale;
    run.prep.windowStart = scale;
    run.prep.windowCount = 0;
    RHIZO_RETURN_IF_ERROR(setFriction(run, kFrictionFactors[0]));
    return std::move(run);
}

/// The end of the expansion: the soil's friction back, the level it reached recorded.
template <int D>
Status restoreFriction(Preparation<D>& run) {
    RHIZO_RETURN_IF_ERROR(setFriction(run, 1.0));
    run.preparationFriction = run.spec->soil.friction * kFrictionFactors[run.prep.level];
    return Status::ok();
}

template <int D>
/// One control interval of the radius expansion; `ended` once s = 1 or the packing has jammed
/// at the target (the friction is then restored).
Status expansionInterval(Preparation<D>& run, bool& ended) {
    const SpecimenSpec<D>& spec = *run.spec;
    const AxisBox<D> box = specBox(spec);
    const double solidFraction = 1.0 - spec.porosity;
    const std::vector<double>& radii = run.radii;
    PreparationState& st = run.prep;
    const double sigma0 = spec.preparationStress;
    const double volume0 = std::pow(st.scale0, D);
    const std::size_t levels = spec.lowerFriction ? std::size(kFrictionFactors) : 1;
    ended = !(st.scale < 1.0);
    if (!ended) {
        const double scale = st.scale;
        RHIZO_RETURN_IF_ERROR(adjustTimeStep(run, scale));
        RHIZO_RETURN_IF_ERROR(cycle(run, kSpecimenControlSteps, "radius expansion"));
        const SoilMetrics m = measureSoil(run.world.state(), box);
        const double phi = solidFraction * std::pow(scale, D);
        const double modulus = packingModulus<D>(m.coordination, phi, spec.soil);
        const double cap = kMaxGrowthPerStep * kSpecimenControlSteps;
        const double eps = std::clamp((sigma0 - m.meanStress) / modulus, -0.1 * cap, cap);
        double next = std::fmin(1.0, scale * (1.0 + eps));
        // Porosity still missing, ≈ (1 − n)·D·(1 − s): a small remainder is closed at once.
        // A jammed packing stops there (a nudge would lock in stress ∝ M·(1 − s)); a loose one
        // takes the last bit at once.
        const double gap = solidFraction * D * (1.0 - next);
        if (gap < kCloseEnough) {
            if (m.meanStress > 0.25 * sigma0) {
                ended = true;
                return restoreFriction(run);
            }
            next = 1.0;
        }
        if (++st.windowCount >= kStallWindow) {
            const bool jammed = m.meanStress > 0.5 * sigma0 &&
                                next - st.windowStart < 0.03 * (1.0 - st.windowStart);
            if (jammed && st.level + 1 < levels) {
                ++st.level;
                RHIZO_RETURN_IF_ERROR(setFriction(run, kFrictionFactors[st.level]));
            } else if (jammed) {
                return failedPrecondition(
                    "spec.porosity = " + fmt(spec.porosity) +
                    " cannot be reached by radius expansion: the packing jams at porosity " +
                    fmt(m.porosity) + " (the densest reached, at friction " +
                    fmt(run.preparationFriction) + " and preparation stress " + fmt(sigma0) +
                    " Pa); " +
                    (spec.lowerFriction ? "" : "set lowerFriction to prepare at lower friction, ") +
                    "widen the size distribution, or choose a target porosity ≥ " +
                    fmt(m.porosity + 0.005));
            }
            st.windowCount = 0;
            st.windowStart = next;
        }
        if (next != scale) RHIZO_RETURN_IF_ERROR(setScale(run.world, radii, next));
        st.scale = next;
        reportProgress(run, "radius expansion",
                       kPlacementShare * (std::pow(next, D) - volume0) / (1.0 - volume0),
                       m.unbalancedRatio);
        RHIZO_RETURN_IF_ERROR(offerCheckpoint(run, "radius expansion"));
        ended = !(st.scale < 1.0);
    }
    return ended ? restoreFriction(run) : Status::ok();
}

/// The deposition's empty tall box and its radii (phase kDeposition; depositLayers fills it).
template <int D>
Result<Preparation<D>> startDeposition(const SpecimenSpec<D>& spec,
                                       const SpecimenControl& control) {
    const AxisBox<D> box = specBox(spec);
    const double dmax = maxDiameter(spec.sizes);
    Rng rng(spec.seed);
    const std::vector<double> radii =
        drawRadii<D>(spec.sizes, (1.0 - spec.porosity) * box.volume(),
                     static_cast<std::size_t>(kMaxSpecimenParticles), rng);
    if (radii.empty()) return invalidArgument("spec.box: too many particles for the limit");
    // The deposition box is taller than the specimen by a layer and a margin.
    AxisBox<D> tall = box;
    tall.hi[D - 1] = box.hi[D - 1] + depositionLayerHeight(dmax) + 4.0 * dmax;
    Result<Preparation<D>> made = makeRun(spec, control, radii, {}, tall, 1.0, 0.0);
    if (!made) return made.status();
    Preparation<D>& run = made.value();
    run.radii = radii;
    run.rng = rng;
    run.prep.phase = PreparationState::kDeposition;
    const double g = kDepositionGravityFactor * spec.gravityAcceleration;
    RHIZO_RETURN_IF_ERROR(run.world.setGravity(downward<D>(std::fmax(g, 9.81))));
    return std::move(run);
}

/// Generates the bodies layer by layer above the bed, each settled under gravity, then closes
/// the box on the bed (a new world in `run`; the radii are dropped as a fresh run has none).
template <int D>
Status depositLayers(Preparation<D>& run) {
    const SpecimenSpec<D>& spec = *run.spec;
    const AxisBox<D> box = specBox(spec);
    const double dmax = maxDiameter(spec.sizes);
    const std::vector<double> radii = std::move(run.radii);
    run.radii.clear();
    Rng& rng = run.rng;
    const double layerHeight = depositionLayerHeight(dmax);
    World<D>& w = run.world;
    AxisBox<D> tall = box;  // as startDeposition built it
    tall.hi[D - 1] = box.hi[D - 1] + layerHeight + 4.0 * dmax;
    const double g = kDepositionGravityFactor * spec.gravityAcceleration;
    double footprint = 1.0;
    for (int a = 0; a < D - 1; ++a) footprint *= box.hi[a];
    const double layerSolid = (D == 2 ? 0.40 : 0.25) * footprint * layerHeight;
    double bedTop = 0.0;
    std::size_t next = 0;
    while (next < radii.size()) {
        std::vector<double> layer;
        double solid = 0.0;
        while (next + layer.size() < radii.size() && solid < layerSolid) {
            layer.push_back(radii[next + layer.size()]);
            solid += bodyVolume<D>(layer.back());
        }
        AxisBox<D> band = box;
        band.lo[D - 1] = std::fmin(bedTop + 0.25 * dmax, tall.hi[D - 1] - layerHeight);
        band.hi[D - 1] = band.lo[D - 1] + layerHeight;
        Result<std::vector<Vec<D>>> placed = placeWithoutOverlap<D>(layer, 1.0, band, rng);
        if (!placed) return placed.status();
        for (std::size_t k = 0; k < layer.size(); ++k) {
            ParticleSpec<D> p;
            p.position = placed.value()[k];
            p.radius = layer[k];
            Result<ParticleId> id = w.addParticle(p);
            if (!id) return id.status();
        }
        next += layer.size();
        // Settle: at least the fall time of the band, then until nearly at rest.
        const double fall = std::sqrt(2.0 * (layerHeight + 0.25 * dmax) / g);
        std::int64_t minSteps = static_cast<std::int64_t>(fall / w.state().timeStep);
        for (std::int64_t done = 0;; done += kSpecimenControlSteps) {
            RHIZO_RETURN_IF_ERROR(adjustTimeStep(run, 1.0));
            RHIZO_RETURN_IF_ERROR(cycle(run, kSpecimenControlSteps, "layered deposition"));
            if (done < minSteps) continue;
            const double ratio = measureSoil(w.state(), tall).unbalancedRatio;
            reportProgress(
                run, "layered deposition",
                kPlacementShare * static_cast<double>(next) / static_cast<double>(radii.size()),
                ratio);
            if (ratio < 10.0 * spec.equilibriumRatio) break;
        }
        const auto& ps = w.state().particles;
        bedTop = 0.0;
        for (std::size_t p = 0; p < ps.size(); ++p) {
            bedTop = std::fmax(bedTop, ps.position[p][D - 1] + ps.radius[p]);
        }
    }
    // Close the box: a new world with the top wall on the bed surface (the bodies keep their
    // state; the contacts re-form within a few steps and the final cycles settle them).
    const auto& ps = w.state().particles;
    std::vector<ParticleSpec<D>> bodies(ps.size());
    for (std::size_t id = 0; id < ps.size(); ++id) {
        const std::int32_t k = w.indexOf(static_cast<ParticleId>(id));
        bodies[id].position = ps.position[k];
        bodies[id].velocity = ps.velocity[k];
        bodies[id].spin = ps.spin[k];
        bodies[id].radius = ps.radius[k];
    }
    AxisBox<D> closed = box;
    closed.hi[D - 1] = bedTop;
    Result<Preparation<D>> made =
        makeRun(spec, *run.control, radii, std::move(bodies), closed, 1.0, run.fraction);
    if (!made) return made.status();
    const auto* sliceProgress = run.sliceProgress;
    run = std::move(made.value());
    run.sliceProgress = sliceProgress;
    return Status::ok();
}

/// Gravity and the confining servos on for the equilibrium cycles (phase kEquilibrium).
template <int D>
Status engageEquilibrium(Preparation<D>& run) {
    const SpecimenSpec<D>& spec = *run.spec;
    World<D>& w = run.world;
    if (spec.gravity) RHIZO_RETURN_IF_ERROR(w.setGravity(downward<D>(spec.gravityAcceleration)));
    const AxisBox<D> box0 = wallBox(w.state());
    if (spec.confiningStress > 0.0) {
        for (int a = 0; a < D; ++a) {
            ServoSettings servo;
            servo.enabled = true;
            servo.targetStress = spec.confiningStress;
            servo.area = box0.volume() / (box0.hi[a] - box0.lo[a]);
            RHIZO_RETURN_IF_ERROR(w.setWallServo(static_cast<std::size_t>(2 * a + 1), servo));
        }
    } else if (spec.method == PreparationMethod::kLayeredDeposition) {
        // The lid follows the bed down at the preparation stress while it settles; it is fixed
        // where it ends (a rigid box, as without confinement).
        ServoSettings servo;
        servo.enabled = true;
        servo.targetStress = spec.preparationStress;
        servo.area = box0.volume() / (box0.hi[D - 1] - box0.lo[D - 1]);
        RHIZO_RETURN_IF_ERROR(w.setWallServo(static_cast<std::size_t>(2 * (D - 1) + 1), servo));
    }
    run.prep.phase = PreparationState::kEquilibrium;
    run.prep.settled = 0;
    return Status::ok();
}

/// One control interval of the equilibrium cycles (none once settled at two controls in a row).
template <int D>
Status equilibriumInterval(Preparation<D>& run) {
    const SpecimenSpec<D>& spec = *run.spec;
    World<D>& w = run.world;
    if (std::int32_t& settled = run.prep.settled; settled < 2) {
        RHIZO_RETURN_IF_ERROR(adjustTimeStep(run, 1.0));
        RHIZO_RETURN_IF_ERROR(cycle(run, kSpecimenControlSteps, "equilibrium cycles"));
        const SoilMetrics m = measureSoil(w.state(), wallBox(w.state()));
        bool servoHeld = true;
        const AxisBox<D> box = wallBox(w.state());
        for (int a = 0; a < D && spec.confiningStress > 0.0; ++a) {
            const auto& wall = w.state().walls;
            const double stress = -wall.force[2 * a + 1].dot(wall.spec[2 * a + 1].normal) /
                                  (box.volume() / (box.hi[a] - box.lo[a]));
            servoHeld =
                servoHeld && std::fabs(stress - spec.confiningStress) < 0.02 * spec.confiningStress;
        }
        if (spec.method == PreparationMethod::kLayeredDeposition && spec.confiningStress <= 0.0) {
            const auto& wall = w.state().walls;  // the lid following the bed (see settle)
            const std::size_t lid = 2 * (D - 1) + 1;
            const double stress = -wall.force[lid].dot(wall.spec[lid].normal) /
                                  (box.volume() / (box.hi[D - 1] - box.lo[D - 1]));
            servoHeld = std::fabs(stress - spec.preparationStress) < 0.02 * spec.preparationStress;
        }
        settled = (m.unbalancedRatio < spec.equilibriumRatio && servoHeld) ? settled + 1 : 0;
        // The ratio falls from ~1 towards the tolerance, roughly exponentially in the steps.
        const double toward =
            m.unbalancedRatio > 0.0
                ? std::log(std::fmin(1.0, m.unbalancedRatio)) / std::log(spec.equilibriumRatio)
                : 1.0;
        reportProgress(run, "equilibrium cycles",
                       kPlacementShare + (1.0 - kPlacementShare) * std::fmin(1.0, toward),
                       m.unbalancedRatio);
        RHIZO_RETURN_IF_ERROR(offerCheckpoint(run, "equilibrium cycles"));
    }
    return Status::ok();
}

/// After the equilibrium: local damping off, the default watchdog, a deposition's lid fixed;
/// the bed must fill the box and a deposition's porosity match the target.
template <int D>
Status finalChecks(Preparation<D>& run) {
    const SpecimenSpec<D>& spec = *run.spec;
    World<D>& w = run.world;
    RHIZO_RETURN_IF_ERROR(w.setLocalDamping(0.0));
    RHIZO_RETURN_IF_ERROR(w.setWatchdog(WatchdogSettings{}));
    if (spec.method == PreparationMethod::kLayeredDeposition && spec.confiningStress <= 0.0) {
        RHIZO_RETURN_IF_ERROR(
            w.setWallServo(static_cast<std::size_t>(2 * (D - 1) + 1), ServoSettings{}));
    }
    // The bed must fill the box: an unjammed (too loose) target settles away from the top.
    const AxisBox<D> box = wallBox(w.state());
    AxisBox<D> bed = box;
    const auto& ps = w.state().particles;
    bed.hi[D - 1] = box.lo[D - 1];
    for (std::size_t p = 0; p < ps.size(); ++p) {
        bed.hi[D - 1] = std::fmax(bed.hi[D - 1], ps.position[p][D - 1] + ps.radius[p]);
    }
    const double boxPorosity = porosity(w.state(), box);
    const double bedPorosity = porosity(w.state(), bed);
    const SoilMetrics m = measureSoil(w.state(), box);
    const bool loose =
        spec.gravity ? boxPorosity - bedPorosity > 0.005 : (m.meanStress <= 0.0 || m.contacts == 0);
    if (loose && spec.confiningStress <= 0.0) {
        return failedPrecondition(
            "spec.porosity = " + fmt(spec.porosity) +
            " is looser than the packing jams at the soil's friction " + fmt(spec.soil.friction) +
            ": the grains settle to a bed of porosity " + fmt(bedPorosity) +
            " that does not fill the box; raise the friction or rolling friction, narrow the "
            "size distribution, or choose a target porosity ≤ " +
            fmt(bedPorosity));
    }
    if (spec.method == PreparationMethod::kLayeredDeposition && spec.confiningStress <= 0.0 &&
        std::fabs(boxPorosity - spec.porosity) > 0.01) {
        return failedPrecondition(
            "layered deposition gave porosity " + fmt(boxPorosity) +
            ", not spec.porosity = " + fmt(spec.porosity) +
            " (±0.01): deposition porosity follows from the friction; use "
            "radius expansion for a prescribed porosity, or adjust soil.friction");
    }
    return Status::ok();
}

}  // namespace

template <int D>
Result<Preparation<D>> startPreparation(const SpecimenSpec<D>& spec,
                                        const SpecimenControl& control) {
    return spec.method == PreparationMethod::kRadiusExpansion ? startExpansion(spec, control)
                                                              : startDeposition(spec, control);
}

template <int D>
Status preparationInterval(Preparation<D>& run) {
    switch (run.prep.phase) {
        case PreparationState::kExpansion: {
            bool ended = false;
            RHIZO_RETURN_IF_ERROR(expansionInterval(run, ended));
            return ended ? engageEquilibrium(run) : Status::ok();
        }
        case PreparationState::kDeposition:
            RHIZO_RETURN_IF_ERROR(depositLayers(run));
            return engageEquilibrium(run);
        case PreparationState::kEquilibrium:
            RHIZO_RETURN_IF_ERROR(equilibriumInterval(run));
            if (run.prep.settled < 2) return Status::ok();
            RHIZO_RETURN_IF_ERROR(finalChecks(run));
            run.prep.phase = PreparationState::kDone;
            reportProgress(run, "equilibrium cycles", 1.0, 0.0);
            return Status::ok();
        default:
            return Status::ok();
    }
}

template Result<Preparation<2>> startPreparation<2>(const SpecimenSpec<2>&, const SpecimenControl&);
template Result<Preparation<3>> startPreparation<3>(const SpecimenSpec<3>&, const SpecimenControl&);
template Status preparationInterval<2>(Preparation<2>&);
template Status preparationInterval<3>(Preparation<3>&);
template void reportProgress<2>(Preparation<2>&, const char*, double, double);
template void reportProgress<3>(Preparation<3>&, const char*, double, double);
template Status offerCheckpoint<2>(Preparation<2>&, const char*);
template Status offerCheckpoint<3>(Preparation<3>&, const char*);

}  // namespace rhizo
