// The reference scene's free surface through a real rhizod on 127.0.0.1: the reduced reference
// growth (tests/studies/reference/growth_reduced.json) shrunk further to the core reference-run
// test's size (a 0.072 m × 0.048 m box, a 12 mm root grown at 0.1 m/s: seconds, not the hours
// of the file's 0.15 m × 0.1 m box and 40 mm root), grown twice in one specimen — under the
// file's free-surface lid, and with the lid rigid — then pulled out through the free surface.
// A growing root displaces soil: under a free surface the lid (a servo at zero stress) rises
// with it, a rigid lid stays where the specimen left it.
#include <gtest/gtest.h>

#include <fstream>
#include <span>
#include <sstream>
#include <string>

#include "core/scenes/stage_boundary.hpp"
#include "core/walls/lid.hpp"
#include "core/world/world.hpp"
#include "server/convert/spec_json.hpp"
#include "tests/service/e2e/disk_state.hpp"
#include "tests/service/e2e/service_fixture.hpp"
#include "tests/service/study_file.hpp"

namespace rhizo::server::testing {
namespace {

/// The reduced reference growth at the core reference-run test's size (its scale 0.12 scene,
/// tests/core/scenes/reference/reference_run_test.cpp): the box, the root's seed (mid-width,
/// just below the lid, as referenceScene places it), length and elongation rate; everything
/// else, the lid included, is the file's.
v1::JobSpec ciGrowth() {
    v1::JobSpec spec = loadStudy("reference", "growth_reduced.json");
    v1::GrowthSpec& g = *spec.mutable_growth();
    auto& box = *g.mutable_specimen()->mutable_spec()->mutable_box_m();
    box.Set(0, 0.072);
    box.Set(1, 0.048);
    v1::RootSpec& root = *g.mutable_roots(0);
    root.mutable_seed_m()->Set(0, 0.5 * 0.072);
    root.mutable_seed_m()->Set(1, 0.048 - 0.5 * root.diameter_m() - 1e-4);
    root.set_total_length_m(0.012);
    root.set_elongation_rate_m_per_s(0.1);
    g.mutable_fidelity_knobs()->set_dormant_margin_m(0.02);  // two root diameters, as the core test
    return spec;
}

World<2> finalWorld(const TestServer& server, const std::string& id) {
    const std::string bytes = fileBytes(artefactPath(server.dbPath(), id, "world"));
    const auto* b = reinterpret_cast<const std::byte*>(bytes.data());
    auto world = World<2>::loadCheckpoint(std::span(b, bytes.size()), 1);
    EXPECT_TRUE(world) << id << ": " << world.status().toString();
    return std::move(world).value();
}

double lidHeight(const World<2>& world) {
    const auto lid = lidWall(world.state().walls);
    EXPECT_TRUE(lid);
    return lid ? world.state().walls.spec[*lid].point.y() : 0.0;
}

TEST(FreeSurface, TheReducedReferenceGrowthHeavesItsFreeSurfaceARigidLidStays) {
    auto server = labServer();
    Client c(server->port());
    const v1::JobSpec free = ciGrowth();
    ASSERT_EQ(free.growth().lid().mode(), v1::WallBoundary::MODE_FREE_SURFACE);
    v1::JobSpec rigid = free;
    rigid.mutable_growth()->mutable_lid()->Clear();
    rigid.mutable_growth()->mutable_lid()->set_mode(v1::WallBoundary::MODE_RIGID);
    const std::string freeId = c.submitOk(free);
    const std::string rigidId = c.submitOk(rigid);
    ASSERT_EQ(c.waitFinal(freeId), v1::JOB_STATE_SUCCEEDED) << c.get(freeId).error();
    ASSERT_EQ(c.waitFinal(rigidId), v1::JOB_STATE_SUCCEEDED) << c.get(rigidId).error();
    const std::string specimenId = c.get(freeId).input_ids(0);
    ASSERT_EQ(c.get(rigidId).input_ids(0), specimenId);  // one specimen, reused
    // On a fresh database the growth file's specimen is j-1 and its growth j-2, the id
    // pullout.json names (the README's commands).
    EXPECT_EQ(specimenId, "j-1");
    EXPECT_EQ(freeId, "j-2");

    const World<2> specimen = finalWorld(*server, specimenId);
    const World<2> heaved = finalWorld(*server, freeId);
    const World<2> held = finalWorld(*server, rigidId);
    const double before = lidHeight(specimen);
    const double rise = lidHeight(heaved) - before;
    const auto metric = metricsOf(c, freeId);
    // The soil the root displaces: its grown length × its diameter (2D, per metre), spread over
    // the box width if the soil neither compacted nor dilated.
    const double displaced = metric.at("primary_length_m") * 0.01 / 0.072;
    std::printf(
        "lid %.6g m; free surface +%.4g m (root %.4g m, L·d/W = %.4g m), heave_mean %.4g m;"
        " rigid %+.3g m\n",
        before, rise, metric.at("primary_length_m"), displaced, metric.at("heave_mean"),
        lidHeight(held) - before);
    EXPECT_GT(metric.at("primary_length_m"), 0.5 * 0.012);
    EXPECT_GT(rise, 0.0);
    EXPECT_GT(metric.at("heave_mean"), 0.0);
    // A servo at zero stress, its speed cap the file's, kept in the grown world for the pull.
    const auto& servo = heaved.state().walls.spec[*lidWall(heaved.state().walls)].servo;
    EXPECT_TRUE(servo.enabled);
    EXPECT_EQ(servo.target(), 0.0);
    EXPECT_EQ(servo.maxSpeed, 0.1);
    EXPECT_EQ(lidHeight(held), before);  // rigid: not moved at all
    EXPECT_FALSE(held.state().walls.spec[*lidWall(held.state().walls)].servo.enabled);

    // The reference pull (pullout.json) of the free-surface growth, shortened and sped up as the
    // core test's: through the lid, the root's materials inert with the walls.
    v1::JobSpec pull = loadStudy("reference", "pullout.json");
    v1::PulloutSpec& p = *pull.mutable_pullout();
    p.mutable_growth()->set_job_id(freeId);
    p.set_pull_velocity_m_per_s(0.05);
    p.set_max_displacement_m(0.003);
    p.mutable_fidelity_knobs()->set_dormant_margin_m(0.02);
    const std::string pullId = c.submitOk(pull);
    ASSERT_EQ(c.waitFinal(pullId), v1::JOB_STATE_SUCCEEDED) << c.get(pullId).error();
    EXPECT_EQ(c.result(pullId).failure_mode(), "sliding out");  // σ̄_c = 10 MPa
    const World<2> pulled = finalWorld(*server, pullId);
    const auto& lid = pulled.state().walls.spec[*lidWall(pulled.state().walls)];
    EXPECT_TRUE(lid.servo.enabled);
    EXPECT_EQ(lid.servo.target(), 0.0);
    EXPECT_EQ(lid.servo.maxSpeed, pullLidSpeed(0.1, 0.05));  // the resolved default
    const auto& w = pulled.state();
    const std::size_t soilMaterials = specimen.state().materials.count();
    int rootMaterials = 0;
    for (std::size_t m = soilMaterials; m < w.materials.count(); ++m) {
        EXPECT_TRUE(w.materials.pair(static_cast<MaterialId>(m), lid.material).inert) << m;
        ++rootMaterials;
    }
    EXPECT_EQ(rootMaterials, 2);  // the chain's and the cap's
}

}  // namespace
}  // namespace rhizo::server::testing
