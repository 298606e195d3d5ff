// Submit → watch → result on tiny scenes through a real server on 127.0.0.1:0: specimen,
// growth in dependency order, sweeps, reuse, idempotency, failure propagation, cancellation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"
#include "server/rpc/proto_convert.hpp"
#include "tests/service/e2e/in_process.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

/// Headline pullout metrics (their units are in the unit column: N/m in 2D).
constexpr const char* kPeakForce = "peak_force";
constexpr const char* kPulloutEnergy = "pullout_energy";

/// One server for this file's tests (jobs reuse each other's specimens by content).
TestServer& shared() {
    static const auto server = labServer();
    return *server;
}

void expectWellFormedStream(const std::vector<v1::JobEvent>& events, v1::JobState final) {
    ASSERT_FALSE(events.empty());
    ASSERT_TRUE(events.front().has_job());  // the current state first
    ASSERT_TRUE(events.back().has_job());
    EXPECT_EQ(events.back().job().state(), final) << events.back().job().error();
    int last = 0;
    for (std::size_t k = 0; k < events.size(); ++k) {
        if (!events[k].has_job()) {
            EXPECT_GE(events[k].progress().fraction(), 0.0);
            EXPECT_LE(events[k].progress().fraction(), 1.0);
            continue;
        }
        const int state = events[k].job().state();
        EXPECT_GE(state, last) << "states go forward";  // QUEUED < RUNNING < final
        last = state;
    }
}

TEST(Service, SpecimenSubmitWatchResult) {
    Client c(shared().port());
    const std::string id = c.submitOk(specimenSpec(kFastSpecimen));
    grpc::Status status;
    const auto events = c.watch(id, &status);
    EXPECT_TRUE(status.ok()) << status.error_message();
    expectWellFormedStream(events, v1::JOB_STATE_SUCCEEDED);
    const auto r = c.result(id);
    std::map<std::string, double> m;
    for (const auto& x : r.metrics()) m[x.name()] = x.value();
    EXPECT_NEAR(m.at("porosity"), 0.25, 0.01);
    EXPECT_GT(m.at("particles"), 50);
    EXPECT_GT(m.at("steps"), 0);
    const auto job = c.get(id);
    EXPECT_EQ(job.seed(), 3u);
    EXPECT_FALSE(job.model_version().empty());
    EXPECT_TRUE(job.spec().specimen().has_density_kg_per_m3());  // the resolved spec is stored
    // The lab database answers by itself.
    EXPECT_EQ(queryInt(shared().dbPath(),
                       "SELECT count(*) FROM metrics m JOIN jobs j ON j.id = m.job_id WHERE "
                       "j.id = ? AND j.state = 'succeeded' AND m.name = 'porosity'",
                       numericId(id)),
              1);
}

TEST(Service, GrowthRunsAfterItsEmbeddedSpecimenAndReturnsTheTrajectory) {
    Client c(shared().port());
    const std::string id = c.submitOk(growthSpec());
    const auto events = c.watch(id);
    expectWellFormedStream(events, v1::JOB_STATE_SUCCEEDED);
    bool sawLength = false;
    for (const auto& e : events)
        sawLength |= e.has_progress() && e.progress().values().count("root_length_m");
    EXPECT_TRUE(sawLength);
    const auto job = c.get(id);
    ASSERT_EQ(job.input_ids_size(), 1);
    const auto specimen = c.get(job.input_ids(0));
    EXPECT_EQ(specimen.kind(), v1::JOB_KIND_SPECIMEN);
    EXPECT_EQ(specimen.state(), v1::JOB_STATE_SUCCEEDED);
    EXPECT_LE(specimen.finished_at().seconds(), job.started_at().seconds());
    v1::GetTrajectoryRequest treq;
    treq.set_id(id);
    v1::GetTrajectoryResponse traj;
    auto ctx = c.context();
    ASSERT_TRUE(c.stub().GetTrajectory(ctx.get(), treq, &traj).ok());
    ASSERT_EQ(traj.roots_size(), 1);
    EXPECT_EQ(traj.roots(0).parent(), -1);
    EXPECT_GE(traj.roots(0).nodes_size(), 2);
    for (const auto& n : traj.roots(0).nodes()) EXPECT_GT(n.radius_m(), 0.0);
    EXPECT_GT(traj.roots(0).length_m(), 0.0);
    v1::GetSeriesRequest sreq;
    sreq.set_id(id);
    v1::GetSeriesResponse series;
    auto ctx2 = c.context();
    ASSERT_TRUE(c.stub().GetSeries(ctx2.get(), sreq, &series).ok());
    // By name: the soil's response against distance (soil_response_test.cpp), the tip's force.
    ASSERT_EQ(series.series_size(), 3);
    EXPECT_EQ(series.series(0).name(), "porosity_reduction_ratio");
    EXPECT_EQ(series.series(1).name(), "stress_increase_ratio");
    EXPECT_EQ(series.series(2).name(), "tip_axial_force");
    EXPECT_GT(series.series(2).points_size(), 0);
}

TEST(Service, IdenticalSpecsReuseTheJobWhetherNamedByIdOrEmbedded) {
    Client c(shared().port());
    const std::string first = c.submitOk(specimenSpec(kFastSpecimen));
    v1::SubmitJobResponse again;
    ASSERT_TRUE(c.submit(specimenSpec(kFastSpecimen), &again).ok());
    EXPECT_TRUE(again.reused());
    EXPECT_EQ(again.job().id(), first);
    // A different seed is a different specimen.
    v1::SubmitJobResponse other;
    ASSERT_TRUE(
        c.submit(specimenSpec(R"({"box_m": [0.02, 0.02], "porosity": 0.25, "seed": 4})"), &other)
            .ok());
    EXPECT_FALSE(other.reused());
    EXPECT_NE(other.job().id(), first);
    // A growth naming that specimen by id hashes like one embedding the same spec.
    const std::string byEmbedding = c.submitOk(growthSpec(0.003, 0.006, kFastSpecimen));
    v1::JobSpec byId = growthSpec(0.003, 0.006, kFastSpecimen);
    byId.mutable_growth()->mutable_specimen()->set_job_id(first);
    v1::SubmitJobResponse named;
    ASSERT_TRUE(c.submit(byId, &named).ok());
    EXPECT_TRUE(named.reused());
    EXPECT_EQ(named.job().id(), byEmbedding);
    EXPECT_EQ(c.get(byEmbedding).input_ids(0), first);
    c.cancel(other.job().id());
    c.cancel(byEmbedding);
}

TEST(Service, ResubmissionWithTheSameIdempotencyKeyReturnsTheSameJob) {
    Client c(shared().port());
    const v1::JobSpec spec = specimenSpec(R"({"box_m": [0.02, 0.02], "seed": 41})");
    v1::SubmitJobResponse a, b;
    ASSERT_TRUE(c.submit(spec, &a, "retry-key-1", {{"idem", "1"}}).ok());
    ASSERT_TRUE(c.submit(spec, &b, "retry-key-1", {{"idem", "1"}}).ok());
    EXPECT_TRUE(b.deduplicated());
    EXPECT_EQ(a.job().id(), b.job().id());
    v1::ListJobsRequest req;
    req.set_label("idem=1");
    EXPECT_EQ(c.list(req).size(), 1u);
    c.waitFinal(a.job().id());
}

TEST(Service, AFailedSpecimenFailsTheGrowthThatNeedsItNamingIt) {
    Client c(shared().port());
    const std::string growth = c.submitOk(growthSpec(0.003, 0.006, kFailingSpecimen));
    EXPECT_EQ(c.waitFinal(growth), v1::JOB_STATE_FAILED);
    const auto job = c.get(growth);
    const auto specimen = c.get(job.input_ids(0));
    EXPECT_EQ(specimen.state(), v1::JOB_STATE_FAILED);
    EXPECT_NE(specimen.error().find("porosity"), std::string::npos) << specimen.error();
    EXPECT_NE(job.error().find("input " + specimen.id() + " failed"), std::string::npos)
        << job.error();
    EXPECT_EQ(job.attempts(), 0);  // it never ran
}

TEST(Service, SpecimenGrowthPulloutGraphRunsInDependencyOrder) {
    Client c(shared().port());
    const std::string id = c.submitOk(fastPulloutSpec(0.003));
    expectWellFormedStream(c.watch(id), v1::JOB_STATE_SUCCEEDED);
    const auto pull = c.get(id);
    const auto growth = c.get(pull.input_ids(0));
    const auto specimen = c.get(growth.input_ids(0));
    EXPECT_EQ(growth.kind(), v1::JOB_KIND_GROWTH);
    EXPECT_EQ(specimen.kind(), v1::JOB_KIND_SPECIMEN);
    EXPECT_LE(fromTimestamp(specimen.finished_at()), fromTimestamp(growth.started_at()));
    EXPECT_LE(fromTimestamp(growth.finished_at()), fromTimestamp(pull.started_at()));
    const auto r = c.result(id);
    EXPECT_FALSE(r.failure_mode().empty());
    const auto m = metricsOf(c, id);
    EXPECT_GT(m.at(kPeakForce), 0.0);
    // The same graph in process from the stored specs, straight through the core: bit for bit.
    const v1::SpecimenSpec& stored = specimen.spec().specimen();
    const auto soil = specimenInProcess<2>(stored);
    const Grown<2> grown = growInProcess<2>(growth.spec().growth(), stored, soil);
    const auto g = metricsOf(c, growth.id());
    EXPECT_EQ(g.at("root_length_m"), grown.length);
    EXPECT_EQ(g.at("steps"), static_cast<double>(grown.steps));
    const auto direct = pullInProcess<2>(pull.spec().pullout(), grown);
    ASSERT_TRUE(direct.has_value());
    EXPECT_EQ(m.at(kPeakForce), direct->peakForce);
    EXPECT_EQ(m.at("displacement_at_peak_m"), direct->displacementAtPeak);
    EXPECT_EQ(m.at(kPulloutEnergy), direct->energy);
    // The strength under its two readings (pullout.hpp): per width, per circular section.
    const double d = m.at("root_diameter_m");
    EXPECT_DOUBLE_EQ(m.at("pullout_strength_width_pa"), direct->peakForce / d);
    EXPECT_DOUBLE_EQ(m.at("pullout_strength_section_pa"),
                     direct->peakForce / (0.25 * M_PI * d * d));
    EXPECT_EQ(m.at("pullout_strength_pa"), m.at("pullout_strength_width_pa"));
    EXPECT_EQ(m.at("broken_bonds"), static_cast<double>(direct->brokenBonds));
    EXPECT_EQ(m.at("steps"), static_cast<double>(direct->steps));
    // The stress on the root's shaft at the start and at the peak (end bearing left out).
    EXPECT_EQ(m.at("root_shaft_normal_stress_pa"), direct->estimates.rootShaftNormalStress);
    EXPECT_EQ(m.at("root_shaft_normal_stress_at_peak_pa"), direct->rootShaftNormalStressAtPeak);
    EXPECT_GT(m.at("root_shaft_normal_stress_pa"), 0.0);
    EXPECT_EQ(r.failure_mode(), failureModeName(direct->mode));
    v1::GetSeriesRequest sreq;
    sreq.set_id(id);
    sreq.set_name("force_displacement");
    v1::GetSeriesResponse series;
    auto ctx = c.context();
    ASSERT_TRUE(c.stub().GetSeries(ctx.get(), sreq, &series).ok());
    ASSERT_EQ(series.series_size(), 1);
    EXPECT_GT(series.series(0).points_size(), 3);
}

TEST(Service, DirectShearOfASpecimenGivesAStrength) {
    Client c(shared().port());
    v1::JobSpec spec;
    auto* s = spec.mutable_shear();
    *s->mutable_specimen() = specimenSpec(kSoilSpecimen).specimen();
    s->set_normal_stress_pa(5e3);
    s->set_max_displacement_m(0.002);
    const std::string id = c.submitOk(spec);
    EXPECT_EQ(c.waitFinal(id), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    const v1::Job job = c.get(id);
    EXPECT_DOUBLE_EQ(job.spec().shear().split_height_m(), 0.0125);  // default: mid-height
    const auto m = metricsOf(c, id);
    EXPECT_GT(m.at("peak_shear_pa"), 0.0);
    // The same shear in process from the stored specs, straight through the core: bit for bit.
    const v1::Job specimen = c.get(job.input_ids(0));
    const v1::SpecimenSpec& stored = specimen.spec().specimen();
    const auto direct = shearInProcess<2>(job.spec().shear(), stored, specimenInProcess<2>(stored));
    ASSERT_TRUE(direct.has_value());
    EXPECT_EQ(m.at("peak_shear_pa"), direct->peakShear);
    EXPECT_EQ(m.at("displacement_at_peak_m"), direct->displacementAtPeak);
    EXPECT_EQ(m.at("residual_shear_pa"), direct->residualShear);
    EXPECT_EQ(m.at("friction_angle_rad"), direct->frictionAngle);
    EXPECT_EQ(m.at("normal_stress_error"), direct->normalStressError);
    EXPECT_EQ(m.at("steps"), static_cast<double>(direct->steps));
}

TEST(Service, ARootedShearReportsItsReinforcementOverTheUnrootedControl) {
    Client c(shared().port());
    const std::string growth = c.submitOk(growthSpec());  // reused from the growth tests
    ASSERT_EQ(c.waitFinal(growth), v1::JOB_STATE_SUCCEEDED) << c.get(growth).error();
    // The shear plane through the middle of the grown root, so that the root crosses it.
    v1::GetTrajectoryRequest treq;
    treq.set_id(growth);
    v1::GetTrajectoryResponse traj;
    auto tctx = c.context();
    ASSERT_TRUE(c.stub().GetTrajectory(tctx.get(), treq, &traj).ok());
    ASSERT_GE(traj.roots_size(), 1);
    double lo = 1e9, hi = -1e9;
    for (const auto& n : traj.roots(0).nodes()) {
        lo = std::min(lo, n.y_m());
        hi = std::max(hi, n.y_m());
    }
    ASSERT_LT(lo, hi);
    v1::JobSpec spec;
    auto* s = spec.mutable_shear();
    s->set_growth_job_id(growth);
    s->set_split_height_m(0.5 * (lo + hi));
    s->set_normal_stress_pa(5e3);
    s->set_max_displacement_m(0.002);
    const std::string id = c.submitOk(spec);
    EXPECT_EQ(c.waitFinal(id), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    // Its inputs: the growth and the control, the same shear of the growth's specimen.
    const auto job = c.get(id);
    ASSERT_EQ(job.input_ids_size(), 2);
    std::string control;
    for (const auto& in : job.input_ids()) {
        if (in != growth) control = in;
    }
    ASSERT_FALSE(control.empty());
    const auto controlJob = c.get(control);
    EXPECT_EQ(controlJob.kind(), v1::JOB_KIND_SHEAR);
    EXPECT_EQ(controlJob.state(), v1::JOB_STATE_SUCCEEDED);
    ASSERT_EQ(controlJob.input_ids_size(), 1);
    EXPECT_EQ(controlJob.input_ids(0), c.get(growth).input_ids(0));  // the growth's specimen
    EXPECT_EQ(controlJob.spec().shear().split_height_m(), job.spec().shear().split_height_m());
    EXPECT_EQ(controlJob.spec().shear().normal_stress_pa(), 5e3);
    std::map<std::string, double> rooted, unrooted;
    const v1::JobResult rootedResult = c.result(id), controlResult = c.result(control);
    for (const auto& x : rootedResult.metrics()) rooted[x.name()] = x.value();
    for (const auto& x : controlResult.metrics()) unrooted[x.name()] = x.value();
    ASSERT_TRUE(rooted.count("reinforcement_pa"));
    EXPECT_EQ(rooted.at("control_peak_shear_pa"), unrooted.at("peak_shear_pa"));
    EXPECT_EQ(rooted.at("reinforcement_pa"),
              rooted.at("peak_shear_pa") - unrooted.at("peak_shear_pa"));
    EXPECT_GE(rooted.at("crossing_bonds"), 1.0) << "the plane cuts the root";
    EXPECT_GT(rooted.at("wu_waldron_pa"), 0.0);
    EXPECT_EQ(unrooted.count("reinforcement_pa"), 0u);  // the control is unrooted
    EXPECT_EQ(unrooted.at("crossing_bonds"), 0.0);
    std::printf("rooted peak %.1f Pa, control %.1f Pa, reinforcement %.1f Pa, Wu-Waldron %.1f Pa\n",
                rooted.at("peak_shear_pa"), unrooted.at("peak_shear_pa"),
                rooted.at("reinforcement_pa"), rooted.at("wu_waldron_pa"));
    // The root's series: what it carries across the plane, its rise and its slip; and the
    // forces at the peak as metrics, each the series' point at the peak's displacement, the
    // shear forces also over the nominal area (root_carried_pa, bond_carried_pa).
    const double atPeak = rooted.at("displacement_at_peak_m");
    for (const char* name : {"root_shear_force", "root_normal_force", "bond_shear_force",
                             "bond_normal_force", "root_rise", "root_slip"}) {
        v1::GetSeriesRequest sreq;
        sreq.set_id(id);
        sreq.set_name(name);
        v1::GetSeriesResponse series;
        auto sctx = c.context();
        ASSERT_TRUE(c.stub().GetSeries(sctx.get(), sreq, &series).ok()) << name;
        ASSERT_EQ(series.series_size(), 1) << name;
        EXPECT_GT(series.series(0).points_size(), 3) << name;
        const std::string metricName = std::string(name) + "_at_peak";
        if (!rooted.count(metricName)) continue;  // rise and slip have no _at_peak metric
        const auto& pts = series.series(0).points();
        const auto p = std::find_if(pts.begin(), pts.end(),
                                    [atPeak](const v1::SeriesPoint& q) { return q.x() == atPeak; });
        ASSERT_NE(p, pts.end()) << name << ": no point at the peak, " << atPeak << " m";
        EXPECT_EQ(rooted.at(metricName), p->y()) << name;
    }
    for (const char* name : {"root_shear_force_at_peak", "root_normal_force_at_peak",
                             "bond_shear_force_at_peak", "bond_normal_force_at_peak"}) {
        EXPECT_TRUE(rooted.count(name)) << name;
        EXPECT_EQ(unrooted.count(name), 0u) << name;  // the control has no root to carry it
    }
    ASSERT_TRUE(rooted.count("root_carried_pa") && rooted.count("bond_carried_pa"));
    EXPECT_DOUBLE_EQ(rooted.at("root_carried_pa"),
                     rooted.at("root_shear_force_at_peak") / rooted.at("area_m2"));
    EXPECT_DOUBLE_EQ(rooted.at("bond_carried_pa"),
                     rooted.at("bond_shear_force_at_peak") / rooted.at("area_m2"));
    // Submitting the control's spec by itself reuses the control.
    v1::JobSpec alone = spec;
    alone.mutable_shear()->set_specimen_job_id(c.get(growth).input_ids(0));
    v1::SubmitJobResponse resp;
    ASSERT_TRUE(c.submit(alone, &resp).ok());
    EXPECT_TRUE(resp.reused());
    EXPECT_EQ(resp.job().id(), control);
}

TEST(Service, SweepOverRootDiameterMakesTwoFinishedPulloutsWithMetricsInTheDatabase) {
    Client c(shared().port());
    v1::JobSpec spec;
    auto* sweep = spec.mutable_sweep();
    *sweep->mutable_base() = fastPulloutSpec(0.003);
    auto* axis = sweep->add_axes();
    axis->set_field("pullout.growth.spec.roots[0].diameter_m");
    axis->add_values(0.0028);
    axis->add_values(0.003);
    const std::string id = c.submitOk(spec);
    EXPECT_EQ(c.waitFinal(id, 240.0), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    v1::ListJobsRequest req;
    req.set_parent_id(id);
    const auto children = c.list(req);
    ASSERT_EQ(children.size(), 2u);
    for (const auto& child : children) {
        EXPECT_EQ(child.kind(), v1::JOB_KIND_PULLOUT);
        EXPECT_EQ(child.state(), v1::JOB_STATE_SUCCEEDED);
    }
    // The README's query: peak pullout force against root diameter of the sweep's pullouts.
    const std::string peakBySweep =
        std::string(
            "SELECT count(*) FROM job_inputs s JOIN jobs p ON p.id = s.input_id "
            "JOIN metrics f ON f.job_id = p.id AND f.name = '") +
        kPeakForce +
        "' JOIN job_inputs i ON i.job_id = p.id "
        "JOIN metrics d ON d.job_id = i.input_id AND d.name = 'root_diameter_m' "
        "WHERE s.job_id = ? AND p.kind = 'pullout' AND p.state = 'succeeded'";
    EXPECT_EQ(queryInt(shared().dbPath(), peakBySweep.c_str(), numericId(id)), 2);
    EXPECT_EQ(queryInt(shared().dbPath(),
                       "SELECT count(DISTINCT d.value) FROM job_inputs s JOIN job_inputs i ON "
                       "i.job_id = s.input_id JOIN metrics d ON d.job_id = i.input_id AND "
                       "d.name = 'root_diameter_m' WHERE s.job_id = ?",
                       numericId(id)),
              2);
    // The sweep's summary (runners.hpp): a series per axis and per metric, one point (child's
    // job number, value) per child.
    v1::GetSeriesRequest sreq;
    sreq.set_id(id);
    v1::GetSeriesResponse summary;
    auto ctx = c.context();
    ASSERT_TRUE(c.stub().GetSeries(ctx.get(), sreq, &summary).ok());
    std::map<std::string, std::map<double, double>> column;  // name → child → value
    for (const auto& series : summary.series()) {
        EXPECT_EQ(series.x_name(), "child_job");
        for (const auto& p : series.points()) column[series.name()][p.x()] = p.y();
    }
    const auto& diameter = column["axis:pullout.growth.spec.roots[0].diameter_m"];
    const auto& peak = column[std::string("metric:") + kPeakForce];
    ASSERT_EQ(diameter.size(), 2u);
    ASSERT_EQ(peak.size(), 2u);
    std::set<double> swept;
    for (const auto& child : children) {
        const double row = std::stod(numericId(child.id()));
        ASSERT_TRUE(diameter.count(row)) << child.id();
        swept.insert(diameter.at(row));
        EXPECT_EQ(diameter.at(row),
                  c.get(child.input_ids(0)).spec().growth().roots(0).diameter_m());
        EXPECT_EQ(peak.at(row), metricsOf(c, child.id()).at(kPeakForce)) << child.id();
    }
    EXPECT_EQ(swept, (std::set<double>{0.0028, 0.003}));
    EXPECT_EQ(column.count("metric:resumed_from_step"), 0u);  // bookkeeping, not a result
    EXPECT_EQ(metricsOf(c, id).at("children"), 2.0);
}

TEST(Service, UnknownJobsAreNotFound) {
    Client c(shared().port());
    v1::GetJobRequest req;
    req.set_id("j-987654");
    v1::Job job;
    auto ctx = c.context();
    EXPECT_EQ(c.stub().GetJob(ctx.get(), req, &job).error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_EQ(c.cancel("j-987654").error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_EQ(c.cancel("nonsense").error_code(), grpc::StatusCode::NOT_FOUND);
    grpc::Status status;
    c.watch("j-987654", &status);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
    v1::GetResultRequest rr;
    rr.set_id("j-987654");
    v1::JobResult result;
    auto ctx2 = c.context();
    EXPECT_EQ(c.stub().GetResult(ctx2.get(), rr, &result).error_code(),
              grpc::StatusCode::NOT_FOUND);
}

TEST(Service, HealthCheckingIsServing) {
    Client c(shared().port());
    auto health = grpc::health::v1::Health::NewStub(c.channel());
    grpc::health::v1::HealthCheckRequest req;
    grpc::health::v1::HealthCheckResponse resp;
    auto ctx = c.context();
    ASSERT_TRUE(health->Check(ctx.get(), req, &resp).ok());
    EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::SERVING);
}

}  // namespace
}  // namespace rhizo::server::testing
