#pragma once
/// Validation of the two trials of a grown or plain specimen, the pullout and the direct-shear
/// specs (a test of the soil, not a unit test): unset fields take the core's defaults
/// (core/scenes/pullout/pullout.hpp, direct_shear.hpp; a shear's split height defaults to half the
/// box height); what depends on the grown state (clamp nodes against the root's node count) is
/// checked by the core when the job runs. Thread-safety: pure functions.

#include <string>
#include <vector>

#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

/// Checks the pullout's own fields (the growth input is resolved by the caller); `roots` is
/// the number of roots of the growth it pulls.
Status resolvePullout(v1::PulloutSpec& spec, int roots, const std::string& path,
                      const Limits& limits);
/// Checks the shear's own fields against the specimen's box [m].
Status resolveShear(v1::ShearSpec& spec, const std::vector<double>& box, const std::string& path,
                    const Limits& limits);

}  // namespace rhizo::server
