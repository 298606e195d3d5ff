// 3D through a real rhizod: a specimen of spheres, an unseeded root grown in it (the runner picks
// the seed and takes the dimension from the specimen, not from the root's seed_m) and its
// pullout, with the numbers checked for sense (inside the box, 3D units, finite and positive).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "server/rpc/proto_convert.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

/// The pullout's peak-force metric (the `edge` parcel renames it to "peak_force": a merge fix).
constexpr const char* kPeakForceMetric = "peak_force";

/// A 20 mm cube of ≈ 300 spheres of 2.5–3.5 mm (a loose packing that a box of ≈ 7 grain
/// diameters reaches quickly).
constexpr const char* kSphereSpecimen =
    R"({"dimension": 3, "box_m": [0.02, 0.02, 0.02], "min_diameter_m": 0.0025,
        "max_diameter_m": 0.0035, "porosity": 0.45, "seed": 3})";

/// A 3 mm root of 4 mm without seed_m (the runner's pore near the top centre), grown fast as in
/// the fixture's growthSpec, and a quick pull of 2 mm.
v1::JobSpec unseededPullout3d() {
    v1::JobSpec spec;
    auto* p = spec.mutable_pullout();
    *p->mutable_growth()->mutable_spec() = growthSpec(0.003, 0.004, kSphereSpecimen).growth();
    p->set_pull_velocity_m_per_s(0.05);
    p->set_max_displacement_m(0.002);
    return spec;
}

std::map<std::string, v1::Metric> metricRecordsOf(const Client& c, const std::string& id) {
    std::map<std::string, v1::Metric> m;
    const v1::JobResult r = c.result(id);
    for (const auto& x : r.metrics()) m[x.name()] = x;
    return m;
}

TEST(ThreeD, AnUnseededGrowthAndItsPulloutRunInTheSpecimensDimension) {
    ServerConfig config;
    config.limits.maxParticles = 50'000;
    TestServer server(config);
    Client c(server.port());
    const std::string id = c.submitOk(unseededPullout3d());
    ASSERT_EQ(c.waitFinal(id, 240.0), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    const v1::Job pull = c.get(id);
    const v1::Job growth = c.get(pull.input_ids(0));
    const v1::Job specimen = c.get(growth.input_ids(0));
    ASSERT_EQ(growth.state(), v1::JOB_STATE_SUCCEEDED) << growth.error();
    EXPECT_EQ(specimen.spec().specimen().dimension(), 3);
    EXPECT_EQ(growth.spec().growth().roots(0).seed_m_size(), 0) << "the stored root is unseeded";

    const auto soil = metricRecordsOf(c, specimen.id());
    EXPECT_GT(soil.at("particles").value(), 100.0);
    EXPECT_LT(soil.at("particles").value(), 1000.0);
    EXPECT_NEAR(soil.at("porosity").value(), 0.45, 0.02);

    // The grown root: inside the cube, near its length, starting near the top centre.
    const auto grown = metricRecordsOf(c, growth.id());
    EXPECT_NEAR(grown.at("root_length_m").value(), 0.004, 0.001);
    EXPECT_EQ(grown.at("growth_work").unit(), "J");  // 3D: J, not J/m
    v1::GetTrajectoryRequest treq;
    treq.set_id(growth.id());
    v1::GetTrajectoryResponse traj;
    auto ctx = c.context();
    ASSERT_TRUE(c.stub().GetTrajectory(ctx.get(), treq, &traj).ok());
    ASSERT_EQ(traj.roots_size(), 1);
    ASSERT_GE(traj.roots(0).nodes_size(), 2);
    for (const auto& n : traj.roots(0).nodes()) {
        for (double x : {n.x_m(), n.y_m(), n.z_m()}) {
            EXPECT_GT(x, 0.0);
            EXPECT_LT(x, 0.02);
        }
        EXPECT_NEAR(n.radius_m(), 0.0015, 0.0005);
    }
    const auto& base = traj.roots(0).nodes(0);
    EXPECT_NEAR(base.x_m(), 0.01, 0.005) << "seeded near the top centre";
    EXPECT_NEAR(base.y_m(), 0.01, 0.005) << "seeded near the top centre";
    EXPECT_GT(base.z_m(), 0.01) << "seeded in the upper half";
    const auto& tip = traj.roots(0).nodes(traj.roots(0).nodes_size() - 1);
    EXPECT_LT(tip.z_m(), base.z_m()) << "it grew down";

    // The soil's response in 3D (soil_response_test.cpp checks the 2D values against the core):
    // a field of every sphere with z, the surface's rise along +z, a stress on the root.
    EXPECT_GT(grown.at("root_radial_stress").value(), 0.0);
    EXPECT_EQ(grown.at("root_radial_stress").unit(), "Pa");
    EXPECT_GE(grown.at("heave_max").value(), grown.at("heave_mean").value());
    EXPECT_EQ(grown.at("displaced_grains").value(), soil.at("particles").value());
    v1::GetDisplacementRequest dreq;
    dreq.set_id(growth.id());
    v1::DisplacementField field;
    ctx = c.context();
    ASSERT_TRUE(c.stub().GetDisplacement(ctx.get(), dreq, &field).ok());
    EXPECT_EQ(field.dimension(), 3);
    EXPECT_EQ(field.grain_id_size(), static_cast<int>(soil.at("particles").value()));
    EXPECT_EQ(field.z_m_size(), field.grain_id_size());
    EXPECT_EQ(field.dz_m_size(), field.grain_id_size());
    for (int g = 0; g < field.grain_id_size(); ++g) {
        EXPECT_DOUBLE_EQ(field.magnitude_m(g),
                         std::sqrt(field.dx_m(g) * field.dx_m(g) + field.dy_m(g) * field.dy_m(g) +
                                   field.dz_m(g) * field.dz_m(g)));
    }

    // The pull: a finite positive peak in newtons, a curve, the clamp's cross-section π d²/4.
    const auto pulled = metricRecordsOf(c, id);
    const v1::Metric& peak = pulled.at(kPeakForceMetric);
    EXPECT_EQ(peak.unit(), "N");
    EXPECT_TRUE(std::isfinite(peak.value()));
    EXPECT_GT(peak.value(), 0.0);
    EXPECT_GT(pulled.at("steps").value(), 0.0);
    const double d = pulled.at("root_diameter_m").value();
    EXPECT_NEAR(d, 0.003, 0.0005);
    EXPECT_NEAR(pulled.at("pullout_strength_pa").value(), peak.value() / (M_PI * d * d / 4.0),
                1e-9 * pulled.at("pullout_strength_pa").value());
    EXPECT_FALSE(c.result(id).failure_mode().empty());
    v1::GetSeriesRequest sreq;
    sreq.set_id(id);
    sreq.set_name("force_displacement");
    v1::GetSeriesResponse series;
    auto ctx2 = c.context();
    ASSERT_TRUE(c.stub().GetSeries(ctx2.get(), sreq, &series).ok());
    ASSERT_EQ(series.series_size(), 1);
    EXPECT_GT(series.series(0).points_size(), 3);
    EXPECT_EQ(series.series(0).y_unit(), "N");
    std::printf(
        "3D: %.0f spheres; growth %.0f steps (%.1f s), pull %.0f steps (%.1f s), peak %.4g N\n",
        soil.at("particles").value(), grown.at("steps").value(),
        fromTimestamp(growth.finished_at()) - fromTimestamp(growth.started_at()),
        pulled.at("steps").value(),
        fromTimestamp(pull.finished_at()) - fromTimestamp(pull.started_at()), peak.value());
}

}  // namespace
}  // namespace rhizo::server::testing
