#pragma once
/// `rhizo submit FILE --set path=value`: a field of the spec set by the path syntax sweeps use
/// (server/convert/field_path.hpp: "growth.roots[0].diameter_m", "specimen.box_m[1]"), applied
/// to the spec's JSON form (proto field names) and parsed back with spec_file's checks, so a
/// misspelt field gets "did you mean". The value is JSON ("0.002", "[0.02, 0.03]", "true") or,
/// when it is not, a string ("PREPARATION_METHOD_LAYERED_DEPOSITION").
/// Thread-safety: pure functions.

#include <string>
#include <vector>

#include "rhizo/v1/jobs.pb.h"

namespace rhizo::cli {

/// Applies every "path=value" in order; false with `*error` naming the --set that failed.
bool applyOverrides(const std::vector<std::string>& sets, v1::JobSpec* spec, std::string* error);

}  // namespace rhizo::cli
