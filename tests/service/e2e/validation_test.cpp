// Bad specs are refused before anything is stored, with the status code and a message that
// names the field path and the allowed range; limits give RESOURCE_EXHAUSTED.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

struct BadSpec {
    const char* json;
    grpc::StatusCode code;
    const char* fragment;
};

constexpr const char* kRoot = R"("specimen": {"spec": {"box_m": [0.025, 0.025]}})";

// clang-format off
const BadSpec kBadSpecs[] = {
    {R"({})", grpc::StatusCode::INVALID_ARGUMENT, "names no job kind"},
    {R"({"specimen": {"porosity": 1.2}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.porosity = 1.2: must be in (0, 1)"},
    {R"({"specimen": {"porosity": 0}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.porosity = 0"},
    {R"({"specimen": {"dimension": 4}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.dimension = 4: must be 2 or 3"},
    {R"({"specimen": {"box_m": [0.02]}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.box_m: needs 2 values"},
    {R"({"specimen": {"box_m": [0.005, 0.02]}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.box_m[0] = 0.005 m: must be at least 5 x the largest diameter"},
    {R"({"specimen": {"min_diameter_m": 0}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.min_diameter_m = 0 m: must be in (0, 0.1] m"},
    {R"({"specimen": {"min_diameter_m": 0.003, "max_diameter_m": 0.002}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.max_diameter_m = 0.002 m: must be in [0.003, 0.1] m"},
    {R"({"specimen": {"density_kg_per_m3": -5}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.density_kg_per_m3 = -5 kg/m³"},
    {R"({"specimen": {"soil": {"friction": -1}}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.soil.friction = -1: must be finite and >= 0"},
    {R"({"specimen": {"soil": {"effective_modulus_pa": 0}}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.soil.effective_modulus_pa = 0 Pa: must be finite and > 0"},
    {R"({"specimen": {"soil": {"normal_damping_ratio": 1.5}}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.soil.normal_damping_ratio = 1.5: must be in [0, 1]"},
    {R"({"specimen": {"soil": {"model": "MODEL_HERTZ_MINDLIN"}}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.soil.model: kHertzMindlin is not defined for plane disks"},
    {R"({"specimen": {"dimension": 3, "soil": {"model": "MODEL_LINEAR"}, "wall": {"model": "MODEL_HERTZ_MINDLIN"}}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.wall.model = 3: must be unset or soil.model = 1 (one contact law per world)"},
    {R"({"specimen": {"local_damping": 1}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.local_damping = 1: must be in [0, 1)"},
    {R"({"specimen": {"time_step_fraction": 1.5}})", grpc::StatusCode::INVALID_ARGUMENT, "specimen.time_step_fraction = 1.5: must be in (0, 1]"},
    {R"({"specimen": {"max_steps": "1000000000000"}})", grpc::StatusCode::RESOURCE_EXHAUSTED, "--max-steps"},
    {R"({"specimen": {"box_m": [0.6, 0.4]}})", grpc::StatusCode::RESOURCE_EXHAUSTED, "--max-particles"},
    {R"({"growth": {"specimen": {"spec": {}}}})", grpc::StatusCode::INVALID_ARGUMENT, "growth.roots: at least one root is needed"},
    {R"({"growth": {)" "\"specimen\": {}" R"(, "roots": [{}]}})", grpc::StatusCode::INVALID_ARGUMENT, "growth.specimen: name a specimen job"},
    {R"({"growth": {"specimen": {"job_id": "j-999999"}, "roots": [{}]}})", grpc::StatusCode::NOT_FOUND, "growth.specimen.job_id: no job 'j-999999'"},
    {R"({"growth": {"specimen": {"spec": {"porosity": 7}}, "roots": [{}]}})", grpc::StatusCode::INVALID_ARGUMENT, "growth.specimen.spec.porosity = 7"},
    {R"({"growth": {)" "\"specimen\": {\"spec\": {\"box_m\": [0.025, 0.025]}}" R"(, "roots": [{"diameter_m": 0.02}]}})", grpc::StatusCode::INVALID_ARGUMENT, "growth.roots[0].diameter_m = 0.02 m: must be in (0, 0.0125] m"},
    {R"({"growth": {)" "\"specimen\": {\"spec\": {\"box_m\": [0.025, 0.025]}}" R"(, "roots": [{"diameter_m": 0.003, "seed_m": [0.03, 0.01]}]}})", grpc::StatusCode::INVALID_ARGUMENT, "growth.roots[0].seed_m[0] = 0.03 m: must be in (0, 0.025) m"},
    {R"({"growth": {)" "\"specimen\": {\"spec\": {\"box_m\": [0.025, 0.025]}}" R"(, "roots": [{"diameter_m": 0.003, "total_length_m": 0.05}]}})", grpc::StatusCode::INVALID_ARGUMENT, "growth.roots[0].total_length_m = 0.05 m: a straight root along direction leaves the box after at most"},
    {R"({"growth": {)" "\"specimen\": {\"spec\": {\"box_m\": [0.025, 0.025]}}" R"(, "roots": [{"diameter_m": 0.003, "total_length_m": 0.006, "expansion": {"max_strain_per_step": 0.5}}]}})", grpc::StatusCode::INVALID_ARGUMENT, "growth.roots[0].expansion.max_strain_per_step = 0.5: must be in (0, 0.1]"},
    {R"({"growth": {)" "\"specimen\": {\"spec\": {\"box_m\": [0.025, 0.025]}}" R"(, "roots": [{"diameter_m": 0.003, "total_length_m": 0.006, "branching": {"enabled": true, "insertion_angle_rad": 4}}]}})", grpc::StatusCode::INVALID_ARGUMENT, "growth.roots[0].branching.insertion_angle_rad = 4 rad: must be in (0, 3.14159) rad"},
    {R"({"growth": {)" "\"specimen\": {\"spec\": {\"box_m\": [0.025, 0.025]}}" R"(, "roots": [{"diameter_m": 0.003, "total_length_m": 0.006}], "max_time_step_s": 0}})", grpc::StatusCode::INVALID_ARGUMENT, "growth.max_time_step_s = 0 s: must be in (0, 0.01] s"},
    {R"({"pullout": {"growth": {"spec": {)" "\"specimen\": {\"spec\": {\"box_m\": [0.025, 0.025]}}" R"(, "roots": [{"diameter_m": 0.003, "total_length_m": 0.006}]}}, "pull_velocity_m_per_s": -1, "max_displacement_m": 0.01}})", grpc::StatusCode::INVALID_ARGUMENT, "pullout.pull_velocity_m_per_s = -1 m/s: must be in (0, 10] m/s"},
    {R"({"pullout": {"growth": {"spec": {)" "\"specimen\": {\"spec\": {\"box_m\": [0.025, 0.025]}}" R"(, "roots": [{"diameter_m": 0.003, "total_length_m": 0.006}]}}, "pull_velocity_m_per_s": 0.01, "max_displacement_m": 0}})", grpc::StatusCode::INVALID_ARGUMENT, "pullout.max_displacement_m = 0 m"},
    {R"({"pullout": {"growth": {"spec": {)" "\"specimen\": {\"spec\": {\"box_m\": [0.025, 0.025]}}" R"(, "roots": [{"diameter_m": 0.003, "total_length_m": 0.006}]}}, "root": 3, "pull_velocity_m_per_s": 0.01, "max_displacement_m": 0.01}})", grpc::StatusCode::INVALID_ARGUMENT, "pullout.root = 3: must be in [0, 0]"},
    {R"({"pullout": {"growth": {"spec": {)" "\"specimen\": {\"spec\": {\"box_m\": [0.025, 0.025]}}" R"(, "roots": [{"diameter_m": 0.003, "total_length_m": 0.006}]}}, "stop_force_fraction": 1}})", grpc::StatusCode::INVALID_ARGUMENT, "pullout.stop_force_fraction = 1: must be in [0, 1)"},
    {R"({"shear": {"specimen": {"box_m": [0.02, 0.02]}, "split_height_m": 1.0, "normal_stress_pa": 1e4, "shear_velocity_m_per_s": 0.01, "max_displacement_m": 0.002}})", grpc::StatusCode::INVALID_ARGUMENT, "shear.split_height_m = 1 m: must be in (0, 0.02) m"},
    {R"({"shear": {"specimen": {"box_m": [0.02, 0.02]}, "split_height_m": 0.01, "normal_stress_pa": -5, "shear_velocity_m_per_s": 0.01, "max_displacement_m": 0.002}})", grpc::StatusCode::INVALID_ARGUMENT, "shear.normal_stress_pa = -5 Pa: must be in [0, 1e+09] Pa"},
    {R"({"shear": {"split_height_m": 0.01}})", grpc::StatusCode::INVALID_ARGUMENT, "shear: name or embed the specimen or growth"},
    {R"({"sweep": {"base": {"specimen": {}}}})", grpc::StatusCode::INVALID_ARGUMENT, "sweep.axes: at least one axis is needed"},
    {R"({"sweep": {"base": {"sweep": {}}, "axes": [{"field": "x", "values": [1]}]}})", grpc::StatusCode::INVALID_ARGUMENT, "sweep.base: cannot itself be a sweep"},
    {R"({"sweep": {"base": {"specimen": {}}, "axes": [{"field": "specimen.nope", "values": [1]}]}})", grpc::StatusCode::INVALID_ARGUMENT, "nope"},
    {R"({"sweep": {"base": {"specimen": {}}, "axes": [{"field": "specimen.porosity", "values": [0.2, 2]}]}})", grpc::StatusCode::INVALID_ARGUMENT, "sweep.children[1].specimen.porosity = 2"},
    {R"({"sweep": {"base": {"specimen": {}}, "axes": [{"field": "specimen.porosity", "values": []}]}})", grpc::StatusCode::INVALID_ARGUMENT, "sweep.axes[0].values: at least one value"},
};
// clang-format on

TEST(Validation, BadSpecsAreRefusedWithTheFieldPathAndNothingIsStored) {
    ServerConfig config;
    config.limits.maxParticles = 50'000;
    config.limits.maxSteps = 50'000'000;
    TestServer server(config);
    Client c(server.port());
    ASSERT_GE(std::size(kBadSpecs), 20u);
    for (const BadSpec& bad : kBadSpecs) {
        SCOPED_TRACE(bad.json);
        v1::JobSpec spec;
        const auto parsed = google::protobuf::util::JsonStringToMessage(bad.json, &spec);
        ASSERT_TRUE(parsed.ok()) << parsed.message();
        v1::SubmitJobResponse resp;
        const auto s = c.submit(spec, &resp);
        EXPECT_EQ(s.error_code(), bad.code) << s.error_message();
        EXPECT_NE(s.error_message().find(bad.fragment), std::string::npos) << s.error_message();
    }
    EXPECT_EQ(c.list({}).size(), 0u);
    EXPECT_EQ(queryInt(server.dbPath(), "SELECT count(*) FROM jobs"), 0);
}

TEST(Validation, ListingArgumentsAreChecked) {
    TestServer server;
    Client c(server.port());
    v1::ListJobsRequest req;
    req.set_page_size(5000);
    v1::ListJobsResponse resp;
    auto ctx = c.context();
    const auto s = c.stub().ListJobs(ctx.get(), req, &resp);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(s.error_message().find("page_size = 5000"), std::string::npos);
    req.set_page_size(0);
    req.set_label("no-equals-sign");
    auto ctx2 = c.context();
    EXPECT_EQ(c.stub().ListJobs(ctx2.get(), req, &resp).error_code(),
              grpc::StatusCode::INVALID_ARGUMENT);
}

TEST(Validation, AFullQueueIsResourceExhausted) {
    ServerConfig config;
    config.limits.maxQueuedJobs = 2;
    config.slots = 1;
    TestServer server(config);
    Client c(server.port());
    // Two distinct specimens in one sweep need three queue places.
    const auto spec = parseSpec(R"({"sweep": {"base": {"specimen": {"box_m": [0.02, 0.02]}},
        "axes": [{"field": "specimen.seed", "values": [1, 2]}]}})");
    v1::SubmitJobResponse resp;
    const auto s = c.submit(spec, &resp);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
    EXPECT_NE(s.error_message().find("--max-queued-jobs"), std::string::npos) << s.error_message();
    EXPECT_EQ(queryInt(server.dbPath(), "SELECT count(*) FROM jobs"), 0);
}

TEST(Validation, WithATokenEveryCallNeedsIt) {
    TempDir tokenDir;
    const std::string tokenFile = tokenDir.file("token");
    std::ofstream(tokenFile) << "s3cret-token\n";
    ServerConfig config;
    config.tokenFile = tokenFile;
    TestServer server(config);
    const auto spec = specimenSpec(R"({"box_m": [0.02, 0.02], "max_steps": 10})");
    for (const std::string token : {"", "wrong"}) {
        Client c(server.port(), token);
        v1::SubmitJobResponse resp;
        EXPECT_EQ(c.submit(spec, &resp).error_code(), grpc::StatusCode::UNAUTHENTICATED);
        v1::ListJobsResponse list;
        auto ctx = c.context();
        EXPECT_EQ(c.stub().ListJobs(ctx.get(), {}, &list).error_code(),
                  grpc::StatusCode::UNAUTHENTICATED);
        grpc::Status watch;
        c.watch("j-1", &watch);
        EXPECT_EQ(watch.error_code(), grpc::StatusCode::UNAUTHENTICATED);
    }
    Client good(server.port(), "s3cret-token");
    v1::SubmitJobResponse resp;
    EXPECT_TRUE(good.submit(spec, &resp).ok());
    EXPECT_TRUE(isFinalState(good.waitFinal(resp.job().id())));
}

}  // namespace
}  // namespace rhizo::server::testing
