// The SQLite store: schema creation and migration, refusal of newer and corrupt files without
// touching them, jobs with inputs and labels, filters and paging, results and artefacts.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <map>

#include "server/store/artefact_files.hpp"
#include "server/store/job_store.hpp"
#include "server/store/migrations.hpp"
#include "tests/service/jobs/temp_dir.hpp"

namespace rhizo::server {
namespace {

using testing::TempDir;

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

JobRecord job(JobKind kind, const std::string& hash) {
    JobRecord j;
    j.kind = kind;
    j.specJson = R"({"specimen":{}})";
    j.specHash = hash;
    j.modelVersion = "test";
    j.createdAt = 100.0;
    return j;
}

TEST(JobStore, NewDatabaseHasTheLatestSchemaInWalMode) {
    TempDir dir;
    auto store = JobStore::open(dir.file("a.db"));
    ASSERT_TRUE(store) << store.status().message();
    auto db = Db::open(dir.file("a.db"), true);
    ASSERT_TRUE(db);
    auto v = (*db)->prepare("SELECT version FROM schema_version");
    ASSERT_TRUE(v && v->step());
    EXPECT_EQ(v->columnInt(0), latestSchemaVersion());
    auto mode = (*db)->prepare("PRAGMA journal_mode");
    ASSERT_TRUE(mode && mode->step());
    EXPECT_EQ(mode->columnText(0), "wal");
}

TEST(JobStore, OlderSchemaIsMigratedKeepingItsJobs) {
    TempDir dir;
    const std::string path = dir.file("old.db");
    {
        auto db = openSchema(path, 1);  // a database as version 1 wrote it
        ASSERT_TRUE(db) << db.status().message();
        ASSERT_TRUE(
            (*db)->exec("INSERT INTO jobs (kind, state, spec_json, spec_hash, "
                        "model_version, created_at) VALUES ('specimen', 'succeeded', "
                        "'{}', 'h1', 'old', 1.0)"));
    }
    auto store = JobStore::open(path);
    ASSERT_TRUE(store) << store.status().message();
    auto old = (*store)->get(1);
    ASSERT_TRUE(old);
    EXPECT_EQ(old->state, JobState::kSucceeded);
    EXPECT_EQ((*store)->failureMode(1), "");  // the column migration 2 added
}

TEST(JobStore, MetricNamesThatCarriedAWrongUnitAreMigrated) {
    TempDir dir;
    const std::string path = dir.file("v2.db");
    const std::vector<std::pair<std::string, std::string>> renamed = {
        {"peak_force_n", "peak_force"},
        {"pullout_energy_j", "pullout_energy"},
        {"initial_stiffness_n_per_m", "initial_stiffness"},
        {"residual_force_n", "residual_force"},
        {"first_break_force_n", "first_break_force"},
        {"slip_capacity_n", "slip_capacity"},
        {"break_capacity_n", "break_capacity"},
        {"growth_work_j", "growth_work"}};
    {
        auto db = openSchema(path, 2);  // a database as version 2 wrote it: a 2D pullout
        ASSERT_TRUE(db) << db.status().message();
        ASSERT_TRUE(
            (*db)->exec("INSERT INTO jobs (kind, state, spec_json, spec_hash, "
                        "model_version, created_at) VALUES ('pullout', 'succeeded', "
                        "'{}', 'h1', 'old', 1.0)"));
        double value = 1.0;
        for (const auto& [old, _] : renamed) {
            auto q = (*db)->prepare(
                "INSERT INTO metrics (job_id, name, value, unit) VALUES (1, ?, ?, 'N/m')");
            ASSERT_TRUE(q);
            ASSERT_TRUE(q->bind(1, old).bind(2, value).run());
            value += 1.0;
        }
        ASSERT_TRUE((*db)->exec(
            "INSERT INTO metrics (job_id, name, value, unit) VALUES "
            "(1, 'pullout_strength_pa', 7.5, 'Pa'), (1, 'root_diameter_m', 0.003, 'm')"));
    }
    auto store = JobStore::open(path);
    ASSERT_TRUE(store) << store.status().message();
    std::map<std::string, Metric> byName;
    for (const Metric& m : (*store)->metrics(1)) byName[m.name] = m;
    ASSERT_EQ(byName.size(), renamed.size() + 2);
    double value = 1.0;
    for (const auto& [old, now] : renamed) {
        EXPECT_EQ(byName.count(old), 0u) << old;
        ASSERT_EQ(byName.count(now), 1u) << now;
        EXPECT_EQ(byName.at(now).value, value) << now;
        EXPECT_EQ(byName.at(now).unit, "N/m") << now;  // the unit column is kept
        value += 1.0;
    }
    // Names that are SI whatever the dimension keep their unit suffix.
    EXPECT_EQ(byName.at("pullout_strength_pa").value, 7.5);
    EXPECT_EQ(byName.at("root_diameter_m").value, 0.003);
}

TEST(JobStore, NewerSchemaIsRefusedAndLeftUntouched) {
    TempDir dir;
    const std::string path = dir.file("new.db");
    {
        auto store = JobStore::open(path);
        ASSERT_TRUE(store);
    }
    {
        auto db = Db::open(path);
        ASSERT_TRUE(db);
        ASSERT_TRUE(
            (*db)->exec("PRAGMA journal_mode = DELETE; UPDATE schema_version SET version = 99"));
    }
    const std::string before = readFile(path);
    auto store = JobStore::open(path);
    ASSERT_FALSE(store);
    EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
    EXPECT_NE(store.status().message().find("newer"), std::string::npos)
        << store.status().message();
    EXPECT_NE(store.status().message().find("99"), std::string::npos);
    EXPECT_EQ(readFile(path), before);
    EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
}

TEST(JobStore, CorruptFileIsRefusedAndLeftUntouched) {
    TempDir dir;
    const std::string path = dir.file("bad.db");
    const std::string garbage(8192, '\x5a');
    std::ofstream(path, std::ios::binary) << garbage;
    auto store = JobStore::open(path);
    ASSERT_FALSE(store);
    EXPECT_NE(store.status().message().find("not a SQLite database"), std::string::npos)
        << store.status().message();
    EXPECT_EQ(readFile(path), garbage);
}

TEST(JobStore, ForeignSqliteFileIsRefused) {
    TempDir dir;
    const std::string path = dir.file("other.db");
    {
        auto db = Db::open(path);
        ASSERT_TRUE(db);
        ASSERT_TRUE((*db)->exec("CREATE TABLE t (x)"));
    }
    auto store = JobStore::open(path);
    ASSERT_FALSE(store);
    EXPECT_NE(store.status().message().find("not a rhizo database"), std::string::npos);
}

TEST(JobStore, BatchInsertResolvesBatchRelativeInputsAndLabels) {
    TempDir dir;
    auto store = JobStore::open(dir.file("a.db"));
    ASSERT_TRUE(store);
    std::vector<JobRecord> batch = {job(JobKind::kSpecimen, "s"), job(JobKind::kGrowth, "g")};
    batch[1].inputs = {-1};
    batch[1].labels = {{"study", "d"}};
    batch[1].idempotencyKey = "k1";
    ASSERT_TRUE((*store)->insertJobs(batch));
    EXPECT_GT(batch[0].id, 0);
    auto g = (*store)->get(batch[1].id);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->inputs, std::vector<JobId>{batch[0].id});
    EXPECT_EQ(g->labels.at("study"), "d");
    EXPECT_EQ((*store)->findByIdempotencyKey("k1"), batch[1].id);
    EXPECT_EQ((*store)->dependents(batch[0].id), std::vector<JobId>{batch[1].id});
    // A second job with the same idempotency key is refused by the UNIQUE constraint, whole batch.
    std::vector<JobRecord> again = {job(JobKind::kSpecimen, "x"), job(JobKind::kGrowth, "y")};
    again[1].idempotencyKey = "k1";
    EXPECT_FALSE((*store)->insertJobs(again));
    EXPECT_EQ((*store)->list({}).size(), 2u);
}

TEST(JobStore, ListFiltersByKindStateLabelParentTimeAndPages) {
    TempDir dir;
    auto store = JobStore::open(dir.file("a.db"));
    ASSERT_TRUE(store);
    std::vector<JobRecord> batch;
    for (int k = 0; k < 7; ++k) {
        batch.push_back(job(k % 2 ? JobKind::kGrowth : JobKind::kSpecimen, std::to_string(k)));
        batch.back().createdAt = 100.0 + k;
        if (k >= 4) batch.back().labels = {{"set", "late"}};
        if (k >= 5) batch.back().parentId = -1;
    }
    ASSERT_TRUE((*store)->insertJobs(batch));
    ASSERT_TRUE((*store)->transition(batch[2].id, JobState::kFailed, "boom", 200.0));
    JobFilter f;
    f.kind = JobKind::kGrowth;
    EXPECT_EQ((*store)->list(f).size(), 3u);
    f = {};
    f.state = JobState::kFailed;
    ASSERT_EQ((*store)->list(f).size(), 1u);
    EXPECT_EQ((*store)->list(f)[0].error, "boom");
    EXPECT_EQ((*store)->list(f)[0].finishedAt, 200.0);
    f = {};
    f.labelKey = "set";
    f.labelValue = "late";
    EXPECT_EQ((*store)->list(f).size(), 3u);
    f = {};
    f.parentId = batch[0].id;
    EXPECT_EQ((*store)->list(f).size(), 2u);
    f = {};
    f.createdAfter = 102.5;
    f.createdBefore = 105.5;
    EXPECT_EQ((*store)->list(f).size(), 3u);
    f = {};
    f.limit = 3;
    const auto page1 = (*store)->list(f);
    ASSERT_EQ(page1.size(), 3u);
    f.afterId = page1.back().id;
    const auto page2 = (*store)->list(f);
    ASSERT_EQ(page2.size(), 3u);
    EXPECT_GT(page2.front().id, page1.back().id);
}

TEST(JobStore, ResultsAndArtefactsRoundTrip) {
    TempDir dir;
    auto store = JobStore::open(dir.file("a.db"));
    ASSERT_TRUE(store);
    std::vector<JobRecord> batch = {job(JobKind::kGrowth, "g")};
    ASSERT_TRUE((*store)->insertJobs(batch));
    const JobId id = batch[0].id;
    ArtefactFiles files(dir.file("art"));
    ASSERT_TRUE(files.prepare());
    const std::vector<std::byte> bytes(1000, std::byte{7});
    auto a = files.write(id, "world", 42, bytes);
    ASSERT_TRUE(a) << a.status().message();
    JobOutput out;
    out.metrics = {{"root_length_m", 0.05, "m"}, {"steps", 42, "1"}};
    out.series = {{"tip", "step", "1", "axial", "N/m", {{1, 2}, {3, 4}}}};
    out.trajectories = {{0, -1, -1, 0, 0.05, 1.01, {{0, 0.1, 0, 0.005}, {0, 0.09, 0, 0.005}}}};
    out.artefacts = {*a};
    out.failureMode = "sliding";
    ASSERT_TRUE((*store)->finish(id, out, JobState::kSucceeded, "", 300.0));
    EXPECT_EQ((*store)->metrics(id).size(), 2u);
    EXPECT_EQ((*store)->metrics(id)[0].name, "root_length_m");
    EXPECT_EQ((*store)->failureMode(id), "sliding");
    const auto s = (*store)->series(id, "");
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].points.size(), 2u);
    EXPECT_EQ(s[0].points[1].second, 4.0);
    const auto t = (*store)->trajectories(id);
    ASSERT_EQ(t.size(), 1u);
    EXPECT_EQ(t[0].nodes[1][1], 0.09);
    auto latest = (*store)->latestArtefact(id, "world");
    ASSERT_TRUE(latest);
    EXPECT_EQ(latest->step, 42);
    auto back = files.read(*latest);
    ASSERT_TRUE(back);
    EXPECT_EQ(*back, bytes);
    // A file changed behind the store's back is detected by its hash.
    std::ofstream(files.directory() + "/" + latest->file, std::ios::binary)
        << std::string(1000, 'x');
    EXPECT_EQ(files.read(*latest).status().code(), StatusCode::kDataLoss);
}

TEST(JobStore, ReuseNeedsTheSameSpecKindModelAndInputsNotJustTheHash) {
    TempDir dir;
    auto store = JobStore::open(dir.file("reuse.db"));
    ASSERT_TRUE(store) << store.status().message();
    // Two specimens, then a growth on the first; all under hashes chosen to collide.
    std::vector<JobRecord> batch = {job(JobKind::kSpecimen, "s1"), job(JobKind::kSpecimen, "s2"),
                                    job(JobKind::kGrowth, "g")};
    batch[1].specJson = R"({"specimen":{"seed":"2"}})";
    batch[2].specJson = R"({"growth":{}})";
    batch[2].inputs = {-1};
    ASSERT_TRUE((*store)->insertJobs(batch));
    const ReuseKey growth{"g", JobKind::kGrowth, R"({"growth":{}})", "test",
                          std::vector<std::string>{"s1"}};
    EXPECT_EQ((*store)->findReusable(growth), batch[2].id);
    ReuseKey k = growth;
    k.specJson = R"({"growth":{"roots":[]}})";  // same hash, another spec: a collision
    EXPECT_FALSE((*store)->findReusable(k));
    k = growth;
    k.inputHashes = std::vector<std::string>{"s2"};  // grown in another specimen
    EXPECT_FALSE((*store)->findReusable(k));
    k = growth;
    k.modelVersion = "other";
    EXPECT_FALSE((*store)->findReusable(k));
    k = growth;
    k.kind = JobKind::kPullout;
    EXPECT_FALSE((*store)->findReusable(k));
    // Inputs not compared (a sweep's): the spec decides.
    k = growth;
    k.inputHashes = std::nullopt;
    EXPECT_EQ((*store)->findReusable(k), batch[2].id);
    // Only queued, running or succeeded jobs are reused.
    ASSERT_TRUE((*store)->transition(batch[2].id, JobState::kFailed, "boom", 200.0));
    EXPECT_FALSE((*store)->findReusable(growth));
    // With two jobs under one hash, the matching one is found, not the newest.
    std::vector<JobRecord> twins = {job(JobKind::kSpecimen, "s1")};
    twins[0].specJson = R"({"specimen":{"seed":"9"}})";
    ASSERT_TRUE((*store)->insertJobs(twins));
    EXPECT_EQ((*store)->findReusable({"s1", JobKind::kSpecimen, R"({"specimen":{}})", "test",
                                      std::vector<std::string>{}}),
              batch[0].id);
}

}  // namespace
}  // namespace rhizo::server
