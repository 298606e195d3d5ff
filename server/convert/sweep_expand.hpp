#pragma once
/// Expands a sweep into its child specs: the cartesian product of the axes (first axis slowest),
/// each axis a field path into the base spec's JSON form (proto field names, '.' between
/// fields, [k] for a list element that exists in the base), e.g. "growth.roots[0].diameter_m".
/// An axis's linked fields take their k-th value together with the axis's k-th value.
/// A path the spec does not have, or a value its field cannot take, is kInvalidArgument naming
/// the axis. The path syntax is field_path.hpp's. Thread-safety: pure function.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"
#include "server/convert/field_path.hpp"

namespace rhizo::server {

inline constexpr std::size_t kMaxSweepChildren = 1000;

Result<std::vector<v1::JobSpec>> expandSweep(const v1::SweepSpec& sweep, const std::string& path,
                                             const Limits& limits);

}  // namespace rhizo::server
