// A shear of an embedded growth takes its box (the default split height and the range of the
// split height) from the specimen that growth grows in — whether that specimen is embedded and
// new, named by id, reused from the store, or one child's of a sweep whose other children have
// other boxes. Only the submission is checked; the jobs it starts are cancelled.
#include <gtest/gtest.h>

#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

/// A shear of an embedded growth of one 3 mm root in `specimen` (a SpecimenInput as JSON).
v1::JobSpec shearOfGrowthIn(const std::string& specimenInput, const std::string& split = "") {
    return parseSpec(R"({"shear": {"growth": {"specimen": )" + specimenInput +
                     R"(, "roots": [{"diameter_m": 0.003, "total_length_m": 0.006}]})" +
                     (split.empty() ? "" : R"(, "split_height_m": )" + split) +
                     R"(, "normal_stress_pa": 5e3, "max_displacement_m": 0.002}})");
}

/// The box height [m] of the specimen a stored shear of a growth descends from.
double specimenHeightOf(const Client& c, const v1::Job& shear) {
    for (const auto& in : shear.input_ids()) {
        const v1::Job up = c.get(in);
        if (up.kind() != v1::JOB_KIND_GROWTH) continue;
        const v1::Job specimen = c.get(up.input_ids(0));
        return specimen.spec().specimen().box_m(1);
    }
    ADD_FAILURE() << shear.id() << " has no growth input";
    return 0.0;
}

void cancelAll(const Client& c) {
    for (const auto& job : c.list({})) (void)c.cancel(job.id());
}

TEST(ShearSource, AGrowthInASpecimenNamedByIdTakesThatSpecimensBox) {
    TestServer server;
    Client c(server.port());
    const std::string specimen = c.submitOk(specimenSpec(kFastSpecimen));  // box 0.02 × 0.02 m
    ASSERT_FALSE(specimen.empty());
    v1::SubmitJobResponse resp;
    const auto named = shearOfGrowthIn(R"({"job_id": ")" + specimen + R"("})");
    const grpc::Status s = c.submit(named, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_DOUBLE_EQ(resp.job().spec().shear().split_height_m(), 0.01);  // mid-height
    EXPECT_DOUBLE_EQ(specimenHeightOf(c, resp.job()), 0.02);
    // An explicit split height is checked against the same box.
    const grpc::Status inside =
        c.submit(shearOfGrowthIn(R"({"job_id": ")" + specimen + R"("})", "0.015"), &resp);
    EXPECT_TRUE(inside.ok()) << inside.error_message();
    const grpc::Status outside =
        c.submit(shearOfGrowthIn(R"({"job_id": ")" + specimen + R"("})", "0.025"), &resp);
    EXPECT_EQ(outside.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(outside.error_message().find("shear.split_height_m = 0.025 m: must be in (0, 0.02)"),
              std::string::npos)
        << outside.error_message();
    cancelAll(c);
}

TEST(ShearSource, AGrowthInAnEmbeddedSpecimenReusedFromTheStoreTakesThatSpecimensBox) {
    TestServer server;
    Client c(server.port());
    const std::string specimen = c.submitOk(specimenSpec(kFastSpecimen));
    ASSERT_FALSE(specimen.empty());
    v1::SubmitJobResponse resp;
    const grpc::Status s =
        c.submit(shearOfGrowthIn(std::string(R"({"spec": )") + kFastSpecimen + "}"), &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_DOUBLE_EQ(resp.job().spec().shear().split_height_m(), 0.01);
    // The growth grows in the stored specimen (reused, not planned again).
    for (const auto& in : resp.job().input_ids()) {
        const v1::Job up = c.get(in);
        if (up.kind() == v1::JOB_KIND_GROWTH) {
            EXPECT_EQ(up.input_ids(0), specimen);
        }
    }
    cancelAll(c);
}

TEST(ShearSource, EachChildOfASweepTakesItsOwnSpecimensBox) {
    TestServer server;
    Client c(server.port());
    // The second child's specimen is stored before the sweep: it is reused, not planned.
    const std::string stored = c.submitOk(specimenSpec(kFastSpecimen));  // height 0.02 m
    ASSERT_FALSE(stored.empty());
    v1::JobSpec spec;
    auto* sweep = spec.mutable_sweep();
    *sweep->mutable_base() = shearOfGrowthIn(std::string(R"({"spec": )") + kFastSpecimen + "}");
    auto* axis = sweep->add_axes();
    axis->set_field("shear.growth.specimen.spec.box_m[1]");
    axis->add_values(0.025);  // a new specimen, planned in this batch
    axis->add_values(0.02);   // the stored one
    v1::SubmitJobResponse resp;
    const grpc::Status s = c.submit(spec, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    v1::ListJobsRequest req;
    req.set_parent_id(resp.job().id());
    const auto children = c.list(req);
    ASSERT_EQ(children.size(), 2u);
    for (const auto& child : children) {
        ASSERT_EQ(child.kind(), v1::JOB_KIND_SHEAR);
        const double height = specimenHeightOf(c, child);
        EXPECT_DOUBLE_EQ(child.spec().shear().split_height_m(), 0.5 * height) << child.id();
    }
    cancelAll(c);
}

}  // namespace
}  // namespace rhizo::server::testing
