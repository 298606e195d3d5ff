#pragma once
/// Validation of the pullout and direct-shear specs (issue 4's fields). Their scenes are not in
/// the core yet, so these jobs are refused after validation; the checks are in place so that a
/// client sees the same errors before and after the scenes land. Thread-safety: pure functions.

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
