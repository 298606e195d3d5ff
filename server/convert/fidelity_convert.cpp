#include "server/convert/fidelity_convert.hpp"

namespace rhizo::server {

StageFidelity presetKnobs(v1::Fidelity preset) {
    StageFidelity k;  // reference: every knob neutral
    switch (preset) {
        case v1::FIDELITY_BALANCED:  // provisional (jobs.proto)
            k.massScale = 4.0;
            k.stiffnessScale = 0.5;
            k.dormantMargin = 0.08;
            break;
        case v1::FIDELITY_DRAFT:  // provisional (jobs.proto)
            k.massScale = 16.0;
            k.stiffnessScale = 0.25;
            k.dormantMargin = 0.06;
            break;
        default:
            break;
    }
    return k;
}

const char* fidelityName(v1::Fidelity preset) {
    switch (preset) {
        case v1::FIDELITY_BALANCED:
            return "balanced";
        case v1::FIDELITY_DRAFT:
            return "draft";
        default:
            return "reference";
    }
}

Status resolveFidelity(v1::Fidelity& preset, v1::FidelityKnobs& k, const std::string& path) {
    if (!v1::Fidelity_IsValid(preset)) {
        return FieldCheck(path)
            .fail("fidelity", static_cast<double>(preset), "",
                  "is not a preset (FIDELITY_REFERENCE, FIDELITY_BALANCED or FIDELITY_DRAFT)")
            .status();
    }
    if (preset == v1::FIDELITY_UNSPECIFIED) preset = v1::FIDELITY_REFERENCE;
    const StageFidelity d = presetKnobs(preset);
    if (!k.has_time_step_fraction()) k.set_time_step_fraction(d.timeStepFraction);
    if (!k.has_mass_scale()) k.set_mass_scale(d.massScale);
    if (!k.has_stiffness_scale()) k.set_stiffness_scale(d.stiffnessScale);
    if (!k.has_dormant_margin_m()) k.set_dormant_margin_m(d.dormantMargin);
    if (!k.has_skin_m()) k.set_skin_m(d.skin);
    FieldCheck c(path + ".fidelity_knobs");
    c.range("time_step_fraction", k.time_step_fraction(), 0.0, 1.0, "", FieldCheck::kOpenLow)
        .range("mass_scale", k.mass_scale(), 1.0, 1e6)
        .range("stiffness_scale", k.stiffness_scale(), 1e-4, 1.0)
        .range("dormant_margin_m", k.dormant_margin_m(), 0.0, 1000.0, "m")
        .range("skin_m", k.skin_m(), 0.0, 1.0, "m");
    return c.status();
}

Result<StageFidelity> fidelityToCore(v1::Fidelity preset, const v1::FidelityKnobs& knobs,
                                     const std::string& path) {
    v1::FidelityKnobs k = knobs;
    RHIZO_RETURN_IF_ERROR(resolveFidelity(preset, k, path));
    StageFidelity f;
    f.timeStepFraction = k.time_step_fraction();
    f.massScale = k.mass_scale();
    f.stiffnessScale = k.stiffness_scale();
    f.dormantMargin = k.dormant_margin_m();
    f.skin = k.skin_m();
    if (Status core = validateStageFidelity(f, path + ".fidelity_knobs"); !core) {
        return Status(core.code(), path + " (as the core reads it): " + core.message());
    }
    return f;
}

}  // namespace rhizo::server
