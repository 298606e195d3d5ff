#include "server/convert/growth_convert.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/scenes/growth/root_seed.hpp"
#include "server/convert/boundary_convert.hpp"
#include "server/convert/fidelity_convert.hpp"

namespace rhizo::server {

namespace {

#define RHIZO_DEFAULT(msg, field, value) \
    if (!(msg).has_##field()) (msg).set_##field(value)

constexpr double kPi = std::numbers::pi;

template <int D>
void fillRoot(v1::RootSpec& r) {
    const RootSpec<D> d;
    RHIZO_DEFAULT(r, diameter_m, d.diameter);
    // An empty seed_m stays empty: the core places the root in the widest pore near the top
    // centre of the specimen it grows in (core/scenes/growth/root_seed.hpp).
    if (r.direction_size() == 0) {
        for (int a = 0; a < D; ++a) r.add_direction(d.direction[a]);
    }
    RHIZO_DEFAULT(r, taper_m_per_m, d.taper);
    RHIZO_DEFAULT(r, segment_length_m, 0.6 * r.diameter_m());
    RHIZO_DEFAULT(r, total_length_m, d.totalLength);
    RHIZO_DEFAULT(r, elongation_rate_m_per_s, d.elongationRate);
    auto& m = *r.mutable_material();
    RHIZO_DEFAULT(m, density_kg_per_m3, d.material.density);
    RHIZO_DEFAULT(m, bond_modulus_pa, d.material.bond.modulus);
    RHIZO_DEFAULT(m, bond_stiffness_ratio, d.material.bond.stiffnessRatio);
    RHIZO_DEFAULT(m, tensile_strength_pa, d.material.bond.tensileStrength);
    RHIZO_DEFAULT(m, cohesion_pa, d.material.bond.cohesion);
    RHIZO_DEFAULT(m, soil_friction, d.material.soilFriction);
    RHIZO_DEFAULT(m, soil_rolling_friction, d.material.soilRollingFriction);
    auto& u = *r.mutable_rule();
    RHIZO_DEFAULT(u, gravitropism_rad_per_m, d.rule.gravitropism);
    RHIZO_DEFAULT(u, growth_pressure_pa, d.rule.growthPressure);
    RHIZO_DEFAULT(u, max_turn_rad, d.rule.maxTurn);
    RHIZO_DEFAULT(u, deflect_limit, d.rule.deflectLimit);
    RHIZO_DEFAULT(u, candidates, d.rule.candidates);
    RHIZO_DEFAULT(u, growing_zone_stiffness, d.rule.growingZoneStiffness);
    auto& e = *r.mutable_expansion();
    RHIZO_DEFAULT(e, initial_fraction, d.expansion.initialFraction);
    RHIZO_DEFAULT(e, increment, d.expansion.increment);
    RHIZO_DEFAULT(e, relax_steps, d.expansion.relaxSteps);
    RHIZO_DEFAULT(e, max_strain_per_step, d.expansion.maxStrainPerStep);
    auto& b = *r.mutable_branching();
    RHIZO_DEFAULT(b, basal_zone_m, d.branching.basalZone);
    RHIZO_DEFAULT(b, spacing_m, d.branching.spacing);
    RHIZO_DEFAULT(b, apical_zone_m, d.branching.apicalZone);
    RHIZO_DEFAULT(b, insertion_angle_rad, d.branching.insertionAngle);
    RHIZO_DEFAULT(b, max_order, d.branching.maxOrder);
    RHIZO_DEFAULT(b, lateral_length_m, d.branching.lateralLength);
    RHIZO_DEFAULT(b, diameter_ratio, d.branching.diameterRatio);
    RHIZO_DEFAULT(b, lateral_gravitropism_rad_per_m, d.branching.lateralGravitropism);
    RHIZO_DEFAULT(r, anchor_base, d.anchorBase);
}

/// How far a straight root along `direction` gets before it leaves the box [m]: from seed_m, or,
/// for a root without one, at most from the most favourable point of the region the core picks
/// its seed in (core/scenes/growth/root_seed.hpp): the exit along each axis from that axis's
/// best end of the region, the least of them (an upper bound of the exit from any seed there).
double exitDistance(const v1::RootSpec& r, const std::vector<double>& box) {
    double norm = 0.0;
    for (double c : r.direction()) norm += c * c;
    norm = std::sqrt(norm);
    const std::size_t vertical = box.size() - 1;
    double t = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < box.size(); ++a) {
        const double v = r.direction(static_cast<int>(a)) / norm;
        double lo = 0.0;
        double hi = 0.0;
        if (r.seed_m_size() > 0) {
            lo = hi = r.seed_m(static_cast<int>(a));
        } else if (a == vertical) {
            hi = box[a] - kSeedDepthTop * r.diameter_m();
            lo = hi - kSeedDepthSpan * r.diameter_m();
        } else {
            lo = kSeedLateralStart * box[a];
            hi = (kSeedLateralStart + kSeedLateralSpan) * box[a];
        }
        if (v > 0.0) t = std::min(t, (box[a] - lo) / v);
        if (v < 0.0) t = std::min(t, -hi / v);
    }
    return t;
}

void checkGeometry(FieldCheck& c, const v1::RootSpec& r, const std::vector<double>& box) {
    const int d = static_cast<int>(box.size());
    if (r.seed_m_size() != d && r.seed_m_size() != 0) {
        c.failText("seed_m",
                   "needs " + std::to_string(d) + " values (or none: a pore near the top)");
    }
    if (r.direction_size() != d) c.failText("direction", "needs " + std::to_string(d) + " values");
    if (!c.ok()) return;
    const double smallest = *std::min_element(box.begin(), box.end());
    c.range("diameter_m", r.diameter_m(), 0.0, 0.5 * smallest, "m", FieldCheck::kOpenLow);
    // An empty seed_m is placed by the core when the growth starts (rootSeedNear, then
    // validateRootSeed in GrowthRun::start): there is no seed to check here.
    for (int a = 0; a < r.seed_m_size(); ++a) {
        c.range("seed_m[" + std::to_string(a) + "]", r.seed_m(a), 0.0,
                box[static_cast<std::size_t>(a)], "m", FieldCheck::kOpen);
    }
    double norm = 0.0;
    for (double v : r.direction()) norm += v * v;
    if (!(norm > 0.0) || !std::isfinite(norm))
        c.failText("direction", "must be finite and non-zero");
    // A field's own range before the ranges that depend on it, and those only once it passed:
    // the segment's upper end is 2 diameters, the taper's diameter / total length.
    c.range("total_length_m", r.total_length_m(), 0.0, 10.0, "m", FieldCheck::kOpenLow);
    if (c.ok()) {
        c.range("segment_length_m", r.segment_length_m(), 0.0, 2.0 * r.diameter_m(), "m",
                FieldCheck::kOpenLow)
            .range("taper_m_per_m", r.taper_m_per_m(), 0.0, r.diameter_m() / r.total_length_m(),
                   "m/m", FieldCheck::kOpenHigh);
    }
    c.range("elongation_rate_m_per_s", r.elongation_rate_m_per_s(), 0.0, 10.0, "m/s",
            FieldCheck::kOpenLow);
    if (!c.ok()) return;
    const double exit = exitDistance(r, box);
    if (r.total_length_m() > exit && r.seed_m_size() > 0) {
        c.fail("total_length_m", r.total_length_m(), "m",
               "a straight root from seed_m along direction leaves the box after " +
                   fmtValue(exit) + " m; shorten it or move the seed");
    } else if (r.total_length_m() > exit) {
        c.fail("total_length_m", r.total_length_m(), "m",
               "a straight root along direction leaves the box after at most " + fmtValue(exit) +
                   " m from any seed the core may pick (no seed_m: the widest pore 0.6-2 "
                   "diameters below the top); shorten it or give seed_m");
    }
}

void checkRoot(FieldCheck& c, const v1::RootSpec& r, const std::vector<double>& box) {
    checkGeometry(c, r, box);
    const auto& m = r.material();
    c.range("material.density_kg_per_m3", m.density_kg_per_m3(), 1.0, 30000.0, "kg/m³")
        .range("material.bond_modulus_pa", m.bond_modulus_pa(), 0.0, 1e12, "Pa",
               FieldCheck::kOpenLow)
        .range("material.bond_stiffness_ratio", m.bond_stiffness_ratio(), 0.0, 100.0, "",
               FieldCheck::kOpenLow)
        .range("material.tensile_strength_pa", m.tensile_strength_pa(), 0.0, 1e12, "Pa",
               FieldCheck::kOpenLow)
        .range("material.cohesion_pa", m.cohesion_pa(), 0.0, 1e12, "Pa", FieldCheck::kOpenLow)
        .range("material.soil_friction", m.soil_friction(), 0.0, 10.0)
        .range("material.soil_rolling_friction", m.soil_rolling_friction(), 0.0, 10.0);
    const auto& u = r.rule();
    c.range("rule.gravitropism_rad_per_m", u.gravitropism_rad_per_m(), 0.0, 1000.0, "rad/m")
        .range("rule.growth_pressure_pa", u.growth_pressure_pa(), 0.0, 1e10, "Pa",
               FieldCheck::kOpenLow)
        .range("rule.max_turn_rad", u.max_turn_rad(), 0.0, kPi / 2, "rad", FieldCheck::kOpenLow)
        .range("rule.deflect_limit", u.deflect_limit(), 1.0, 1e6)
        .range("rule.candidates", u.candidates(), 1.0, 32.0)
        .range("rule.growing_zone_stiffness", u.growing_zone_stiffness(), 0.0, 100.0, "",
               FieldCheck::kOpenLow);
    const auto& e = r.expansion();
    c.range("expansion.initial_fraction", e.initial_fraction(), 0.0, 1.0, "", FieldCheck::kOpenLow)
        .range("expansion.increment", e.increment(), 0.0, 1.0, "", FieldCheck::kOpenLow)
        .range("expansion.relax_steps", e.relax_steps(), 0.0, 1e6)
        .range("expansion.max_strain_per_step", e.max_strain_per_step(), 0.0, 0.1, "",
               FieldCheck::kOpenLow);
    if (!r.branching().enabled()) return;
    const auto& b = r.branching();
    c.range("branching.basal_zone_m", b.basal_zone_m(), 0.0, 10.0, "m")
        .range("branching.spacing_m", b.spacing_m(), 0.0, 10.0, "m", FieldCheck::kOpenLow)
        .range("branching.apical_zone_m", b.apical_zone_m(), 0.0, 10.0, "m")
        .range("branching.insertion_angle_rad", b.insertion_angle_rad(), 0.0, kPi, "rad",
               FieldCheck::kOpen)
        .range("branching.max_order", b.max_order(), 1.0, 5.0)
        .range("branching.lateral_length_m", b.lateral_length_m(), 0.0, 10.0, "m",
               FieldCheck::kOpenLow)
        .range("branching.diameter_ratio", b.diameter_ratio(), 0.0, 1.0, "", FieldCheck::kOpenLow)
        .range("branching.lateral_gravitropism_rad_per_m", b.lateral_gravitropism_rad_per_m(), 0.0,
               1000.0, "rad/m");
}

/// Every field of a filled growth spec with its proto path and unit, the roots against the
/// specimen's box, the server's limits.
Status checkGrowthFields(const v1::GrowthSpec& g, const std::vector<double>& box,
                         const std::string& path, const Limits& limits) {
    FieldCheck check(path);
    if (g.roots_size() == 0) return check.failText("roots", "at least one root is needed").status();
    if (g.roots_size() > 100) {
        return check.fail("roots", g.roots_size(), "", "at most 100 primary roots").status();
    }
    for (int k = 0; k < g.roots_size(); ++k) {
        FieldCheck rc(check.path("roots[" + std::to_string(k) + "]"));
        checkRoot(rc, g.roots(k), box);
        check.absorb(rc.status());
    }
    check.range("max_time_step_s", g.max_time_step_s(), 0.0, 1e-2, "s", FieldCheck::kOpenLow)
        .range("max_steps", static_cast<double>(g.max_steps()), 1.0, 1e15)
        .range("checkpoint_every_steps", static_cast<double>(g.checkpoint_every_steps()), 0.0,
               1e15);
    if (g.has_surcharge_pa()) check.range("surcharge_pa", g.surcharge_pa(), 0.0, 1e9, "Pa");
    if (g.has_lid() && g.has_surcharge_pa()) {
        check.failText("lid",
                       "give lid or surcharge_pa, not both (a surcharge is lid.mode MODE_SERVO "
                       "with lid.stress_pa)");
    }
    if (g.has_lid()) checkBoundary(check, "lid", g.lid());
    if (g.has_side()) checkBoundary(check, "side", g.side());
    if (check.ok() && g.max_steps() > limits.maxSteps) {
        check.fail("max_steps", static_cast<double>(g.max_steps()), "",
                   "exceeds the server's limit of " + std::to_string(limits.maxSteps) +
                       " steps (--max-steps)",
                   StatusCode::kResourceExhausted);
    }
    return check.status();
}

template <int D>
GrowthSpec<D> toCoreGrowth(const v1::GrowthSpec& spec);

}  // namespace

Status resolveGrowth(v1::GrowthSpec& g, const std::vector<double>& box, const std::string& path,
                     const Limits& limits) {
    const GrowthSpec<2> d;
    RHIZO_DEFAULT(g, max_time_step_s, d.maxTimeStep);
    RHIZO_DEFAULT(g, max_steps, d.maxSteps);
    RHIZO_DEFAULT(g, checkpoint_every_steps, 0);
    if (g.has_lid()) resolveBoundary(*g.mutable_lid(), kBoundarySpeed);
    if (g.has_side()) resolveBoundary(*g.mutable_side(), kBoundarySpeed);
    for (int k = 0; k < g.roots_size() && k < 100; ++k) {
        if (box.size() == 2)
            fillRoot<2>(*g.mutable_roots(k));
        else
            fillRoot<3>(*g.mutable_roots(k));
    }
    // Fidelity (issue 17 §1): the preset's knobs, the explicit ones kept (fidelity_convert.hpp).
    v1::Fidelity preset = g.fidelity();
    RHIZO_RETURN_IF_ERROR(resolveFidelity(preset, *g.mutable_fidelity_knobs(), path));
    g.set_fidelity(preset);
    return box.size() == 2 ? growthToCore<2>(g, box, path, limits).status()
                           : growthToCore<3>(g, box, path, limits).status();
}

template <int D>
Result<CoreGrowth<D>> growthToCore(const v1::GrowthSpec& g, const std::vector<double>& box,
                                   const std::string& path, const Limits& limits) {
    if (box.size() != static_cast<std::size_t>(D)) {
        return FieldCheck(path)
            .failText("specimen", "its box has " + std::to_string(box.size()) +
                                      " axes, the growth runs in " + std::to_string(D) + "D")
            .status();
    }
    RHIZO_RETURN_IF_ERROR(checkGrowthFields(g, box, path, limits));
    CoreGrowth<D> c;
    c.spec = toCoreGrowth<D>(g);
    c.surchargeFromLid = !g.has_surcharge_pa() && !g.has_lid();
    c.checkpointEverySteps = g.checkpoint_every_steps();
    auto fidelity = fidelityToCore(g.fidelity(), g.fidelity_knobs(), path);
    if (!fidelity) return fidelity.status();
    c.fidelity = *fidelity;
    const Vec<D> lo = Vec<D>::Zero();
    Vec<D> hi;
    for (int a = 0; a < D; ++a) hi[a] = box[static_cast<std::size_t>(a)];
    // The walls' servos act on the specimen box's faces (stage_boundary.hpp).
    if (g.has_lid()) c.boundary.lid = boundaryToServo(g.lid(), lidArea<D>(lo, hi));
    if (g.has_side()) c.boundary.side = boundaryToServo(g.side(), sideArea<D>(lo, hi));
    const Status core = validateGrowthSpec<D>(c.spec, lo, hi);
    if (!core) return Status(core.code(), path + ": " + core.message());
    return c;
}

namespace {

template <int D>
GrowthSpec<D> toCoreGrowth(const v1::GrowthSpec& g) {
    GrowthSpec<D> c;
    c.maxTimeStep = g.max_time_step_s();
    c.maxSteps = g.max_steps();
    // Unset: the runner's lid stress (CoreGrowth::surchargeFromLid), or 0 under a given lid.
    c.surcharge = g.has_surcharge_pa() ? g.surcharge_pa() : 0.0;
    for (const auto& r : g.roots()) {
        RootSpec<D> s;
        if (r.seed_m_size() == D) {  // empty: GrowthRun::start places it (root_seed.hpp)
            Vec<D> seed;
            for (int a = 0; a < D; ++a) seed[a] = r.seed_m(a);
            s.seed = seed;
        }
        for (int a = 0; a < D; ++a) s.direction[a] = r.direction(a);
        s.diameter = r.diameter_m();
        s.taper = r.taper_m_per_m();
        s.segmentLength = r.segment_length_m();
        s.totalLength = r.total_length_m();
        s.elongationRate = r.elongation_rate_m_per_s();
        s.material.density = r.material().density_kg_per_m3();
        s.material.bond.modulus = r.material().bond_modulus_pa();
        s.material.bond.stiffnessRatio = r.material().bond_stiffness_ratio();
        s.material.bond.tensileStrength = r.material().tensile_strength_pa();
        s.material.bond.cohesion = r.material().cohesion_pa();
        s.material.soilFriction = r.material().soil_friction();
        s.material.soilRollingFriction = r.material().soil_rolling_friction();
        s.rule.gravitropism = r.rule().gravitropism_rad_per_m();
        s.rule.growthPressure = r.rule().growth_pressure_pa();
        s.rule.maxTurn = r.rule().max_turn_rad();
        s.rule.deflectLimit = r.rule().deflect_limit();
        s.rule.candidates = r.rule().candidates();
        s.rule.growingZoneStiffness = r.rule().growing_zone_stiffness();
        s.expansion.initialFraction = r.expansion().initial_fraction();
        s.expansion.increment = r.expansion().increment();
        s.expansion.relaxSteps = r.expansion().relax_steps();
        s.expansion.maxStrainPerStep = r.expansion().max_strain_per_step();
        const auto& b = r.branching();
        s.branching = {
            b.enabled(),          b.basal_zone_m(),        b.spacing_m(),
            b.apical_zone_m(),    b.insertion_angle_rad(), b.max_order(),
            b.lateral_length_m(), b.diameter_ratio(),      b.lateral_gravitropism_rad_per_m()};
        s.anchorBase = r.anchor_base();
        c.roots.push_back(s);
    }
    return c;
}

}  // namespace

template Result<CoreGrowth<2>> growthToCore<2>(const v1::GrowthSpec&, const std::vector<double>&,
                                               const std::string&, const Limits&);
template Result<CoreGrowth<3>> growthToCore<3>(const v1::GrowthSpec&, const std::vector<double>&,
                                               const std::string&, const Limits&);

}  // namespace rhizo::server
