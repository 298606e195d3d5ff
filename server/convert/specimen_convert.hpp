#pragma once
/// rhizo.v1.SpecimenSpec ⇄ core SpecimenSpec<D>. `resolveSpecimen` fills every unset field with
/// the core's default (so the stored spec says what ran) and checks every field with its proto
/// path and unit, then the physical consistency (box vs particle size, particle count vs the
/// server's limit) and finally the core's own validation. Thread-safety: pure functions.

#include <string>

#include "core/scenes/specimen/specimen.hpp"
#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

Status resolveSpecimen(v1::SpecimenSpec& spec, const std::string& path, const Limits& limits);

/// A resolved spec to the core's (`resolveSpecimen` first); D must equal spec.dimension().
template <int D>
SpecimenSpec<D> toCoreSpecimen(const v1::SpecimenSpec& spec, int threads);

/// Box size per axis [m] of a resolved spec.
std::vector<double> specimenBox(const v1::SpecimenSpec& spec);

}  // namespace rhizo::server
