#include "server/run/soil_response_output.hpp"

#include <algorithm>
#include <string>

#include "rhizo/v1/jobs.pb.h"

namespace rhizo::server {

namespace {

constexpr const char* kBandNames[] = {"r1_2", "r2_4", "r4_8", "r8_16"};

void appendRegion(const ResponseRegion& region, const std::string& name,
                  std::vector<Metric>& metrics) {
    if (!region.measured) return;
    metrics.push_back(
        {"porosity_reduction_ratio_" + name, region.response.porosityReductionRatio, "1"});
    metrics.push_back({"stress_increase_ratio_" + name, region.response.stressIncreaseRatio, "1"});
}

}  // namespace

template <int D>
void appendSoilResponse(const SoilResponse<D>& response, std::vector<Metric>& metrics,
                        std::vector<SeriesData>& series) {
    appendRegion(response.wallLayer, "wall", metrics);
    for (std::size_t k = 0; k < response.bands.size() && k < std::size(kBandNames); ++k) {
        appendRegion(response.bands[k], kBandNames[k], metrics);
    }
    appendRegion(response.farField, "far", metrics);
    double largest = 0.0;
    for (const double u : response.displacement.magnitude) largest = std::max(largest, u);
    metrics.insert(metrics.end(),
                   {{"response_root_radius", response.rootRadius, "m"},
                    {"wall_layer_thickness", response.grainDiameter, "m"},
                    {"heave_mean", response.heaveMean, "m"},
                    {"heave_max", response.heaveMax, "m"},
                    {"top_grains", static_cast<double>(response.topGrains), "1"},
                    {"root_radial_stress", response.rootRadialStress, "Pa"},
                    {"displaced_grains", static_cast<double>(response.displacement.size()), "1"},
                    {"displacement_max", largest, "m"}});
    SeriesData prr{"porosity_reduction_ratio",
                   "distance_over_radius",
                   "1",
                   "porosity_reduction_ratio",
                   "1",
                   {}};
    SeriesData sir{
        "stress_increase_ratio", "distance_over_radius", "1", "stress_increase_ratio", "1", {}};
    for (const ResponseRegion& band : response.bands) {
        if (!band.measured) continue;
        const double x = 0.5 * (band.response.inner + band.response.outer) / response.rootRadius;
        prr.points.emplace_back(x, band.response.porosityReductionRatio);
        sir.points.emplace_back(x, band.response.stressIncreaseRatio);
    }
    series.push_back(std::move(prr));
    series.push_back(std::move(sir));
}

template <int D>
std::vector<std::byte> displacementArtefact(const SoilResponse<D>& response, std::int64_t step) {
    const GrainDisplacements<D>& g = response.displacement;
    v1::DisplacementField f;
    f.set_dimension(D);
    f.set_step(step);
    for (std::size_t k = 0; k < g.size(); ++k) {
        f.add_grain_id(g.id[k]);
        f.add_x_m(g.position[k][0]);
        f.add_y_m(g.position[k][1]);
        f.add_dx_m(g.displacement[k][0]);
        f.add_dy_m(g.displacement[k][1]);
        if constexpr (D == 3) {
            f.add_z_m(g.position[k][2]);
            f.add_dz_m(g.displacement[k][2]);
        }
        f.add_magnitude_m(g.magnitude[k]);
        f.add_radius_m(g.radius[k]);
    }
    const std::string bytes = f.SerializeAsString();
    const auto* begin = reinterpret_cast<const std::byte*>(bytes.data());
    return {begin, begin + bytes.size()};
}

template void appendSoilResponse<2>(const SoilResponse<2>&, std::vector<Metric>&,
                                    std::vector<SeriesData>&);
template void appendSoilResponse<3>(const SoilResponse<3>&, std::vector<Metric>&,
                                    std::vector<SeriesData>&);
template std::vector<std::byte> displacementArtefact<2>(const SoilResponse<2>&, std::int64_t);
template std::vector<std::byte> displacementArtefact<3>(const SoilResponse<3>&, std::int64_t);

}  // namespace rhizo::server
