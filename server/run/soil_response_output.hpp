#pragma once
/// A growth job's soil response (core/scenes/growth/soil_response.hpp) as its results: metrics
/// whose names carry the region, the two ratios as series against distance, and the displacement
/// per grain as a serialised rhizo.v1.DisplacementField (the "displacement" artefact). The names
/// and units are listed in the README's "Service" section and in proto/rhizo/v1/jobs.proto.
///
/// Regions: "wall" (the first grain layer on the root, [r, r + d̄)), "r1_2", "r2_4", "r4_8",
/// "r8_16" (the bands [1, 2) ... [8, 16) × r, starting no nearer than r + d̄) and "far"
/// ([16 r, ∞)). A region that is not measured (no volume in the measurement box, no pore space
/// or no stress before growth) has no metric and no series point.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/scenes/growth/soil_response.hpp"
#include "server/jobs/job_record.hpp"

namespace rhizo::server {

/// Appends the response's metrics and its "porosity_reduction_ratio" and
/// "stress_increase_ratio" series (x: band mid-radius / r, the measured bands in order).
template <int D>
void appendSoilResponse(const SoilResponse<D>& response, std::vector<Metric>& metrics,
                        std::vector<SeriesData>& series);

/// The displacement field's bytes (rhizo.v1.DisplacementField) at world step `step`.
template <int D>
std::vector<std::byte> displacementArtefact(const SoilResponse<D>& response, std::int64_t step);

}  // namespace rhizo::server
