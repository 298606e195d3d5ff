#pragma once
/// rhizo.v1 fidelity (a preset and the knobs that override it, jobs.proto's Fidelity) → core
/// StageFidelity (core/scenes/fidelity/stage_fidelity.hpp), for growths and pulls alike.
/// `resolveFidelity` names the preset (unspecified = reference), fills every unset knob with the
/// preset's value and checks the knobs with their proto path, unit and range
/// ("pullout.fidelity_knobs.mass_scale = 0.5: must be in [1, 1e+06]"); `fidelityToCore` does the
/// same on a copy (a stored spec from before the knobs resolves to the reference preset) and
/// converts. Thread-safety: pure functions.

#include <string>

#include "core/scenes/fidelity/stage_fidelity.hpp"
#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

/// The knob values of a preset (jobs.proto's Fidelity comment; provisional until the chart).
StageFidelity presetKnobs(v1::Fidelity preset);

/// "reference", "balanced" or "draft" (unspecified reads as reference).
const char* fidelityName(v1::Fidelity preset);

/// Resolves `preset` and `knobs` in place (see the file comment); `path` is the stage's
/// ("pullout"), the knobs are checked under path + ".fidelity_knobs".
Status resolveFidelity(v1::Fidelity& preset, v1::FidelityKnobs& knobs, const std::string& path);

/// The core knobs of a (resolved or stored) preset and knobs; errors as resolveFidelity.
Result<StageFidelity> fidelityToCore(v1::Fidelity preset, const v1::FidelityKnobs& knobs,
                                     const std::string& path);

}  // namespace rhizo::server
