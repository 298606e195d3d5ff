#pragma once
/// Expands a sweep into its child specs: the cartesian product of the axes (first axis slowest),
/// each axis a field path into the base spec's JSON form (proto field names, '.' between
/// fields, [k] for a list element that exists in the base), e.g. "growth.roots[0].diameter_m".
/// An axis's linked fields take their k-th value together with the axis's k-th value.
/// A path the spec does not have, or a value its field cannot take, is kInvalidArgument naming
/// the axis. Thread-safety: pure function.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

inline constexpr std::size_t kMaxSweepChildren = 1000;

/// The element a sweep's field path names in `doc` (the spec's JSON form, as above); nullptr when
/// a step is missing (unless `create`: then missing object members are made), a list index is
/// not a number or out of range, or a step is not an object or a list.
nlohmann::json* fieldAt(nlohmann::json& doc, const std::string& field, bool create);
const nlohmann::json* fieldAt(const nlohmann::json& doc, const std::string& field);

Result<std::vector<v1::JobSpec>> expandSweep(const v1::SweepSpec& sweep, const std::string& path,
                                             const Limits& limits);

}  // namespace rhizo::server
