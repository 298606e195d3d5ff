#include "server/store/migrations.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>

namespace rhizo::server {

namespace {

// Migration k brings version k to k + 1. Never edit a released migration: add one.
constexpr std::array<const char*, 7> kMigrations = {
    // 0 → 1: jobs, their graph, labels, results and artefacts.
    R"sql(
CREATE TABLE schema_version (version INTEGER NOT NULL);
INSERT INTO schema_version (version) VALUES (0);
CREATE TABLE jobs (
    id              INTEGER PRIMARY KEY,
    kind            TEXT NOT NULL,
    state           TEXT NOT NULL,
    spec_json       TEXT NOT NULL,
    spec_hash       TEXT NOT NULL,
    labels_json     TEXT NOT NULL DEFAULT '{}',
    idempotency_key TEXT UNIQUE,
    parent_id       INTEGER REFERENCES jobs(id),
    seed            INTEGER NOT NULL DEFAULT 0,
    model_version   TEXT NOT NULL,
    threads         INTEGER NOT NULL DEFAULT 1,
    created_at      REAL NOT NULL,
    started_at      REAL,
    finished_at     REAL,
    error           TEXT NOT NULL DEFAULT '',
    attempts        INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX jobs_by_hash ON jobs(spec_hash);
CREATE INDEX jobs_by_parent ON jobs(parent_id);
CREATE TABLE job_inputs (
    job_id   INTEGER NOT NULL REFERENCES jobs(id),
    input_id INTEGER NOT NULL REFERENCES jobs(id),
    PRIMARY KEY (job_id, input_id)
);
CREATE TABLE job_labels (
    job_id INTEGER NOT NULL REFERENCES jobs(id),
    key    TEXT NOT NULL,
    value  TEXT NOT NULL,
    PRIMARY KEY (job_id, key)
);
CREATE TABLE metrics (
    job_id INTEGER NOT NULL REFERENCES jobs(id),
    name   TEXT NOT NULL,
    value  REAL NOT NULL,
    unit   TEXT NOT NULL,
    PRIMARY KEY (job_id, name)
);
CREATE TABLE series (
    job_id INTEGER NOT NULL REFERENCES jobs(id),
    name   TEXT NOT NULL,
    x_name TEXT NOT NULL, x_unit TEXT NOT NULL,
    y_name TEXT NOT NULL, y_unit TEXT NOT NULL,
    PRIMARY KEY (job_id, name)
);
CREATE TABLE series_points (
    job_id INTEGER NOT NULL,
    series TEXT NOT NULL,
    idx    INTEGER NOT NULL,
    x      REAL NOT NULL,
    y      REAL NOT NULL,
    PRIMARY KEY (job_id, series, idx),
    FOREIGN KEY (job_id, series) REFERENCES series(job_id, name)
);
CREATE TABLE trajectories (
    job_id       INTEGER NOT NULL REFERENCES jobs(id),
    root         INTEGER NOT NULL,
    parent       INTEGER NOT NULL,
    attach_node  INTEGER NOT NULL,
    branch_order INTEGER NOT NULL,
    length_m     REAL NOT NULL,
    tortuosity   REAL NOT NULL,
    PRIMARY KEY (job_id, root)
);
CREATE TABLE trajectory_nodes (
    job_id   INTEGER NOT NULL,
    root     INTEGER NOT NULL,
    idx      INTEGER NOT NULL,
    x_m      REAL NOT NULL,
    y_m      REAL NOT NULL,
    z_m      REAL NOT NULL,
    radius_m REAL NOT NULL,
    PRIMARY KEY (job_id, root, idx),
    FOREIGN KEY (job_id, root) REFERENCES trajectories(job_id, root)
);
CREATE TABLE artefacts (
    id         INTEGER PRIMARY KEY,
    job_id     INTEGER NOT NULL REFERENCES jobs(id),
    role       TEXT NOT NULL,
    step       INTEGER NOT NULL,
    hash       TEXT NOT NULL,
    file       TEXT NOT NULL,
    bytes      INTEGER NOT NULL,
    created_at REAL NOT NULL
);
CREATE INDEX artefacts_by_job ON artefacts(job_id, role, step);
)sql",
    // 1 → 2: the failure mode of a finished job, and a state index for the queue at start-up.
    R"sql(
ALTER TABLE jobs ADD COLUMN failure_mode TEXT NOT NULL DEFAULT '';
CREATE INDEX jobs_by_state ON jobs(state, kind);
)sql",
    // 2 → 3: a metric's name says what it is, its unit column the unit (N/m in 2D, N in 3D):
    // the names that carried a unit their 2D value does not have (N/m, J/m) lose it. The README's
    // "The results database" lists the old and new names.
    R"sql(
UPDATE metrics SET name = 'peak_force' WHERE name = 'peak_force_n';
UPDATE metrics SET name = 'pullout_energy' WHERE name = 'pullout_energy_j';
UPDATE metrics SET name = 'initial_stiffness' WHERE name = 'initial_stiffness_n_per_m';
UPDATE metrics SET name = 'residual_force' WHERE name = 'residual_force_n';
UPDATE metrics SET name = 'first_break_force' WHERE name = 'first_break_force_n';
UPDATE metrics SET name = 'slip_capacity' WHERE name = 'slip_capacity_n';
UPDATE metrics SET name = 'break_capacity' WHERE name = 'break_capacity_n';
UPDATE metrics SET name = 'growth_work' WHERE name = 'growth_work_j';
)sql",
    // 3 → 4: each start of a job is a row of its own (jobs.started_at stays the first start).
    // A version-3 database knew only each job's latest start: it becomes that job's attempt row
    // (host '' and pid 0: not recorded), ended as its state says ('unknown' for a job that was
    // re-queued; a running one is left open, and closed as 'killed' at the next start).
    R"sql(
CREATE TABLE job_attempts (
    job_id     INTEGER NOT NULL REFERENCES jobs(id),
    attempt    INTEGER NOT NULL,
    started_at REAL NOT NULL,
    ended_at   REAL,
    end_reason TEXT,
    host       TEXT NOT NULL,
    pid        INTEGER NOT NULL,
    PRIMARY KEY (job_id, attempt)
);
INSERT INTO job_attempts (job_id, attempt, started_at, ended_at, end_reason, host, pid)
SELECT id, attempts, started_at, finished_at,
       CASE state WHEN 'succeeded' THEN 'finished' WHEN 'failed' THEN 'finished'
                  WHEN 'cancelled' THEN 'cancelled' WHEN 'running' THEN NULL ELSE 'unknown' END,
       '', 0
FROM jobs WHERE started_at IS NOT NULL AND attempts > 0;
)sql",
    // 4 → 5: a job's warnings (issue 19), in the order its runner raised them; the codes are
    // documented in proto/rhizo/v1/jobs.proto (message Warning) and the README.
    R"sql(
CREATE TABLE IF NOT EXISTS job_warnings (
    job_id  INTEGER NOT NULL REFERENCES jobs(id),
    idx     INTEGER NOT NULL,
    code    TEXT NOT NULL,
    reason  TEXT NOT NULL DEFAULT '',
    message TEXT NOT NULL,
    value   REAL NOT NULL,
    limit_value REAL NOT NULL,
    unit    TEXT NOT NULL,
    PRIMARY KEY (job_id, idx)
);
CREATE INDEX IF NOT EXISTS job_warnings_by_code ON job_warnings(code);
)sql",
    // 5 → 6: whether the soil stopped each root (issue 15); rows stored before are 0 (not
    // recorded then).
    R"sql(
ALTER TABLE trajectories ADD COLUMN stopped_by_soil INTEGER NOT NULL DEFAULT 0;
)sql",
    // 6 → 7: owners and a study's labels (issue 19). A job records the user who submitted it
    // ('' = before owners, or a server without a token file); every submission records its
    // labels against each job of its graph — the ones it created and the ones it reused — so a
    // label finds the whole graph (jobs.labels_json and job_labels stay the creating
    // submission's). Rows from before: each job's own labels, as its own submission's.
    R"sql(
ALTER TABLE jobs ADD COLUMN owner TEXT NOT NULL DEFAULT '';
CREATE INDEX jobs_by_owner ON jobs(owner);
CREATE TABLE submission_labels (
    job_id     INTEGER NOT NULL REFERENCES jobs(id),
    key        TEXT NOT NULL,
    value      TEXT NOT NULL,
    submission INTEGER NOT NULL REFERENCES jobs(id),
    PRIMARY KEY (job_id, key, value, submission)
);
CREATE INDEX submission_labels_by_label ON submission_labels(key, value);
INSERT INTO submission_labels (job_id, key, value, submission)
SELECT job_id, key, value, job_id FROM job_labels;
)sql",
};

Status refused(const std::string& path, const std::string& why) {
    return {StatusCode::kFailedPrecondition,
            "refusing database " + path + ": " + why + "; the file was not modified"};
}

/// A database file shorter than its header says (or not a whole number of pages) was truncated:
/// SQLite's quick check misses a torn last page. Checked only when no write-ahead log holds
/// pages the file does not have yet (a killed server leaves one; SQLite recovers from it).
Status checkLength(const std::string& path) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec || size == 0) return Status::ok();  // a new database
    const auto wal = std::filesystem::file_size(path + "-wal", ec);
    if (!ec && wal > 0) return Status::ok();
    std::ifstream in(path, std::ios::binary);
    std::array<unsigned char, 100> h{};
    in.read(reinterpret_cast<char*>(h.data()), h.size());
    if (in.gcount() < static_cast<std::streamsize>(h.size())) {
        return refused(path, "truncated (" + std::to_string(size) + " bytes, less than a header)");
    }
    const auto be32 = [&h](std::size_t at) {
        return (std::uint32_t{h[at]} << 24) | (std::uint32_t{h[at + 1]} << 16) |
               (std::uint32_t{h[at + 2]} << 8) | std::uint32_t{h[at + 3]};
    };
    const std::uint64_t page = h[16] == 0 && h[17] == 1 ? 65536u : (h[16] << 8 | h[17]);
    if (page < 512 || (page & (page - 1)) != 0) return Status::ok();  // not SQLite: refused later
    if (size % page != 0) {
        return refused(path, "truncated (" + std::to_string(size) +
                                 " bytes: not a whole number of " + std::to_string(page) +
                                 "-byte pages)");
    }
    const bool headerSizeValid = be32(92) == be32(24);  // version-valid-for = change counter
    if (headerSizeValid && std::uint64_t{be32(28)} * page > size) {
        return refused(path, "truncated (" + std::to_string(size / page) + " of the " +
                                 std::to_string(be32(28)) + " pages its header counts)");
    }
    return Status::ok();
}

/// Reads the schema version without writing: 0 for an empty database.
Result<int> readVersion(Db& db) {
    auto check = db.prepare("PRAGMA quick_check");
    if (!check) return refused(db.path(), "not a SQLite database (" + db.errorMessage() + ")");
    if (!check->step() || check->columnText(0) != "ok") {
        std::string why = check->status().isOk() ? check->columnText(0) : db.errorMessage();
        std::replace(why.begin(), why.end(), '\n', ' ');  // one line for the log
        return refused(db.path(), "corrupt (integrity check: " + why + ")");
    }
    auto tables = db.prepare(
        "SELECT count(*), sum(name = 'schema_version') FROM sqlite_master "
        "WHERE type = 'table'");
    if (!tables || !tables->step()) return refused(db.path(), "unreadable: " + db.errorMessage());
    if (tables->columnInt(0) == 0) return 0;
    if (tables->columnInt(1) == 0) {
        return refused(db.path(), "not a rhizo database (no schema_version table)");
    }
    auto version = db.prepare("SELECT max(version) FROM schema_version");
    if (!version || !version->step()) return refused(db.path(), "no schema version recorded");
    return static_cast<int>(version->columnInt(0));
}

Status migrate(Db& db, int from) {
    Transaction tx(db);
    RHIZO_RETURN_IF_ERROR(tx.begun());
    RHIZO_RETURN_IF_ERROR(db.exec(kMigrations[static_cast<std::size_t>(from)]));
    auto bump = db.prepare("UPDATE schema_version SET version = ?");
    if (!bump) return bump.status();
    RHIZO_RETURN_IF_ERROR(bump->bind(1, static_cast<std::int64_t>(from + 1)).run());
    return tx.commit();
}

}  // namespace

int latestSchemaVersion() noexcept { return static_cast<int>(kMigrations.size()); }

Result<std::unique_ptr<Db>> openSchema(const std::string& path, int targetVersion) {
    RHIZO_RETURN_IF_ERROR(checkLength(path));
    auto db = Db::open(path);
    if (!db) return db.status();
    auto version = readVersion(**db);
    if (!version) return version.status();
    if (*version > latestSchemaVersion()) {
        return refused(path, "written by a newer rhizod (schema version " +
                                 std::to_string(*version) + ", this build knows up to " +
                                 std::to_string(latestSchemaVersion()) + "); upgrade rhizod");
    }
    RHIZO_RETURN_IF_ERROR(
        (*db)->exec("PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL; "
                    "PRAGMA foreign_keys = ON;"));
    for (int v = *version; v < targetVersion; ++v) RHIZO_RETURN_IF_ERROR(migrate(**db, v));
    return db;
}

}  // namespace rhizo::server
