// Warnings are first-class (issue 19): a doubtful result carries its warnings (code, reason,
// value, limit) in its own table, with the job (GetJob), with its result (GetResult), in the
// watch stream and in the CLI's output; `error` stays for failures. Tiny scenes through a real
// rhizod on 127.0.0.1:0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

TestServer& warningsServer() {
    static const auto server = labServer();
    return *server;
}

/// stdout and stderr of a shell command, and its exit status.
std::pair<int, std::string> run(const std::string& command) {
    std::string out;
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return {-1, ""};
    char buf[512];
    while (fgets(buf, sizeof buf, pipe)) out += buf;
    const int status = pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string cli() {
    return std::string(RHIZO_CLI_PATH) +
           " --server 127.0.0.1:" + std::to_string(warningsServer().port());
}

double metric(const v1::JobResult& r, const std::string& name) {
    for (const auto& m : r.metrics()) {
        if (m.name() == name) return m.value();
    }
    ADD_FAILURE() << "no metric " << name;
    return 0.0;
}

long long warningRows(const std::string& id, const std::string& code) {
    return queryInt(
        warningsServer().dbPath(),
        ("SELECT count(*) FROM job_warnings WHERE job_id = ? AND code = '" + code + "'").c_str(),
        numericId(id));
}

TEST(Warnings, AFastPullSucceedsWithTheNotQuasiStaticWarningAndNoError) {
    Client c(warningsServer().port());
    const std::string id = c.submitOk(fastPulloutSpec());
    const auto events = c.watch(id);
    ASSERT_FALSE(events.empty());
    ASSERT_TRUE(events.back().has_job());
    const v1::Job& last = events.back().job();
    ASSERT_EQ(last.state(), v1::JOB_STATE_SUCCEEDED) << last.error();
    EXPECT_EQ(last.error(), "") << "a warning is not an error";
    // Streamed when raised: a warning event before the final state, which lists it again.
    int streamed = 0;
    for (const auto& e : events) streamed += e.has_warning() ? 1 : 0;
    EXPECT_EQ(streamed, 1);
    ASSERT_EQ(last.warnings_size(), 1);
    const v1::JobResult r = c.result(id);
    const v1::Job job = c.get(id);
    for (const auto* w : {&last.warnings(0), &job.warnings(0), &r.warnings(0)}) {
        EXPECT_EQ(w->code(), "not_quasi_static");
        EXPECT_EQ(w->limit(), 1e-3);  // the core's quasi-static limit (physics.md)
        EXPECT_EQ(w->value(), metric(r, "inertial_number"));
        EXPECT_GT(w->value(), w->limit());
        EXPECT_EQ(w->unit(), "1");
        EXPECT_NE(w->message().find("inertial number"), std::string::npos) << w->message();
    }
    EXPECT_EQ(r.error(), "");
    EXPECT_EQ(metric(r, "quasi_static"), 0.0);
    EXPECT_EQ(warningRows(id, "not_quasi_static"), 1);
    // The CLI: "SUCCEEDED, 1 warning" and the warning, from result and from a watch of the
    // finished job.
    for (const std::string command : {" result ", " watch -o text "}) {
        const auto shown = run(cli() + command + id);
        EXPECT_EQ(shown.first, 0) << shown.second;
        EXPECT_NE(shown.second.find(id + " SUCCEEDED, 1 warning"), std::string::npos)
            << shown.second;
        EXPECT_NE(shown.second.find("warning not_quasi_static: "), std::string::npos)
            << shown.second;
    }
    // Its growth (6 mm, whole segments of 1.8 mm) is not short; at 0.1 m/s it is quick, and says
    // so (AFastGrowthSucceedsWithTheNotQuasiStaticWarning).
    const v1::Job growth = c.get(job.input_ids(0));
    ASSERT_EQ(growth.warnings_size(), 1);
    EXPECT_EQ(growth.warnings(0).code(), "not_quasi_static");
}

TEST(Warnings, AFastGrowthSucceedsWithTheNotQuasiStaticWarning) {
    // The tests' growth: a 3 mm root at 0.1 m/s in 1.5–2.5 mm grains at a few kPa, I ≈ 0.05.
    Client c(warningsServer().port());
    const std::string id = c.submitOk(growthSpec());
    ASSERT_EQ(c.waitFinal(id, 240.0), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    const v1::Job job = c.get(id);
    EXPECT_EQ(job.error(), "");
    ASSERT_EQ(job.warnings_size(), 1) << job.DebugString();
    const v1::JobResult r = c.result(id);
    ASSERT_EQ(r.warnings_size(), 1);
    for (const auto* w : {&job.warnings(0), &r.warnings(0)}) {
        EXPECT_EQ(w->code(), "not_quasi_static");
        EXPECT_EQ(w->reason(), "");
        // The limit: where μ(I) adds 5 % to the static friction (run_warnings.hpp).
        EXPECT_EQ(w->limit(), 0.02);
        EXPECT_GT(w->value(), w->limit());
        EXPECT_LT(w->value(), 1.0) << "a dense, confined soil";
        EXPECT_EQ(w->unit(), "1");
        EXPECT_NE(w->message().find("inertial number"), std::string::npos) << w->message();
        EXPECT_NE(w->message().find("elongation_rate_m_per_s = 0.1"), std::string::npos)
            << w->message();
    }
    EXPECT_EQ(warningRows(id, "not_quasi_static"), 1);
    const auto shown = run(cli() + " result " + id);
    EXPECT_EQ(shown.first, 0) << shown.second;
    EXPECT_NE(shown.second.find(id + " SUCCEEDED, 1 warning"), std::string::npos) << shown.second;
    EXPECT_NE(shown.second.find("warning not_quasi_static: "), std::string::npos) << shown.second;
    std::printf("growth at 0.1 m/s: inertial number %.4g\n", job.warnings(0).value());
}

TEST(Warnings, TheReadmesGrowthAndPulloutRunWithoutWarnings) {
    Client c(warningsServer().port());
    // README.md, "Service": the small growth spec, and the pullout of it.
    const std::string id = c.submitOk(parseSpec(
        R"({"pullout": {"growth": {"spec": {"specimen": {"spec": {"box_m": [0.025, 0.025], )"
        R"("porosity": 0.22, "seed": 3}}, "roots": [{"diameter_m": 0.003, )"
        R"("total_length_m": 0.006}]}}, "pull_velocity_m_per_s": 0.001, )"
        R"("max_displacement_m": 0.001}})"));
    ASSERT_EQ(c.waitFinal(id, 240.0), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    const v1::Job pull = c.get(id);
    const v1::Job growth = c.get(pull.input_ids(0));
    for (const v1::Job& j : {pull, growth, c.get(growth.input_ids(0))}) {
        EXPECT_EQ(j.state(), v1::JOB_STATE_SUCCEEDED);
        EXPECT_EQ(j.error(), "") << j.id();
        EXPECT_EQ(j.warnings_size(), 0) << j.id() << ": " << j.DebugString();
    }
    EXPECT_EQ(metric(c.result(id), "quasi_static"), 1.0);
}

TEST(Warnings, AGrowthOutOfStepsFailsAndSaysHowShortItsRootIs) {
    Client c(warningsServer().port());
    v1::JobSpec spec = growthSpec();
    spec.mutable_growth()->set_max_steps(3000);
    const std::string id = c.submitOk(spec);
    ASSERT_EQ(c.waitFinal(id), v1::JOB_STATE_FAILED);
    const v1::Job job = c.get(id);
    EXPECT_NE(job.error().find("growth.max_steps = 3000"), std::string::npos) << job.error();
    // root_short, and not_quasi_static (0.1 m/s) after it.
    ASSERT_EQ(job.warnings_size(), 2);
    EXPECT_EQ(job.warnings(1).code(), "not_quasi_static");
    const v1::Warning& w = job.warnings(0);
    EXPECT_EQ(w.code(), "root_short");
    EXPECT_EQ(w.reason(), "step_budget");
    EXPECT_EQ(w.unit(), "m");
    EXPECT_GE(w.value(), 0.0);
    EXPECT_LT(w.value(), w.limit());
    // The limit: total_length_m less half a segment (0.6 d by default).
    EXPECT_NEAR(w.limit(), 0.006 - 0.5 * 0.6 * 0.003, 1e-12);
    EXPECT_NE(w.message().find("max_steps"), std::string::npos) << w.message();
    const v1::JobResult r = c.result(id);
    ASSERT_EQ(r.warnings_size(), 2);
    EXPECT_EQ(r.warnings(0).reason(), "step_budget");
    EXPECT_EQ(warningRows(id, "root_short"), 1);
    EXPECT_EQ(queryInt(warningsServer().dbPath(),
                       "SELECT count(*) FROM job_warnings WHERE job_id = ? AND "
                       "reason = 'step_budget' AND value < limit_value",
                       numericId(id)),
              1);
    const auto shown = run(cli() + " result " + id);
    EXPECT_NE(shown.second.find(id + " FAILED, 2 warnings: "), std::string::npos) << shown.second;
    EXPECT_NE(shown.second.find("warning root_short/step_budget: "), std::string::npos)
        << shown.second;
}

TEST(Warnings, ARootThatCannotFitItsBoxIsRefusedBeforeItRuns) {
    // The fast specimen is 20 mm high; an unseeded root starts 0.6-2 diameters below its top
    // (core/scenes/growth/root_seed.hpp), so a 30 mm root cannot fit from any seed the core may
    // pick: refused at submission with the bound, not grown into a `root_short`/`box` warning.
    Client c(warningsServer().port());
    v1::SubmitJobResponse response;
    const grpc::Status submitted = c.submit(growthSpec(0.003, 0.03, kFastSpecimen), &response);
    ASSERT_FALSE(submitted.ok());
    EXPECT_EQ(submitted.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(submitted.error_message().find(
                  "growth.roots[0].total_length_m = 0.03 m: a straight root along direction "
                  "leaves the box after at most 0.0182 m"),
              std::string::npos)
        << submitted.error_message();
}

TEST(Warnings, AShearOfABoxNarrowerThanTenGrainsSaysSo) {
    // The fast specimen: 20 mm of grains up to 2.5 mm, 8 largest grains wide (ASTM D3080 asks
    // for 10) and 8 high (6). The dead-load platen still holds its normal stress there.
    Client c(warningsServer().port());
    const v1::JobSpec spec =
        parseSpec(std::string(R"({"shear": {"specimen": )") + kFastSpecimen +
                  R"(, "normal_stress_pa": 5e3, "max_displacement_m": 0.001}})");
    const std::string id = c.submitOk(spec);
    ASSERT_EQ(c.waitFinal(id, 240.0), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    const v1::JobResult r = c.result(id);
    const double wide = metric(r, "box_width_m") / metric(r, "largest_grain_m");
    EXPECT_LT(wide, 10.0);
    EXPECT_GT(wide, 7.0);
    std::map<std::string, v1::Warning> byCode;
    for (const auto& w : r.warnings()) byCode[w.code()] = w;
    ASSERT_EQ(byCode.count("shear_box_small"), 1u);
    EXPECT_EQ(byCode.at("shear_box_small").reason(), "width");
    EXPECT_EQ(byCode.at("shear_box_small").value(), wide);
    EXPECT_EQ(byCode.at("shear_box_small").limit(), 10.0);
    EXPECT_EQ(warningRows(id, "shear_box_small"), 1);
    EXPECT_LT(metric(r, "normal_stress_error"), 0.05);
    EXPECT_EQ(byCode.count("servo_off_target"), 0u);
}

TEST(Warnings, ARootedShearWhosePlaneNoRootCrossesSaysSo) {
    Client c(warningsServer().port());
    const std::string growth = c.submitOk(growthSpec());  // the root hangs 15–20 mm up the box
    v1::JobSpec spec;
    auto* s = spec.mutable_shear();
    s->set_growth_job_id(growth);
    s->set_split_height_m(0.005);  // below the root's tip
    s->set_normal_stress_pa(5e3);
    s->set_max_displacement_m(0.002);
    const std::string id = c.submitOk(spec);
    ASSERT_EQ(c.waitFinal(id, 240.0), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    const v1::JobResult r = c.result(id);
    EXPECT_EQ(metric(r, "crossing_bonds"), 0.0);
    std::map<std::string, v1::Warning> byCode;
    for (const auto& w : r.warnings()) byCode[w.code()] = w;
    ASSERT_EQ(byCode.count("plane_not_crossed"), 1u);
    EXPECT_EQ(byCode.at("plane_not_crossed").value(), 0.0);
    EXPECT_EQ(warningRows(id, "plane_not_crossed"), 1);
    // The other two shear warnings follow their metrics and stated limits (5 %, 5 %).
    const double gain = metric(r, "reinforcement_pa");
    const double floor = 0.05 * metric(r, "control_peak_shear_pa");
    EXPECT_EQ(byCode.count("within_chaos_floor"), std::abs(gain) < floor ? 1u : 0u);
    if (byCode.count("within_chaos_floor")) {
        EXPECT_EQ(byCode.at("within_chaos_floor").value(), std::abs(gain));
        EXPECT_EQ(byCode.at("within_chaos_floor").limit(), floor);
    }
    const double servo = metric(r, "normal_stress_error");
    EXPECT_EQ(byCode.count("servo_off_target"), servo > 0.05 ? 1u : 0u) << servo;
    // The box against ASTM D3080's 10 largest grains wide and 6 high (the soil specimen is
    // 25 mm of grains up to 2.5 mm: at the limit of the width).
    const double wide = metric(r, "box_width_m") / metric(r, "largest_grain_m");
    const double high = metric(r, "box_height_m") / metric(r, "largest_grain_m");
    EXPECT_GE(high, 6.0);
    EXPECT_EQ(byCode.count("shear_box_small"), wide < 10.0 ? 1u : 0u) << wide;
    if (byCode.count("shear_box_small")) {
        EXPECT_EQ(byCode.at("shear_box_small").reason(), "width");
        EXPECT_EQ(byCode.at("shear_box_small").value(), wide);
        EXPECT_EQ(byCode.at("shear_box_small").limit(), 10.0);
    }
    std::printf("shear box: %.2f largest grains wide, %.2f high\n", wide, high);
    // The shelves along the plane keep every grain in the box: none escaped, so no warning.
    EXPECT_EQ(metric(r, "escaped_bodies"), 0.0);
    EXPECT_EQ(byCode.count("grains_escaped"), 0u);
    EXPECT_EQ(r.warnings_size(), static_cast<int>(byCode.size()));
    std::printf("shear below the root: reinforcement %.1f Pa (floor %.1f Pa), servo error %.3g\n",
                gain, floor, servo);
}

}  // namespace
}  // namespace rhizo::server::testing
