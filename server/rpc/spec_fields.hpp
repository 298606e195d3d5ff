#pragma once
/// The dry run's field table (ResolveSpec): every leaf of a resolved spec's JSON form, named by
/// the path syntax sweeps use ("specimen.box_m[0]"), with its value, its unit and the range the
/// server's converters checked it against — recorded while they checked (RangeRecorder), so the
/// bounds live in the converters alone. Thread-safety: pure functions.

#include <string>
#include <vector>

#include "rhizo/v1/service.pb.h"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

/// The leaves of `resolved` in JSON order, each with the range recorded at its path (the first
/// one, when a field was checked twice), its unit (the recorded one, else its name's suffix) and,
/// for an enum, its value names (from the proto's descriptor).
std::vector<v1::SpecField> specFields(const v1::JobSpec& resolved,
                                      const std::vector<CheckedRange>& ranges);

/// The leaves of `request`, the spec as a client wrote it (embedded upstream specs included, at
/// their paths there: "growth.specimen.spec.porosity"), with their units, the ranges checked at
/// those paths and an enum's values: the table `rhizo spec example` comments its fields from.
std::vector<v1::SpecField> requestFields(const v1::JobSpec& request,
                                         const std::vector<CheckedRange>& ranges);

/// The SI unit a field name carries in its suffix ("pull_velocity_m_per_s" → "m/s"), "" when none.
std::string unitOfName(const std::string& name);

}  // namespace rhizo::server
