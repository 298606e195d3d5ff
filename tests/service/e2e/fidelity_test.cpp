// Fidelity presets (issue 17 §1): a pullout spec with each preset validates and runs a small
// scene, the stored job names its preset and holds the preset's knob values (explicit knobs
// override them), the result reports the knobs the pull ran with, and a knob out of range is
// refused naming its field. Tiny scenes through a real rhizod on 127.0.0.1:0.
#include <gtest/gtest.h>

#include <string>

#include "server/convert/fidelity_convert.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

TestServer& shared() {
    static const auto server = labServer();
    return *server;
}

double metric(const v1::JobResult& r, const std::string& name) {
    for (const auto& m : r.metrics()) {
        if (m.name() == name) return m.value();
    }
    ADD_FAILURE() << "no metric " << name;
    return 0.0;
}

v1::JobSpec pulloutWith(v1::Fidelity preset) {
    v1::JobSpec spec = fastPulloutSpec();
    spec.mutable_pullout()->set_fidelity(preset);
    return spec;
}

TEST(Fidelity, EachPresetRunsAndTheStoredJobNamesItsPresetAndKnobs) {
    Client c(shared().port());
    for (auto preset : {v1::FIDELITY_REFERENCE, v1::FIDELITY_BALANCED, v1::FIDELITY_DRAFT}) {
        SCOPED_TRACE(fidelityName(preset));
        const std::string id = c.submitOk(pulloutWith(preset));
        ASSERT_EQ(c.waitFinal(id), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
        const v1::Job job = c.get(id);
        const v1::PulloutSpec& stored = job.spec().pullout();
        EXPECT_EQ(stored.fidelity(), preset);
        const StageFidelity want = presetKnobs(preset);
        EXPECT_EQ(stored.fidelity_knobs().mass_scale(), want.massScale);
        EXPECT_EQ(stored.fidelity_knobs().stiffness_scale(), want.stiffnessScale);
        EXPECT_EQ(stored.fidelity_knobs().time_step_fraction(), want.timeStepFraction);
        EXPECT_EQ(stored.fidelity_knobs().dormant_margin_m(), want.dormantMargin);
        EXPECT_EQ(stored.fidelity_knobs().skin_m(), want.skin);
        const v1::JobResult r = c.result(id);
        EXPECT_EQ(metric(r, "fidelity_mass_scale"), want.massScale);
        EXPECT_EQ(metric(r, "fidelity_stiffness_scale"), want.stiffnessScale);
        EXPECT_GT(metric(r, "peak_force"), 0.0);
    }
}

TEST(Fidelity, AnUnsetPresetIsTheReferenceAndExplicitKnobsOverrideThePreset) {
    Client c(shared().port());
    v1::JobSpec spec = pulloutWith(v1::FIDELITY_BALANCED);
    spec.mutable_pullout()->mutable_fidelity_knobs()->set_mass_scale(2.0);
    spec.mutable_pullout()->mutable_fidelity_knobs()->set_dormant_margin_m(0.008);
    const std::string id = c.submitOk(spec);
    ASSERT_EQ(c.waitFinal(id), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    const v1::FidelityKnobs& k = c.get(id).spec().pullout().fidelity_knobs();
    EXPECT_EQ(k.mass_scale(), 2.0);                                                     // explicit
    EXPECT_EQ(k.stiffness_scale(), presetKnobs(v1::FIDELITY_BALANCED).stiffnessScale);  // preset
    const v1::JobResult r = c.result(id);
    EXPECT_EQ(metric(r, "fidelity_mass_scale"), 2.0);
    // An 8 mm margin around the root (6 mm long, hanging from the top of a 25 mm box) leaves
    // the soil below its tip dormant.
    EXPECT_LT(metric(r, "active_bodies"), metric(r, "bodies_total"));

    const std::string plain = c.submitOk(fastPulloutSpec());
    EXPECT_EQ(c.get(plain).spec().pullout().fidelity(), v1::FIDELITY_REFERENCE);
    EXPECT_EQ(c.get(plain).spec().pullout().fidelity_knobs().mass_scale(), 1.0);
}

TEST(Fidelity, AKnobOutOfRangeIsRefusedNamingItsField) {
    Client c(shared().port());
    v1::JobSpec spec = fastPulloutSpec();
    spec.mutable_pullout()->mutable_fidelity_knobs()->set_mass_scale(0.5);
    v1::SubmitJobResponse out;
    const grpc::Status s = c.submit(spec, &out);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(s.error_message().find("pullout.fidelity_knobs.mass_scale = 0.5"), std::string::npos)
        << s.error_message();
    v1::JobSpec growth = growthSpec();
    growth.mutable_growth()->mutable_fidelity_knobs()->set_stiffness_scale(2.0);
    const grpc::Status g = c.submit(growth, &out);
    EXPECT_EQ(g.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(g.error_message().find("growth.fidelity_knobs.stiffness_scale"), std::string::npos)
        << g.error_message();
}

TEST(Fidelity, AGrowthAtDraftUndoesItsKnobsAndReportsThem) {
    Client c(shared().port());
    v1::JobSpec spec = growthSpec();
    spec.mutable_growth()->set_fidelity(v1::FIDELITY_DRAFT);
    const std::string id = c.submitOk(spec);
    ASSERT_EQ(c.waitFinal(id), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    EXPECT_EQ(c.get(id).spec().growth().fidelity(), v1::FIDELITY_DRAFT);
    const v1::JobResult r = c.result(id);
    EXPECT_EQ(metric(r, "fidelity_mass_scale"), presetKnobs(v1::FIDELITY_DRAFT).massScale);
    EXPECT_GT(metric(r, "root_length_m"), 0.0);
}

}  // namespace
}  // namespace rhizo::server::testing
