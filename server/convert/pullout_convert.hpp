#pragma once
/// rhizo.v1.PulloutSpec → core PulloutSpec<D>, the one conversion of a pullout spec.
/// `checkPulloutFields` checks the fields of a resolved spec (every unset field filled with the
/// core's default, trial_convert's resolvePullout) with their proto path, unit and range
/// ("pullout.pull_velocity_m_per_s = -1 m/s: must be in (0, 10] m/s") and the server's step
/// limit; `pulloutToCore<D>` checks them, then the direction's size against D, converts, and
/// runs the core's own checks (validatePulloutNumbers). The clamped root's index depends on the
/// growth: the submission checks it against the growth's roots, the core against the grown
/// roots when the pull starts. Thread-safety: pure functions.

#include <optional>
#include <string>

#include "core/scenes/pullout/pullout.hpp"
#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

Status checkPulloutFields(const v1::PulloutSpec& spec, const std::string& path,
                          const Limits& limits);

/// The validated core spec of a resolved pullout spec, or the first bad field (kInvalidArgument,
/// kResourceExhausted for a server limit) naming its path under `path`.
template <int D>
Result<PulloutSpec<D>> pulloutToCore(const v1::PulloutSpec& spec, const std::string& path,
                                     const Limits& limits);

/// The lid of a pull out through the lid (PulloutSpec.lid, stage_boundary.hpp's
/// setUpPullThroughLid) on a lid of `area` [m²], or nullopt when the spec has none (the walls
/// and contacts as the growth left them). The spec is a checked one (checkPulloutFields).
std::optional<ServoSettings> pullLidToCore(const v1::PulloutSpec& spec, double area);

extern template Result<PulloutSpec<2>> pulloutToCore<2>(const v1::PulloutSpec&, const std::string&,
                                                        const Limits&);
extern template Result<PulloutSpec<3>> pulloutToCore<3>(const v1::PulloutSpec&, const std::string&,
                                                        const Limits&);

}  // namespace rhizo::server
