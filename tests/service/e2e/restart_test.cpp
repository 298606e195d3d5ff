// Restart after kill -9 of a real rhizod process while a job runs (a growth, a pullout, a
// shear, a specimen): the new process re-queues it, it resumes from its latest checkpoint and
// finishes with the result of an uninterrupted run (the growth, the pullout, the shear, the
// specimen: its metrics and, where it has one, its final world bit for bit);
// nothing submitted is missing.
// Then a clean stop on SIGTERM.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

using namespace std::chrono_literals;

/// Checkpoint interval [steps] of the pullout and shear restart tests.
constexpr const char* kScenesCheckpointSteps = "20000";

/// One text value from a read-only sqlite3 query with a text parameter ("" when none).
std::string queryText(const std::string& db, const char* sql, const std::string& param) {
    sqlite3* h = nullptr;
    std::string value;
    if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
        sqlite3_stmt* st = nullptr;
        if (sqlite3_prepare_v2(h, sql, -1, &st, nullptr) == SQLITE_OK) {
            sqlite3_bind_text(st, 1, param.c_str(), -1, SQLITE_TRANSIENT);
            if (sqlite3_step(st) == SQLITE_ROW && sqlite3_column_text(st, 0) != nullptr) {
                value = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
            }
        }
        sqlite3_finalize(st);
    }
    sqlite3_close(h);
    return value;
}

/// The content hash of a job's final world artefact (its checkpoint bytes), "" when none.
std::string worldHash(const std::string& db, const std::string& id) {
    return queryText(db, "SELECT hash FROM artefacts WHERE job_id = ? AND role = 'world'",
                     numericId(id));
}

TEST(Restart, AJobRunningAtKillNineResumesFromItsCheckpointAfterRestart) {
    TempDir dir;
    const std::string db = dir.file("lab.db");
    const std::vector<std::string> args = {"--listen",
                                           "127.0.0.1:0",
                                           "--db",
                                           db,
                                           "--slots",
                                           "1",
                                           "--threads-per-job",
                                           "1",
                                           "--checkpoint-every-steps",
                                           "40000"};
    std::string growth, other;
    {
        ChildServer first(args);
        ASSERT_GT(first.port(), 0) << first.banner();
        EXPECT_NE(first.banner().find(db), std::string::npos);  // it says which database
        Client c(first.port());
        growth = c.submitOk(growthSpec());  // ~120,000 steps: killed after the first 40,000
        other = c.submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "max_steps": 10})"));
        const std::string sql =
            "SELECT count(*) FROM artefacts WHERE job_id = ? AND role = 'ckpt-world'";
        for (int k = 0; k < 6000 && queryInt(db, sql.c_str(), numericId(growth)) < 1; ++k) {
            std::this_thread::sleep_for(5ms);
        }
        ASSERT_GE(queryInt(db, sql.c_str(), numericId(growth)), 1);
        const int status = first.signalAndWait(SIGKILL);
        ASSERT_TRUE(WIFSIGNALED(status));
    }
    ASSERT_EQ(queryInt(db, "SELECT count(*) FROM jobs WHERE state = 'running' AND id = ?",
                       numericId(growth)),
              1)
        << "the growth should have been running at the kill";
    ChildServer second(args);
    ASSERT_GT(second.port(), 0) << second.banner();
    Client c(second.port());
    EXPECT_EQ(c.waitFinal(growth), v1::JOB_STATE_SUCCEEDED) << c.get(growth).error();
    EXPECT_TRUE(isFinalState(c.waitFinal(other)));
    const auto job = c.get(growth);
    EXPECT_EQ(job.attempts(), 2);
    double resumed = -1.0;
    const v1::JobResult result = c.result(growth);
    for (const auto& m : result.metrics()) {
        if (m.name() == "resumed_from_step") resumed = m.value();
    }
    EXPECT_GT(resumed, 0.0) << "it resumed from a checkpoint, not from the specimen";
    // Nothing submitted is missing: specimen, growth and the other job.
    EXPECT_EQ(c.list({}).size(), 3u);
    const auto resumedMetrics = metricsOf(c, growth);
    // SIGTERM: a clean stop, exit status 0.
    const int status = second.signalAndWait(SIGTERM);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_NE(second.drain().find("stopped"), std::string::npos);
    // The resumed growth ends as the same growth uninterrupted (in process, a new database).
    ServerConfig config;
    config.checkpointEverySteps = 40000;
    TestServer fresh(config);
    Client f(fresh.port());
    const std::string again = f.submitOk(growthSpec());
    ASSERT_EQ(f.waitFinal(again), v1::JOB_STATE_SUCCEEDED) << f.get(again).error();
    const auto straight = metricsOf(f, again);
    EXPECT_EQ(straight.at("resumed_from_step"), 0.0);
    for (const char* name :
         {"root_length_m", "primary_length_m", "primary_tortuosity", "primary_max_curvature_per_m",
          "growth_work", "roots_stopped_by_soil", "steps", "simulated_time_s"}) {
        EXPECT_EQ(resumedMetrics.at(name), straight.at(name)) << name << ": bit for bit";
    }
    EXPECT_FALSE(worldHash(db, growth).empty());
    EXPECT_EQ(worldHash(db, growth), worldHash(fresh.dbPath(), again))
        << "the grown world's bytes are the same";
}

/// A pullout of the restart growth, slow enough to be killed part way (the pull's steps are a
/// few checkpoint intervals).
v1::JobSpec slowPullout() {
    v1::JobSpec spec;
    auto* p = spec.mutable_pullout();
    *p->mutable_growth()->mutable_spec() = growthSpec().growth();
    p->set_pull_velocity_m_per_s(0.02);
    p->set_max_displacement_m(0.003);
    p->set_stop_force_fraction(0.0);  // to the full displacement
    return spec;
}

/// A direct shear of the soil specimen, a few checkpoint intervals long.
v1::JobSpec slowShear() {
    v1::JobSpec spec;
    auto* s = spec.mutable_shear();
    *s->mutable_specimen() = specimenSpec(kSoilSpecimen).specimen();
    s->set_normal_stress_pa(5e3);
    s->set_max_displacement_m(0.002);
    return spec;
}

struct ResumeRun {
    std::map<std::string, double> resumed;   ///< the job killed and resumed
    std::map<std::string, double> straight;  ///< the same job uninterrupted (a new database)
    std::string resumedWorld;                ///< hash of the resumed job's final world, if any
    std::string straightWorld;               ///< the same of the uninterrupted job
};

/// Submits `spec` to a child rhizod, kills it with SIGKILL once the job has a `role` checkpoint
/// (while it runs), starts a new one on the same database and waits for the job there; then runs
/// the same spec uninterrupted in process. `jobs`: how many jobs the submission makes;
/// `checkpointSteps`: the checkpoint interval [steps].
void killResumeAndCompare(const v1::JobSpec& spec, const std::string& role, std::size_t jobs,
                          ResumeRun& out,
                          const std::string& checkpointSteps = kScenesCheckpointSteps) {
    TempDir dir;
    const std::string db = dir.file("lab.db");
    const std::vector<std::string> args = {"--listen",
                                           "127.0.0.1:0",
                                           "--db",
                                           db,
                                           "--slots",
                                           "1",
                                           "--threads-per-job",
                                           "1",
                                           "--checkpoint-every-steps",
                                           checkpointSteps};
    std::string id;
    {
        ChildServer first(args);
        ASSERT_GT(first.port(), 0) << first.banner();
        Client c(first.port());
        id = c.submitOk(spec);
        const std::string sql = "SELECT count(*) FROM artefacts WHERE job_id = ? AND role = '" +
                                role + "'";  // a constant of this file
        for (int k = 0; k < 12000 && queryInt(db, sql.c_str(), numericId(id)) < 1; ++k) {
            std::this_thread::sleep_for(5ms);
        }
        ASSERT_GE(queryInt(db, sql.c_str(), numericId(id)), 1);
        const int status = first.signalAndWait(SIGKILL);
        ASSERT_TRUE(WIFSIGNALED(status));
    }
    ASSERT_EQ(
        queryInt(db, "SELECT count(*) FROM jobs WHERE state = 'running' AND id = ?", numericId(id)),
        1)
        << "the job should have been running at the kill";
    {
        ChildServer second(args);
        ASSERT_GT(second.port(), 0) << second.banner();
        Client c(second.port());
        EXPECT_EQ(c.waitFinal(id), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
        const v1::Job job = c.get(id);
        EXPECT_EQ(job.attempts(), 2);
        for (const auto& input : job.input_ids()) {
            EXPECT_EQ(c.get(input).attempts(), 1) << input << " had finished: not rerun";
        }
        out.resumed = metricsOf(c, id);
        out.resumedWorld = worldHash(db, id);
        EXPECT_EQ(c.list({}).size(), jobs) << "nothing submitted is missing";
    }
    ServerConfig config;
    config.checkpointEverySteps = std::stoll(checkpointSteps);
    TestServer fresh(config);
    Client c(fresh.port());
    const std::string again = c.submitOk(spec);
    ASSERT_EQ(c.waitFinal(again), v1::JOB_STATE_SUCCEEDED) << c.get(again).error();
    out.straight = metricsOf(c, again);
    out.straightWorld = worldHash(fresh.dbPath(), again);
}

TEST(Restart, APulloutRunningAtKillNineResumesFromItsCheckpointAndMatchesAnUninterruptedOne) {
    ResumeRun run;
    killResumeAndCompare(slowPullout(), "ckpt-pull", 3, run);  // specimen, growth, pullout
    if (HasFatalFailure()) return;
    EXPECT_GT(run.resumed.at("resumed_from_step"), 0.0) << "resumed from its checkpoint";
    EXPECT_EQ(run.straight.at("resumed_from_step"), 0.0);
    for (const char* name :
         {"peak_force", "displacement_at_peak_m", "pullout_energy", "residual_force",
          "broken_bonds", "steps", "root_shaft_normal_stress_at_peak_pa"}) {
        EXPECT_EQ(run.resumed.at(name), run.straight.at(name)) << name << ": bit for bit";
    }
    std::printf("pullout: %.0f steps, resumed from world step %.0f, peak %.6g N/m\n",
                run.resumed.at("steps"), run.resumed.at("resumed_from_step"),
                run.resumed.at("peak_force"));
}

TEST(Restart, APullOutThroughAFreeSurfaceResumesBitForBit) {
    // The reference scene's walls (tests/studies/reference/): the growth under a free-surface
    // lid, the pull out through it. The lid's servo motion and the root's inert wall contacts are
    // the world's (its checkpoint), set once when the stage starts, never again on resume.
    v1::JobSpec spec = slowPullout();
    v1::PulloutSpec& p = *spec.mutable_pullout();
    p.mutable_growth()->mutable_spec()->mutable_lid()->set_mode(
        v1::WallBoundary::MODE_FREE_SURFACE);
    p.mutable_lid()->set_mode(v1::WallBoundary::MODE_FREE_SURFACE);
    ResumeRun run;
    killResumeAndCompare(spec, "ckpt-pull", 3, run);  // specimen, growth, pullout
    if (HasFatalFailure()) return;
    EXPECT_GT(run.resumed.at("resumed_from_step"), 0.0) << "resumed from its checkpoint";
    for (const char* name : {"peak_force", "displacement_at_peak_m", "pullout_energy",
                             "residual_force", "broken_bonds", "steps"}) {
        EXPECT_EQ(run.resumed.at(name), run.straight.at(name)) << name << ": bit for bit";
    }
    EXPECT_FALSE(run.resumedWorld.empty());
    EXPECT_EQ(run.resumedWorld, run.straightWorld) << "the pulled world's bytes are the same";
}

TEST(Restart, AShearRunningAtKillNineResumesFromItsCheckpointAndMatchesAnUninterruptedOne) {
    ResumeRun run;
    killResumeAndCompare(slowShear(), "ckpt-shear", 2, run);  // specimen, shear
    if (HasFatalFailure()) return;
    EXPECT_GT(run.resumed.at("resumed_from_step"), 0.0) << "resumed from its checkpoint";
    EXPECT_EQ(run.straight.at("resumed_from_step"), 0.0);
    for (const char* name : {"peak_shear_pa", "displacement_at_peak_m", "residual_shear_pa",
                             "friction_angle_rad", "normal_stress_error", "steps"}) {
        EXPECT_EQ(run.resumed.at(name), run.straight.at(name)) << name << ": bit for bit";
    }
    std::printf("shear: %.0f steps, resumed from world step %.0f, peak %.6g Pa\n",
                run.resumed.at("steps"), run.resumed.at("resumed_from_step"),
                run.resumed.at("peak_shear_pa"));
}

/// A soil specimen of ≈ 600 disks: ≈ 84,000 steps, dozens of checkpoint intervals.
v1::JobSpec slowSpecimen() {
    return specimenSpec(R"({"box_m": [0.05, 0.05], "porosity": 0.22, "seed": 5})");
}

TEST(Restart, ASpecimenPreparingAtKillNineResumesFromItsCheckpointAndMatchesAnUninterruptedOne) {
    ResumeRun run;
    killResumeAndCompare(slowSpecimen(), "ckpt-specimen", 1, run, "2000");
    if (HasFatalFailure()) return;
    EXPECT_GT(run.resumed.at("resumed_from_step"), 0.0) << "resumed from its checkpoint";
    EXPECT_EQ(run.straight.at("resumed_from_step"), 0.0);
    for (const char* name :
         {"porosity", "coordination", "mean_stress_pa", "unbalanced_ratio", "max_overlap_ratio",
          "preparation_friction", "steps", "simulated_time_s"}) {
        EXPECT_EQ(run.resumed.at(name), run.straight.at(name)) << name << ": bit for bit";
    }
    EXPECT_FALSE(run.resumedWorld.empty());
    EXPECT_EQ(run.resumedWorld, run.straightWorld) << "the final world's bytes are the same";
    std::printf("specimen: %.0f steps, resumed from step %.0f, porosity %.6g\n",
                run.resumed.at("steps"), run.resumed.at("resumed_from_step"),
                run.resumed.at("porosity"));
}

TEST(Restart, ANewerOrCorruptDatabaseIsRefusedByTheDaemon) {
    TempDir dir;
    const std::string db = dir.file("bad.db");
    std::ofstream(db, std::ios::binary) << std::string(4096, 'x');
    ChildServer server({"--listen", "127.0.0.1:0", "--db", db});
    EXPECT_EQ(server.port(), 0);
    EXPECT_NE(server.banner().find("refusing database"), std::string::npos) << server.banner();
    const int status = server.signalAndWait(0);  // it has exited by itself: reap it
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1);
    EXPECT_EQ(std::filesystem::file_size(db), 4096u);
}

}  // namespace
}  // namespace rhizo::server::testing
