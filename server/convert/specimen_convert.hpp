#pragma once
/// rhizo.v1.SpecimenSpec → core SpecimenSpec<D>, the one conversion of a specimen spec.
/// `resolveSpecimen` fills every unset field with the core's default (so the stored spec says
/// what ran) and converts it; `specimenToCore<D>` checks every field of a resolved spec with its
/// proto path and unit ("specimen.porosity = 1.2: must be in (0, 1)"), then the physical
/// consistency (box vs particle size, particle count vs the server's limit), converts, and runs
/// the core's own validation. Thread-safety: pure functions.

#include <string>

#include "core/scenes/specimen/specimen.hpp"
#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

/// Fills the defaults into `spec` and checks it as `specimenToCore` does (nothing is kept).
Status resolveSpecimen(v1::SpecimenSpec& spec, const std::string& path, const Limits& limits);

/// The validated core spec of a resolved spec (`resolveSpecimen` first), its World built with
/// `threads`, or the first bad field (kInvalidArgument; kResourceExhausted for a server limit)
/// naming its path under `path`. D must equal spec.dimension().
template <int D>
Result<SpecimenSpec<D>> specimenToCore(const v1::SpecimenSpec& spec, const std::string& path,
                                       const Limits& limits, int threads);

/// A resolved spec to the core's, unchecked (`specimenToCore` checks); D = spec.dimension().
template <int D>
SpecimenSpec<D> toCoreSpecimen(const v1::SpecimenSpec& spec, int threads);

/// Box size per axis [m] of a resolved spec.
std::vector<double> specimenBox(const v1::SpecimenSpec& spec);

}  // namespace rhizo::server
