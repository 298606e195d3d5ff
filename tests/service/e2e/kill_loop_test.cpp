// The kill -9 loop (issue 19, point 7; a `long` test, outside the default set: README "Failure
// tests"): a dependent graph of small jobs — a sweep of two pullouts over the root diameter
// (two growths of one specimen) and a shear of that specimen — runs under a real rhizod that is
// killed with SIGKILL at 20+ seeded random moments and started again on the same database.
// Afterwards every job has succeeded with the result of an uninterrupted run (the same database
// made by an in-process rhizod that is never killed): its metrics, series, root trajectories and
// final artefacts (the world files; see JobPrint for the grower's) bit for bit; and nothing is lost
// or duplicated — as many jobs, each with its attempts numbered without gaps, all closed, the last
// one "finished", one row per final artefact, and every artefact row's file present and matching
// its hash.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <thread>

#include "server/store/artefact_files.hpp"
#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/disk_state.hpp"

namespace rhizo::server::testing {
namespace {

constexpr const char* kCheckpointSteps = "5000";

/// The graph: a sweep of the quick pull over two diameters, and a direct shear of the soil
/// specimen the growths grow in.
std::vector<v1::JobSpec> graph() {
    v1::JobSpec sweep;
    auto* s = sweep.mutable_sweep();
    *s->mutable_base() = fastPulloutSpec();
    auto* axis = s->add_axes();
    axis->set_field("pullout.growth.spec.roots[0].diameter_m");
    axis->add_values(0.0028);
    axis->add_values(0.003);
    v1::JobSpec shear;
    auto* sh = shear.mutable_shear();
    *sh->mutable_specimen() = specimenSpec(kSoilSpecimen).specimen();
    sh->set_normal_stress_pa(5e3);
    sh->set_max_displacement_m(0.001);
    return {sweep, shear};
}

/// Everything a job left that an uninterrupted run must reproduce.
struct JobPrint {
    std::string kind, state;
    std::map<std::string, double> metrics;  ///< but the wall time and where it resumed from
    std::map<std::string, std::vector<std::pair<double, double>>> series;
    /// Role and content hash of the final states but the grower's: its bytes carry the struct
    /// padding its specs are copied with (core/scenes/growth/root_growth_checkpoint.cpp), so two
    /// uninterrupted runs differ there; what it holds is compared through the trajectories and
    /// through the pullouts that load it.
    std::set<std::pair<std::string, std::string>> finalArtefacts;
    std::vector<std::string> trajectories;  ///< each root polyline, serialised
};

/// Every job of the database, by spec hash (a content address: the same in both databases).
std::map<std::string, JobPrint> printsOf(Client& c, const std::string& db) {
    std::map<std::string, JobPrint> prints;
    for (const v1::Job& job : c.list({})) {
        JobPrint& p = prints[job.spec_hash()];
        p.kind = v1::JobKind_Name(job.kind());
        p.state = v1::JobState_Name(job.state());
        for (const auto& [name, value] : metricsOf(c, job.id())) {
            if (name != "wall_time_s" && name != "resumed_from_step") p.metrics[name] = value;
        }
        v1::GetSeriesRequest req;
        req.set_id(job.id());
        v1::GetSeriesResponse resp;
        auto ctx = c.context();
        if (c.stub().GetSeries(ctx.get(), req, &resp).ok()) {
            for (const auto& s : resp.series()) {
                auto& points = p.series[s.name()];
                for (const auto& pt : s.points()) points.emplace_back(pt.x(), pt.y());
            }
        }
        for (const auto& row : queryRows(db,
                                         "SELECT role, hash FROM artefacts WHERE job_id = ? AND "
                                         "role NOT LIKE 'ckpt-%' AND role != 'grower'",
                                         numericId(job.id()))) {
            p.finalArtefacts.insert({row[0], row[1]});
        }
        v1::GetTrajectoryRequest treq;
        treq.set_id(job.id());
        v1::GetTrajectoryResponse tresp;
        auto tctx = c.context();
        if (c.stub().GetTrajectory(tctx.get(), treq, &tresp).ok()) {
            for (const auto& root : tresp.roots())
                p.trajectories.push_back(root.SerializeAsString());
        }
    }
    return prints;
}

/// Nothing lost or duplicated in `db`: attempts, final artefact rows, artefact files.
void expectNothingLostOrDuplicated(Client& c, const std::string& db) {
    for (const v1::Job& job : c.list({})) {
        const auto attempts = attemptRows(db, job.id());
        ASSERT_FALSE(attempts.empty()) << job.id();
        for (std::size_t k = 0; k < attempts.size(); ++k) {
            EXPECT_EQ(attempts[k][0], std::to_string(k + 1)) << job.id() << ": numbered, no gaps";
            EXPECT_EQ(attempts[k][2], "1") << job.id() << " attempt " << k + 1 << " is closed";
        }
        EXPECT_EQ(attempts.back()[1], "finished") << job.id();
        EXPECT_EQ(job.attempts(), static_cast<int>(attempts.size())) << job.id();
    }
    EXPECT_TRUE(queryRows(db,
                          "SELECT job_id, role, count(*) FROM artefacts WHERE role NOT LIKE "
                          "'ckpt-%' GROUP BY job_id, role HAVING count(*) > 1")
                    .empty())
        << "a final artefact recorded twice";
    for (const auto& row : queryRows(db, "SELECT file, hash FROM artefacts")) {
        const std::string bytes = fileBytes(db + ".artefacts/" + row[0]);
        const auto* data = reinterpret_cast<const std::byte*>(bytes.data());
        EXPECT_EQ(hexHash({data, bytes.size()}), row[1]) << row[0];
    }
}

TEST(KillLoop, AGraphKilledTwentyTimesEndsAsAnUninterruptedRunWithNothingLostOrDuplicated) {
    const int kills = std::getenv("RHIZO_KILLS") ? std::atoi(std::getenv("RHIZO_KILLS")) : 20;
    const unsigned seed =
        std::getenv("RHIZO_KILL_SEED") ? std::atoi(std::getenv("RHIZO_KILL_SEED")) : 19u;
    TempDir dir;
    const std::string db = dir.file("lab.db");
    const std::vector<std::string> args = {"--listen",
                                           "127.0.0.1:0",
                                           "--db",
                                           db,
                                           "--slots",
                                           "2",
                                           "--threads-per-job",
                                           "1",
                                           "--checkpoint-every-steps",
                                           kCheckpointSteps};
    std::mt19937 random(seed);
    std::uniform_int_distribution<int> delayMs(150, 1200);
    std::vector<std::string> top;
    int killedWhileRunning = 0;
    for (int k = 0; k <= kills; ++k) {
        ChildServer server(args);
        ASSERT_GT(server.port(), 0) << "start " << k << ": " << server.banner();
        Client c(server.port());
        if (k == 0) {
            for (const v1::JobSpec& spec : graph()) top.push_back(c.submitOk(spec));
        }
        if (k == kills) break;  // the last server runs the graph to its end (below)
        std::this_thread::sleep_for(std::chrono::milliseconds(delayMs(random)));
        killedWhileRunning +=
            queryRows(db, "SELECT 1 FROM jobs WHERE state = 'running'").empty() ? 0 : 1;
        ASSERT_TRUE(WIFSIGNALED(server.signalAndWait(SIGKILL))) << "kill " << k;
    }
    ChildServer last(args);
    ASSERT_GT(last.port(), 0) << last.banner();
    Client c(last.port());
    for (const std::string& id : top) {
        ASSERT_EQ(c.waitFinal(id, 600.0), v1::JOB_STATE_SUCCEEDED) << id << c.get(id).error();
    }
    const auto killed = printsOf(c, db);
    expectNothingLostOrDuplicated(c, db);
    EXPECT_EQ(integrityCheck(db), "ok");
    int attempts = 0;
    for (const v1::Job& job : c.list({})) attempts += job.attempts();

    ServerConfig config;
    config.slots = 2;
    config.checkpointEverySteps = std::stoll(kCheckpointSteps);
    TestServer fresh(config);
    Client f(fresh.port());
    for (const v1::JobSpec& spec : graph()) {
        const std::string id = f.submitOk(spec);
        ASSERT_EQ(f.waitFinal(id, 600.0), v1::JOB_STATE_SUCCEEDED);
    }
    const auto straight = printsOf(f, fresh.dbPath());
    ASSERT_EQ(killed.size(), straight.size()) << "as many jobs";
    for (const auto& [hash, want] : straight) {
        ASSERT_TRUE(killed.count(hash)) << want.kind << " " << hash << " is missing";
        const JobPrint& got = killed.at(hash);
        EXPECT_EQ(got.state, "JOB_STATE_SUCCEEDED") << want.kind << " " << hash;
        EXPECT_EQ(got.metrics, want.metrics) << want.kind << " " << hash << ": bit for bit";
        EXPECT_EQ(got.series, want.series) << want.kind << " " << hash;
        EXPECT_EQ(got.finalArtefacts, want.finalArtefacts) << want.kind << " " << hash;
        EXPECT_EQ(got.trajectories, want.trajectories) << want.kind << " " << hash;
    }
    std::printf("kill loop: seed %u, %d kills (%d with a job running), %zu jobs, %d attempts\n",
                seed, kills, killedWhileRunning, killed.size(), attempts);
    EXPECT_GE(killedWhileRunning, kills / 2) << "most kills hit a running job";
}

}  // namespace
}  // namespace rhizo::server::testing
