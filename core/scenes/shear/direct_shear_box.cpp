// Building the split box of a direct shear test (the layout is described in direct_shear.hpp).
//
// Why a new World: walls are infinite planes and a World cannot drop one, so the side walls
// of the specimen cannot be cut at the split height in place. Copying the bodies in stable-id
// order keeps every id (ids are dense and never reused), so bonds, roots and any caller's list
// of ids remain valid in the box.

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/observe/soil_metrics.hpp"
#include "core/scenes/shear/direct_shear.hpp"
#include "core/scenes/shear/direct_shear_layout.hpp"

namespace rhizo {

template <int D>
ShearLayout<D> shearLayout(const WorldState<D>& w, const DirectShearSpec<D>& spec) {
    ShearLayout<D> l;
    l.box = wallBox(w);
    for (std::size_t k = 0; k < w.walls.size(); ++k) {
        const Vec<D>& n = w.walls.spec[k].normal;
        if (n.isApprox(Vec<D>::Unit(D - 1))) l.bottom = static_cast<std::int32_t>(k);
        if (n.isApprox(-Vec<D>::Unit(D - 1))) l.top = static_cast<std::int32_t>(k);
        if (std::fabs(n[0]) > 1.0 - 1e-12) l.sides.push_back(static_cast<std::int32_t>(k));
    }
    double rMin = std::numeric_limits<double>::infinity();
    for (double r : w.particles.radius) rMin = std::min(rMin, r);
    l.frameRadius = spec.frameRadius > 0.0 ? spec.frameRadius : 0.5 * rMin;
    l.area = 1.0;
    for (int a = 0; a < D - 1; ++a) l.area *= l.box.hi[a] - l.box.lo[a];
    return l;
}

namespace {

/// The material table with the frame (id n) and the platen (id n + 1) appended. The frame meets
/// bodies as the walls did and walls not at all (its lowest bodies sit on the bottom plane).
MaterialTable boxMaterials(const MaterialTable& m, MaterialId wallMaterial,
                           const std::vector<std::uint8_t>& isWall, double platenFriction) {
    const std::size_t n = m.count();
    const std::size_t n2 = n + 2;
    MaterialTable t;
    t.density = m.density;
    t.density.push_back(m.density[0]);  // prescribed bodies: the density does not matter
    t.density.push_back(m.density[0]);
    t.bond = m.bond;
    t.contact.resize(n2 * n2, inertContact());
    for (std::size_t a = 0; a < n2; ++a) {
        for (std::size_t b = 0; b < n2; ++b) {
            const std::size_t lo = std::min(a, b), hi = std::max(a, b);
            ContactParams p = inertContact();
            if (hi < n) {
                p = m.pair(static_cast<MaterialId>(a), static_cast<MaterialId>(b));
            } else if (lo < n && !isWall[lo]) {
                p = m.pair(static_cast<MaterialId>(lo), wallMaterial);
                if (hi == n + 1) {
                    p.friction = platenFriction;
                    p.rollingFriction = 0.0;
                }
            }
            t.contact[a * n2 + b] = p;
        }
    }
    return t;
}

/// A body of the specimen in the box. A prescribed one (a grown root's anchored base) is
/// released, at rest: held in place it stops the soil the upper frame moves. A rooted shear of a
/// 3 mm root's growth in a 25 mm box, its plane below the root, reported 28.8 kPa of
/// "reinforcement" at σ_n = 5 kPa with the base held, −1.2 kPa released (the grown soil against
/// the specimen), and its platen's stress strayed 18 % (7 % released).
template <int D>
ParticleSpec<D> copyBody(const WorldState<D>& w, std::int32_t k) {
    const auto& ps = w.particles;
    ParticleSpec<D> p;
    p.position = ps.position[k];
    const bool prescribed = ps.motion[k] == Motion::kPrescribed;
    p.velocity = prescribed ? Vec<D>::Zero() : ps.velocity[k];
    p.spin = prescribed ? zeroSpin<D>() : ps.spin[k];
    p.radius = ps.radius[k];
    p.material = ps.material[k];
    p.motion = prescribed ? Motion::kFree : ps.motion[k];
    if (!w.massFromDensity[k]) {
        p.mass = ps.mass[k];
        p.inertia = ps.inertia[k];
    }
    return p;
}

/// Frame rows across axis 1 (3D; 1 in 2D): spacing r_f over the box's depth.
template <int D>
int frameRowsAcross(const ShearLayout<D>& l) {
    if constexpr (D == 3) {
        const double r = l.frameRadius;
        return static_cast<int>(std::floor((l.box.hi[1] - l.box.lo[1] - r) / r)) + 1;
    }
    return 1;
}

/// Appends a prescribed frame body of radius r_f at `x` to `ws` and its id to `set`.
template <int D>
void addFrameBody(WorldSpec<D>& ws, const ShearLayout<D>& l, const Vec<D>& x,
                  MaterialId material, std::vector<ParticleId>& set) {
    ParticleSpec<D> p;
    p.position = x;
    p.radius = l.frameRadius;
    p.material = material;
    p.motion = Motion::kPrescribed;
    set.push_back(static_cast<ParticleId>(ws.particles.size()));
    ws.particles.push_back(p);
}

/// Frame centres on the faces normal to axis 0: a grid of spacing r_f over the other axes.
template <int D>
void addFrames(WorldSpec<D>& ws, const ShearLayout<D>& l, double split, MaterialId material,
               std::vector<ParticleId>& lower, std::vector<ParticleId>& upper) {
    const double r = l.frameRadius;
    const double top = ws.walls[l.top].point[D - 1];
    const int countV = static_cast<int>(std::floor((top - l.box.lo[D - 1] - r) / r)) + 1;
    const int countH = frameRowsAcross(l);
    for (int pass = 0; pass < 2; ++pass) {  // lower frame first, then upper
        for (int side = 0; side < 2; ++side) {
            for (int h = 0; h < countH; ++h) {
                for (int v = 0; v < countV; ++v) {
                    Vec<D> x = Vec<D>::Zero();
                    x[0] = side == 0 ? l.box.lo[0] - r : l.box.hi[0] + r;
                    x[D - 1] = l.box.lo[D - 1] + 0.5 * r + v * r;
                    if constexpr (D == 3) x[1] = l.box.lo[1] + 0.5 * r + h * r;
                    if ((x[D - 1] >= split) != (pass == 1)) continue;
                    addFrameBody(ws, l, x, material, pass == 0 ? lower : upper);
                }
            }
        }
    }
}

/// The shelves along the shear plane, one frame row each, as long as the shear is wide: the
/// lower box's, fixed, outward of its far side (x > hi), under the part of the upper box that
/// overhangs it; the upper box's, moving with it, outward of its near side (x < lo), which
/// covers the lower box where the upper one has moved away. A lab box's rims do the same;
/// without them grains fall out of the box once the gap is a few grains wide (29 % of a 2D
/// box's grains after 12 mm, tests/studies/README.md, session 13). They start outside the
/// specimen, so nothing touches them before the shear.
template <int D>
void addShelves(WorldSpec<D>& ws, const ShearLayout<D>& l, double split, double reach,
                MaterialId material, std::vector<ParticleId>& lower,
                std::vector<ParticleId>& upper) {
    const double r = l.frameRadius;
    // The frame rows next to the plane, as addFrames places them.
    auto row = [&](int v) { return l.box.lo[D - 1] + 0.5 * r + v * r; };
    int v = std::max(0, static_cast<int>(std::ceil((split - row(0)) / r)));
    while (row(v) < split) ++v;
    while (v > 0 && row(v - 1) >= split) --v;
    const double above = row(v), below = row(v - 1);
    const int count = static_cast<int>(std::ceil(reach / r)) + 1;
    const int countH = frameRowsAcross(l);
    for (int shelf = 0; shelf < 2; ++shelf) {  // lower box's first, then upper
        for (int h = 0; h < countH; ++h) {
            for (int k = 1; k <= count; ++k) {
                Vec<D> x = Vec<D>::Zero();
                x[0] = shelf == 0 ? l.box.hi[0] + r + k * r : l.box.lo[0] - r - k * r;
                x[D - 1] = shelf == 0 ? below : above;
                if constexpr (D == 3) x[1] = l.box.lo[1] + 0.5 * r + h * r;
                addFrameBody(ws, l, x, material, shelf == 0 ? lower : upper);
            }
        }
    }
}

template <int D>
Result<WorldSpec<D>> boxSpec(const WorldState<D>& w, const ShearLayout<D>& l,
                             const DirectShearSpec<D>& spec, std::vector<ParticleId>& lower,
                             std::vector<ParticleId>& upper) {
    WorldSpec<D> ws;
    ws.settings = w.settings;
    ws.settings.timeStep = w.timeStep;
    const std::int32_t wallRef = l.sides.empty() ? l.bottom : l.sides.front();
    const MaterialId n = static_cast<MaterialId>(w.materials.count());
    std::vector<std::uint8_t> isWall(n, 0);
    for (const auto& wall : w.walls.spec) isWall[wall.material] = 1;
    ws.materials =
        boxMaterials(w.materials, w.walls.spec[wallRef].material, isWall, spec.platenFriction);
    for (std::size_t k = 0; k < w.walls.size(); ++k) {
        const auto idx = static_cast<std::int32_t>(k);
        if (std::find(l.sides.begin(), l.sides.end(), idx) != l.sides.end()) continue;
        WallSpec<D> wall = w.walls.spec[k];
        if (idx == l.top) {
            wall.material = static_cast<MaterialId>(n + 1);
            wall.servo = ServoSettings{};
            wall.velocity = Vec<D>::Zero();
        }
        ws.walls.push_back(wall);
    }
    const auto& ps = w.particles;
    for (std::size_t id = 0; id < ps.indexOfId.size(); ++id) {
        ws.particles.push_back(copyBody(w, ps.indexOfId[id]));
    }
    ShearLayout<D> placed = l;  // wall indices in the new list
    placed.top = -1;
    for (std::size_t k = 0; k < ws.walls.size(); ++k) {
        if (ws.walls[k].material == n + 1) placed.top = static_cast<std::int32_t>(k);
    }
    addFrames(ws, placed, spec.splitHeight, n, lower, upper);
    addShelves(ws, placed, spec.splitHeight, spec.maxDisplacement, n, lower, upper);
    const auto& bs = w.bonds;
    for (std::size_t b = 0; b < bs.size(); ++b) {
        if (!bs.broken[b]) ws.bonds.push_back({bs.a[b], bs.b[b], bs.param[b]});
    }
    return ws;
}

}  // namespace

template <int D>
Result<ShearBox<D>> buildShearBox(const World<D>& specimen, const DirectShearSpec<D>& spec,
                                  const std::function<bool()>& stop) {
    RHIZO_RETURN_IF_ERROR(validateDirectShearSpec(specimen, spec));
    const WorldState<D>& w = specimen.state();
    const ShearLayout<D> layout = shearLayout(w, spec);
    std::vector<ParticleId> lower, upper;
    auto ws = boxSpec(w, layout, spec, lower, upper);
    if (!ws) return ws.status();
    std::size_t platen = 0;
    for (std::size_t k = 0; k < ws->walls.size(); ++k) {
        if (ws->walls[k].material == w.materials.count() + 1) platen = k;
    }
    auto world = World<D>::create(std::move(*ws), spec.threads);
    if (!world) return world.status();
    const auto& ps = w.particles;
    for (std::size_t id = 0; id < ps.indexOfId.size(); ++id) {
        const Vec<D>& f = ps.externalForce[ps.indexOfId[id]];
        if (!f.isZero(0.0)) {
            RHIZO_RETURN_IF_ERROR(world->setExternalForce(static_cast<ParticleId>(id), f));
        }
    }
    ShearBox<D> box{std::move(*world),
                    BodySet::of(lower),
                    BodySet::of(upper),
                    platen,
                    layout.area,
                    spec.splitHeight,
                    0};
    RHIZO_RETURN_IF_ERROR(consolidate(box, spec, w.settings.localDamping, stop));
    return box;
}

template <int D>
Status consolidate(ShearBox<D>& box, const DirectShearSpec<D>& spec, double finalDamping,
                   const std::function<bool()>& stop) {
    World<D>& world = box.world;
    ServoSettings servo;
    servo.enabled = true;
    servo.targetStress = spec.normalStress;
    servo.area = box.area;
    servo.relaxation = spec.servoRelaxation;
    servo.maxSpeed = spec.servoMaxSpeed > 0.0 ? spec.servoMaxSpeed : spec.shearVelocity;
    RHIZO_RETURN_IF_ERROR(world.setWallServo(box.platen, servo));
    RHIZO_RETURN_IF_ERROR(world.setLocalDamping(spec.consolidationDamping));
    constexpr std::int64_t kCheckEvery = 200;
    int held = 0;
    PlatenIntegral integral(box, spec);
    while (box.consolidationSteps < spec.consolidationSteps && held < 5) {
        double sum = 0.0;  // the mean over the check window: single steps rattle
        for (std::int64_t k = 0; k < kCheckEvery; ++k) {
            if (stop && stop()) {  // every step: a step of a large box can take 10 ms
                return cancelled("shear consolidation stopped at step " +
                                 std::to_string(box.consolidationSteps + k));
            }
            RHIZO_RETURN_IF_ERROR(world.run(1));
            const double stress = platenStress(box);
            sum += stress;
            RHIZO_RETURN_IF_ERROR(integral.update(world, stress));
        }
        box.consolidationSteps += kCheckEvery;
        const double stress = sum / kCheckEvery;
        const double tolerance = std::max(0.01 * spec.normalStress, 1.0);  // [Pa]
        held = std::fabs(stress - spec.normalStress) < tolerance ? held + 1 : 0;
    }
    return world.setLocalDamping(finalDamping);
}

template <int D>
double platenMass(const WorldState<D>& w, std::size_t platen, double split,
                  const DirectShearSpec<D>& spec) {
    if (spec.platenMass > 0.0) return spec.platenMass;
    const auto& ps = w.particles;
    double mass = 0.0;  // [kg] (2D: kg/m)
    for (std::size_t k = 0; k < ps.size(); ++k) {
        if (ps.motion[k] == Motion::kFree && ps.position[k][D - 1] > split) mass += ps.mass[k];
    }
    constexpr double kOmegaDt = 0.25;  // ω·Δt of the platen on its contacts [-]
    const double stable =
        w.walls.contactStiffness[platen] * w.timeStep * w.timeStep / (kOmegaDt * kOmegaDt);
    return std::max({mass, stable, std::numeric_limits<double>::min()});
}

template <int D>
double platenStress(const ShearBox<D>& box) {
    const WorldState<D>& w = box.world.state();
    return -w.walls.force[box.platen].dot(w.walls.spec[box.platen].normal) / box.area;
}

template ShearLayout<2> shearLayout<2>(const WorldState<2>&, const DirectShearSpec<2>&);
template ShearLayout<3> shearLayout<3>(const WorldState<3>&, const DirectShearSpec<3>&);
template Result<ShearBox<2>> buildShearBox<2>(const World<2>&, const DirectShearSpec<2>&,
                                              const std::function<bool()>&);
template Result<ShearBox<3>> buildShearBox<3>(const World<3>&, const DirectShearSpec<3>&,
                                              const std::function<bool()>&);
template Status consolidate<2>(ShearBox<2>&, const DirectShearSpec<2>&, double,
                               const std::function<bool()>&);
template Status consolidate<3>(ShearBox<3>&, const DirectShearSpec<3>&, double,
                               const std::function<bool()>&);
template double platenMass<2>(const WorldState<2>&, std::size_t, double, const DirectShearSpec<2>&);
template double platenMass<3>(const WorldState<3>&, std::size_t, double, const DirectShearSpec<3>&);
template double platenStress<2>(const ShearBox<2>&);
template double platenStress<3>(const ShearBox<3>&);

}  // namespace rhizo
