#include "server/convert/specimen_convert.hpp"

#include <numbers>
#include <optional>

#include "core/contact/contact_validation.hpp"

namespace rhizo::server {

namespace {

#define RHIZO_DEFAULT(msg, field, value) \
    if (!(msg).has_##field()) (msg).set_##field(value)

void defaultContact(v1::ContactParams& c, const ContactParams& d) {
    RHIZO_DEFAULT(c, effective_modulus_pa, d.effectiveModulus);
    RHIZO_DEFAULT(c, stiffness_ratio, d.stiffnessRatio);
    RHIZO_DEFAULT(c, friction, d.friction);
    RHIZO_DEFAULT(c, rolling_friction, d.rollingFriction);
    RHIZO_DEFAULT(c, normal_damping_ratio, d.normalDampingRatio);
}

/// The proto's names of the core's ContactParams fields (nullptr: not in the proto).
constexpr ContactFieldNames kProtoContactNames{.effectiveModulus = "effective_modulus_pa",
                                               .stiffnessRatio = "stiffness_ratio",
                                               .normalStiffness = nullptr,
                                               .shearStiffness = nullptr,
                                               .friction = "friction",
                                               .rollingFriction = "rolling_friction",
                                               .normalDampingRatio = "normal_damping_ratio",
                                               .shearDampingRatio = nullptr,
                                               .normalDampingCoeff = nullptr,
                                               .shearDampingCoeff = nullptr};

/// The core's law of a proto model; nullopt for a value this server does not know.
std::optional<ContactModel> toCoreModel(v1::ContactParams::Model m) {
    switch (m) {
        case v1::ContactParams::MODEL_UNSPECIFIED:
        case v1::ContactParams::MODEL_ROLLING_RESISTANCE:
            return ContactModel::kRollingResistance;
        case v1::ContactParams::MODEL_LINEAR:
            return ContactModel::kLinear;
        case v1::ContactParams::MODEL_HERTZ_MINDLIN:
            return ContactModel::kHertzMindlin;
        default:
            return std::nullopt;
    }
}

ContactParams toCoreContact(const v1::ContactParams& c, ContactParams base) {
    base.effectiveModulus = c.effective_modulus_pa();
    base.stiffnessRatio = c.stiffness_ratio();
    base.friction = c.friction();
    base.rollingFriction = c.rolling_friction();
    base.normalDampingRatio = c.normal_damping_ratio();
    return base;
}

/// The core's bounds of `pair` ("soil", "wall") for the dry run's field table, as the core
/// states them (contactFieldBounds): no number of them is copied here.
void noteContactBounds(const FieldCheck& check, const std::string& pair) {
    for (const ContactFieldBound& b : contactFieldBounds(kProtoContactNames)) {
        const auto bounds = b.minOpen ? (b.maxOpen ? FieldCheck::kOpen : FieldCheck::kOpenLow)
                                      : (b.maxOpen ? FieldCheck::kOpenHigh : FieldCheck::kClosed);
        FieldCheck::note(check.path(pair + "." + b.field), b.min, b.max, b.unit, bounds);
    }
}

/// The core's bounds (validateContactParams) under the proto's names, then the model: known,
/// defined in this dimension, the same for the walls as for the soil, and its law's own rules.
template <int D>
void checkContacts(FieldCheck& check, const v1::SpecimenSpec& s) {
    const SpecimenSpec<D> d;
    noteContactBounds(check, "soil");
    noteContactBounds(check, "wall");
    check
        .absorb(validateContactParams(toCoreContact(s.soil(), d.soil), check.path("soil"),
                                      kProtoContactNames))
        .absorb(validateContactParams(toCoreContact(s.wall(), d.wall), check.path("wall"),
                                      kProtoContactNames));
    if (!check.ok()) return;
    const std::optional<ContactModel> model = toCoreModel(s.soil().model());
    if (!model) {
        check.fail("soil.model", s.soil().model(), "", "is not a contact model this server knows");
        return;
    }
    if (s.wall().model() != v1::ContactParams::MODEL_UNSPECIFIED &&
        toCoreModel(s.wall().model()) != model) {
        check.fail("wall.model", s.wall().model(), "",
                   "must be unset or soil.model = " + std::to_string(s.soil().model()) +
                       " (one contact law per world)");
        return;
    }
    check.absorb(validateContactModel<D>(*model, check.path("soil.model")))
        .absorb(validateLawParams<D>(toCoreContact(s.soil(), d.soil), check.path("soil"), *model))
        .absorb(validateLawParams<D>(toCoreContact(s.wall(), d.wall), check.path("wall"), *model));
}

template <int D>
void fillDefaults(v1::SpecimenSpec& s) {
    const SpecimenSpec<D> d;
    if (s.box_m_size() == 0) {
        for (int a = 0; a < D; ++a) s.add_box_m(d.box[a]);
    }
    RHIZO_DEFAULT(s, min_diameter_m, d.sizes.minDiameter);
    RHIZO_DEFAULT(s, max_diameter_m, d.sizes.maxDiameter);
    RHIZO_DEFAULT(s, density_kg_per_m3, d.density);
    RHIZO_DEFAULT(s, porosity, D == 2 ? d.porosity : 0.40);
    defaultContact(*s.mutable_soil(), d.soil);
    defaultContact(*s.mutable_wall(), d.wall);
    if (s.method() == v1::PREPARATION_METHOD_UNSPECIFIED) {
        s.set_method(v1::PREPARATION_METHOD_RADIUS_EXPANSION);
    }
    RHIZO_DEFAULT(s, equilibrium_ratio, d.equilibriumRatio);
    RHIZO_DEFAULT(s, preparation_stress_pa, d.preparationStress);
    RHIZO_DEFAULT(s, local_damping, d.localDamping);
    RHIZO_DEFAULT(s, lower_friction, d.lowerFriction);
    RHIZO_DEFAULT(s, gravity, d.gravity);
    RHIZO_DEFAULT(s, gravity_m_per_s2, d.gravityAcceleration);
    RHIZO_DEFAULT(s, confining_stress_pa, d.confiningStress);
    RHIZO_DEFAULT(s, seed, d.seed);
    RHIZO_DEFAULT(s, max_steps, d.maxSteps);
    RHIZO_DEFAULT(s, time_step_fraction, d.timeStepFraction);
}

void checkSizes(FieldCheck& check, const v1::SpecimenSpec& s) {
    // A maximum's range starts at its minimum: checked only once the minimum passed.
    check.range("min_diameter_m", s.min_diameter_m(), 0.0, 0.1, "m", FieldCheck::kOpenLow);
    if (check.ok()) check.range("max_diameter_m", s.max_diameter_m(), s.min_diameter_m(), 0.1, "m");
    for (int k = 0; k < s.fractions_size() && check.ok(); ++k) {
        const auto& f = s.fractions(k);
        const std::string p = "fractions[" + std::to_string(k) + "]";
        check.range(p + ".min_diameter_m", f.min_diameter_m(), 0.0, 0.1, "m", FieldCheck::kOpenLow);
        if (check.ok()) {
            check.range(p + ".max_diameter_m", f.max_diameter_m(), f.min_diameter_m(), 0.1, "m");
        }
        check.range(p + ".mass_fraction", f.mass_fraction(), 0.0, 1e6, "", FieldCheck::kOpenLow);
    }
}

/// Largest and mean diameter of the distribution [m] (by number, fractions weighted by mass).
std::pair<double, double> diameters(const v1::SpecimenSpec& s) {
    if (s.fractions_size() == 0) {
        return {s.max_diameter_m(), 0.5 * (s.min_diameter_m() + s.max_diameter_m())};
    }
    double dmax = 0.0, sum = 0.0, weight = 0.0;
    for (const auto& f : s.fractions()) {
        dmax = std::max(dmax, f.max_diameter_m());
        sum += f.mass_fraction() * 0.5 * (f.min_diameter_m() + f.max_diameter_m());
        weight += f.mass_fraction();
    }
    return {dmax, weight > 0.0 ? sum / weight : dmax};
}

void checkPhysics(FieldCheck& check, const v1::SpecimenSpec& s, const Limits& limits) {
    const auto [dmax, dmean] = diameters(s);
    double volume = 1.0;
    for (int a = 0; a < s.box_m_size(); ++a) {
        const std::string f = "box_m[" + std::to_string(a) + "]";
        check.range(f, s.box_m(a), 0.0, 10.0, "m", FieldCheck::kOpenLow);
        if (check.ok() && s.box_m(a) < 5.0 * dmax) {
            check.fail(
                f, s.box_m(a), "m",
                "must be at least 5 x the largest diameter = " + fmtValue(5.0 * dmax) + " m");
        }
        volume *= s.box_m(a);
    }
    if (!check.ok()) return;
    const double particle = s.dimension() == 2 ? std::numbers::pi * dmean * dmean / 4.0
                                               : std::numbers::pi * dmean * dmean * dmean / 6.0;
    const double count = (1.0 - s.porosity()) * volume / particle;
    if (count > static_cast<double>(limits.maxParticles)) {
        check.failText("box_m",
                       "about " + fmtValue(count) + " particles of mean diameter " +
                           fmtValue(dmean) + " m exceed the server's limit of " +
                           std::to_string(limits.maxParticles) + " (--max-particles)",
                       StatusCode::kResourceExhausted);
    }
    if (s.max_steps() > limits.maxSteps) {
        check.fail("max_steps", static_cast<double>(s.max_steps()), "",
                   "exceeds the server's limit of " + std::to_string(limits.maxSteps) +
                       " steps (--max-steps)",
                   StatusCode::kResourceExhausted);
    }
}

/// Every field of a filled spec with its proto path and unit, then the physical consistency
/// (box against the grains, particle count and steps against the server's limits).
Status checkSpecimenFields(const v1::SpecimenSpec& s, const std::string& path,
                           const Limits& limits) {
    FieldCheck check(path);
    if (s.box_m_size() != s.dimension()) {
        return check
            .failText("box_m", "needs " + std::to_string(s.dimension()) +
                                   " values (one per axis), got " + std::to_string(s.box_m_size()))
            .status();
    }
    checkSizes(check, s);
    if (!v1::PreparationMethod_IsValid(s.method())) {  // a number JSON may carry
        check.fail("method", s.method(), "",
                   "must be 1 (PREPARATION_METHOD_RADIUS_EXPANSION) or 2 (_LAYERED_DEPOSITION)");
    }
    check.range("density_kg_per_m3", s.density_kg_per_m3(), 1.0, 30000.0, "kg/m³")
        .range("porosity", s.porosity(), 0.0, 1.0, "", FieldCheck::kOpen);
    if (s.dimension() == 2) {
        checkContacts<2>(check, s);
    } else {
        checkContacts<3>(check, s);
    }
    check.range("equilibrium_ratio", s.equilibrium_ratio(), 0.0, 1.0, "", FieldCheck::kOpen)
        .range("preparation_stress_pa", s.preparation_stress_pa(), 0.0, 1e9, "Pa",
               FieldCheck::kOpenLow)
        .range("local_damping", s.local_damping(), 0.0, 1.0, "", FieldCheck::kOpenHigh)
        .range("gravity_m_per_s2", s.gravity_m_per_s2(), 0.0, 1000.0, "m/s²")
        .range("confining_stress_pa", s.confining_stress_pa(), 0.0, 1e9, "Pa")
        .range("max_steps", static_cast<double>(s.max_steps()), 1.0, 1e15)
        .range("time_step_fraction", s.time_step_fraction(), 0.0, 1.0, "", FieldCheck::kOpenLow);
    if (check.ok()) checkPhysics(check, s, limits);
    return check.status();
}

}  // namespace

Status resolveSpecimen(v1::SpecimenSpec& s, const std::string& path, const Limits& limits) {
    if (s.dimension() == 0) s.set_dimension(2);
    if (s.dimension() != 2 && s.dimension() != 3) {
        return FieldCheck(path).fail("dimension", s.dimension(), "", "must be 2 or 3").status();
    }
    if (s.dimension() == 2)
        fillDefaults<2>(s);
    else
        fillDefaults<3>(s);
    return s.dimension() == 2 ? specimenToCore<2>(s, path, limits, 1).status()
                              : specimenToCore<3>(s, path, limits, 1).status();
}

template <int D>
Result<SpecimenSpec<D>> specimenToCore(const v1::SpecimenSpec& s, const std::string& path,
                                       const Limits& limits, int threads) {
    if (s.dimension() != D) {
        return FieldCheck(path)
            .fail("dimension", s.dimension(), "", "must be " + std::to_string(D) + " here")
            .status();
    }
    RHIZO_RETURN_IF_ERROR(checkSpecimenFields(s, path, limits));
    SpecimenSpec<D> core = toCoreSpecimen<D>(s, threads);
    // The core's own checks as a backstop (their names are the core's: spec.<field>).
    if (const Status valid = validateSpecimenSpec(core); !valid) {
        return Status(valid.code(), path + ": " + valid.message());
    }
    return core;
}

template <int D>
SpecimenSpec<D> toCoreSpecimen(const v1::SpecimenSpec& s, int threads) {
    SpecimenSpec<D> c;
    for (int a = 0; a < D && a < s.box_m_size(); ++a) c.box[a] = s.box_m(a);
    c.sizes.minDiameter = s.min_diameter_m();
    c.sizes.maxDiameter = s.max_diameter_m();
    for (const auto& f : s.fractions()) {
        c.sizes.fractions.push_back({f.min_diameter_m(), f.max_diameter_m(), f.mass_fraction()});
    }
    c.density = s.density_kg_per_m3();
    c.porosity = s.porosity();
    c.soil = toCoreContact(s.soil(), c.soil);
    c.wall = toCoreContact(s.wall(), c.wall);
    c.contactModel = toCoreModel(s.soil().model()).value_or(ContactModel::kRollingResistance);
    c.method = s.method() == v1::PREPARATION_METHOD_LAYERED_DEPOSITION
                   ? PreparationMethod::kLayeredDeposition
                   : PreparationMethod::kRadiusExpansion;
    c.equilibriumRatio = s.equilibrium_ratio();
    c.preparationStress = s.preparation_stress_pa();
    c.localDamping = s.local_damping();
    c.lowerFriction = s.lower_friction();
    c.gravity = s.gravity();
    c.gravityAcceleration = s.gravity_m_per_s2();
    c.confiningStress = s.confining_stress_pa();
    c.seed = s.seed();
    c.threads = threads;
    c.maxSteps = s.max_steps();
    c.timeStepFraction = s.time_step_fraction();
    return c;
}

std::vector<double> specimenBox(const v1::SpecimenSpec& spec) {
    return {spec.box_m().begin(), spec.box_m().end()};
}

template SpecimenSpec<2> toCoreSpecimen<2>(const v1::SpecimenSpec&, int);
template SpecimenSpec<3> toCoreSpecimen<3>(const v1::SpecimenSpec&, int);
template Result<SpecimenSpec<2>> specimenToCore<2>(const v1::SpecimenSpec&, const std::string&,
                                                   const Limits&, int);
template Result<SpecimenSpec<3>> specimenToCore<3>(const v1::SpecimenSpec&, const std::string&,
                                                   const Limits&, int);

}  // namespace rhizo::server
