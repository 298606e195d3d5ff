// A growth job's soil response through a real rhizod: the band metrics, the two series against
// distance, heave, the radial stress on the root, the displacement field (GetDisplacement) and
// stopped_by_soil per trajectory, each checked against the core's measureSoilResponse on the
// same two states (the specimen's final "world" artefact and the growth's), read back from the
// artefact files, and against physical bounds. Nothing here depends on the trajectory's shape.
#include "core/scenes/growth/soil_response.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <span>
#include <string>

#include "core/world/world.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

/// The file name of a job's latest artefact of `role`, "" if none.
std::string artefactFile(const std::string& db, const std::string& jobId, const char* role) {
    sqlite3* h = nullptr;
    std::string file;
    if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
        sqlite3_stmt* st = nullptr;
        const char* sql =
            "SELECT file FROM artefacts WHERE job_id = ? AND role = ? ORDER BY step DESC, id DESC "
            "LIMIT 1";
        if (sqlite3_prepare_v2(h, sql, -1, &st, nullptr) == SQLITE_OK) {
            sqlite3_bind_int64(st, 1, std::stoll(numericId(jobId)));
            sqlite3_bind_text(st, 2, role, -1, SQLITE_TRANSIENT);
            if (sqlite3_step(st) == SQLITE_ROW) {
                file = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
            }
        }
        sqlite3_finalize(st);
    }
    sqlite3_close(h);
    return file;
}

World<2> loadWorld(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto* b = reinterpret_cast<const std::byte*>(text.data());
    auto world = World<2>::loadCheckpoint(std::span(b, text.size()), 1);
    EXPECT_TRUE(world) << path << ": " << world.status().toString();
    return std::move(world).value();
}

/// The stored polylines as the core's trajectories, with the root's bodies (the materials added
/// after the specimen's) as the primary root's nodes.
std::vector<RootTrajectory<2>> rootsOf(const v1::GetTrajectoryResponse& stored,
                                       const WorldState<2>& after, std::size_t soilMaterials) {
    std::vector<RootTrajectory<2>> roots;
    for (const auto& poly : stored.roots()) {
        RootTrajectory<2> t{};
        for (const auto& n : poly.nodes()) {
            t.positions.emplace_back(n.x_m(), n.y_m());
            t.radii.push_back(n.radius_m());
        }
        roots.push_back(std::move(t));
    }
    for (std::size_t p = 0; p < after.particles.size(); ++p) {
        if (after.particles.material[p] >= soilMaterials)
            roots.front().nodes.push_back(after.particles.id[p]);
    }
    return roots;
}

using Metrics = std::map<std::string, double>;

/// Each region's two ratios are metrics exactly when the core measured it, with its values.
void expectRegionMetrics(const Metrics& metric, const SoilResponse<2>& core) {
    const std::vector<std::pair<std::string, const ResponseRegion*>> regions = {
        {"wall", &core.wallLayer}, {"r1_2", &core.bands[0]},  {"r2_4", &core.bands[1]},
        {"r4_8", &core.bands[2]},  {"r8_16", &core.bands[3]}, {"far", &core.farField}};
    int reported = 0;
    for (const auto& [name, region] : regions) {
        const std::string prr = "porosity_reduction_ratio_" + name;
        const std::string sir = "stress_increase_ratio_" + name;
        ASSERT_EQ(metric.count(prr), region->measured ? 1u : 0u) << name;
        ASSERT_EQ(metric.count(sir), region->measured ? 1u : 0u) << name;
        std::printf("  %-5s [%.4g, %.4g) m%s PRR %+.4f SIR %.4f\n", name.c_str(),
                    region->response.inner, region->response.outer,
                    region->measured ? "" : " (not measured)",
                    region->response.porosityReductionRatio, region->response.stressIncreaseRatio);
        if (!region->measured) continue;
        ++reported;
        EXPECT_EQ(metric.at(prr), region->response.porosityReductionRatio) << name;
        EXPECT_EQ(metric.at(sir), region->response.stressIncreaseRatio) << name;
        EXPECT_LE(metric.at(prr), 1.0) << name;  // n ≥ 0
        EXPECT_GE(metric.at(sir), 0.0) << name;
    }
    EXPECT_GE(reported, 3);
}

/// One series point per measured band, at its mid-radius over r, with the band's ratio.
void expectSeries(Client& c, const std::string& id, const SoilResponse<2>& core) {
    v1::GetSeriesRequest req;
    req.set_id(id);
    req.set_name("porosity_reduction_ratio");
    v1::GetSeriesResponse series;
    auto ctx = c.context();
    ASSERT_TRUE(c.stub().GetSeries(ctx.get(), req, &series).ok());
    ASSERT_EQ(series.series_size(), 1);
    EXPECT_EQ(series.series(0).x_name(), "distance_over_radius");
    const auto& points = series.series(0).points();
    int k = 0;
    for (const ResponseRegion& band : core.bands) {
        if (!band.measured) continue;
        ASSERT_LT(k, points.size());
        const RegionResponse& r = band.response;
        EXPECT_DOUBLE_EQ(points[k].x(), 0.5 * (r.inner + r.outer) / core.rootRadius);
        EXPECT_EQ(points[k].y(), r.porosityReductionRatio);
        ++k;
    }
    EXPECT_EQ(k, points.size());
}

/// GetDisplacement: every soil grain of the specimen, as the core has it.
void expectDisplacementField(Client& c, const std::string& id, const Metrics& metric,
                             const SoilResponse<2>& core, const World<2>& before,
                             const World<2>& after) {
    v1::GetDisplacementRequest req;
    req.set_id(id);
    v1::DisplacementField field;
    auto ctx = c.context();
    ASSERT_TRUE(c.stub().GetDisplacement(ctx.get(), req, &field).ok());
    EXPECT_EQ(field.dimension(), 2);
    EXPECT_EQ(field.step(), after.state().step);
    ASSERT_EQ(static_cast<std::size_t>(field.grain_id_size()), before.state().particles.size());
    ASSERT_EQ(static_cast<std::size_t>(field.grain_id_size()), core.displacement.size());
    EXPECT_EQ(metric.at("displaced_grains"), static_cast<double>(field.grain_id_size()));
    EXPECT_EQ(field.z_m_size(), 0);
    double largest = 0.0;
    for (int g = 0; g < field.grain_id_size(); ++g) {
        EXPECT_EQ(field.grain_id(g), core.displacement.id[g]);
        EXPECT_EQ(field.x_m(g), core.displacement.position[g].x());
        EXPECT_EQ(field.dx_m(g), core.displacement.displacement[g].x());
        EXPECT_EQ(field.dy_m(g), core.displacement.displacement[g].y());
        EXPECT_EQ(field.magnitude_m(g), core.displacement.magnitude[g]);
        EXPECT_DOUBLE_EQ(field.magnitude_m(g), std::hypot(field.dx_m(g), field.dy_m(g)));
        largest = std::max(largest, field.magnitude_m(g));
    }
    EXPECT_EQ(metric.at("displacement_max"), largest);
}

TEST(SoilResponseService, AGrowthReportsTheSoilsResponseAsTheCoreMeasuresIt) {
    TestServer server;
    Client c(server.port());
    const double diameter = 0.003;
    const std::string id = c.submitOk(growthSpec(diameter, 0.006));
    ASSERT_EQ(c.waitFinal(id), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    const std::string specimenId = c.get(id).input_ids(0);
    Metrics metric;
    const v1::JobResult result = c.result(id);
    for (const auto& m : result.metrics()) metric[m.name()] = m.value();
    v1::GetTrajectoryRequest treq;
    treq.set_id(id);
    v1::GetTrajectoryResponse stored;
    auto ctx = c.context();
    ASSERT_TRUE(c.stub().GetTrajectory(ctx.get(), treq, &stored).ok());
    ASSERT_GE(stored.roots_size(), 1);

    // The core on the same two states, read back from the artefact files.
    const std::string dir = server.dbPath() + ".artefacts/";
    const World<2> before = loadWorld(dir + artefactFile(server.dbPath(), specimenId, "world"));
    const World<2> after = loadWorld(dir + artefactFile(server.dbPath(), id, "world"));
    const std::size_t soil = before.state().materials.count();
    auto core = measureSoilResponse<2>(before.state(), after.state(),
                                       rootsOf(stored, after.state(), soil), {0.5 * diameter});
    ASSERT_TRUE(core) << core.status().toString();
    std::printf("soil response: d̄ %.4g m, heave %.3g / %.3g m, radial stress %.4g Pa\n",
                core->grainDiameter, core->heaveMean, core->heaveMax, core->rootRadialStress);

    EXPECT_EQ(metric.at("response_root_radius"), 0.5 * diameter);
    EXPECT_EQ(metric.at("wall_layer_thickness"), core->grainDiameter);
    EXPECT_EQ(metric.at("heave_mean"), core->heaveMean);
    EXPECT_EQ(metric.at("heave_max"), core->heaveMax);
    EXPECT_GE(metric.at("heave_max"), metric.at("heave_mean"));
    EXPECT_EQ(metric.at("top_grains"), static_cast<double>(core->topGrains));
    EXPECT_GT(metric.at("top_grains"), 0.0);
    EXPECT_EQ(metric.at("root_radial_stress"), core->rootRadialStress);
    EXPECT_GT(metric.at("root_radial_stress"), 0.0);  // the soil presses on the root
    expectRegionMetrics(metric, *core);
    expectSeries(c, id, *core);
    expectDisplacementField(c, id, metric, *core, before, after);

    // stopped_by_soil per trajectory: returned, stored, and counted by roots_stopped_by_soil.
    int stopped = 0;
    for (const auto& r : stored.roots()) {
        stopped += r.stopped_by_soil() ? 1 : 0;
        const std::string sql =
            "SELECT stopped_by_soil FROM trajectories WHERE job_id = ? AND root = " +
            std::to_string(r.root());
        EXPECT_EQ(queryInt(server.dbPath(), sql.c_str(), numericId(id)),
                  r.stopped_by_soil() ? 1 : 0);
    }
    EXPECT_EQ(metric.at("roots_stopped_by_soil"), stopped);

    // A job without a displacement field: NOT_FOUND, naming the job.
    v1::GetDisplacementRequest none;
    none.set_id(specimenId);
    v1::DisplacementField empty;
    ctx = c.context();
    const auto refused = c.stub().GetDisplacement(ctx.get(), none, &empty);
    EXPECT_EQ(refused.error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_NE(refused.error_message().find(specimenId), std::string::npos)
        << refused.error_message();
}

}  // namespace
}  // namespace rhizo::server::testing
