#pragma once
/// rhizo.v1.GrowthSpec ⇄ core GrowthSpec<D>. `resolveGrowth` fills unset fields with the core's
/// defaults (an empty seed_m is left empty: the runner picks a pore near the top centre), checks
/// every field with its proto path and unit, the roots against the specimen's box, the limits,
/// then the core's validation. The specimen input itself is resolved by the caller.
/// Thread-safety: pure functions.

#include <string>
#include <vector>

#include "core/scenes/growth/root_spec.hpp"
#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

/// `box` [m] per axis of the specimen the roots grow in (its size gives D).
Status resolveGrowth(v1::GrowthSpec& spec, const std::vector<double>& box, const std::string& path,
                     const Limits& limits);

/// Roots without seed_m get a placeholder seed inside `box` (the runner replaces it).
template <int D>
GrowthSpec<D> toCoreGrowth(const v1::GrowthSpec& spec, const std::vector<double>& box);

}  // namespace rhizo::server
