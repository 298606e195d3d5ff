#pragma once
// What the failure tests read and damage on disk: the database (read-only: its integrity check,
// a job's artefact files, its attempt rows) and single files (truncated, one bit flipped), and a
// watch that stops at the first event a predicate accepts.
#include <sqlite3.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {

/// Rows of a read-only query with one optional text parameter, each row's columns as text.
inline std::vector<std::vector<std::string>> queryRows(const std::string& db, const char* sql,
                                                       const std::string& param = "") {
    std::vector<std::vector<std::string>> rows;
    sqlite3* h = nullptr;
    if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
        sqlite3_stmt* st = nullptr;
        if (sqlite3_prepare_v2(h, sql, -1, &st, nullptr) == SQLITE_OK) {
            if (!param.empty()) sqlite3_bind_text(st, 1, param.c_str(), -1, SQLITE_TRANSIENT);
            while (sqlite3_step(st) == SQLITE_ROW) {
                std::vector<std::string> row;
                for (int c = 0; c < sqlite3_column_count(st); ++c) {
                    const auto* t = sqlite3_column_text(st, c);
                    row.emplace_back(t ? reinterpret_cast<const char*>(t) : "");
                }
                rows.push_back(std::move(row));
            }
        }
        sqlite3_finalize(st);
    }
    sqlite3_close(h);
    return rows;
}

/// SQLite's full integrity check of the database: "ok" when sound.
inline std::string integrityCheck(const std::string& db) {
    std::string out;
    for (const auto& row : queryRows(db, "PRAGMA integrity_check")) out += row.at(0);
    return out;
}

/// The file of a job's latest artefact of `role` ("" when none), in the default artefact
/// directory beside the database.
inline std::string artefactPath(const std::string& db, const std::string& id,
                                const std::string& role) {
    const auto rows = queryRows(db,
                                ("SELECT file FROM artefacts WHERE job_id = ? AND role = '" + role +
                                 "' ORDER BY step DESC, id DESC LIMIT 1")
                                    .c_str(),
                                numericId(id));
    return rows.empty() ? "" : db + ".artefacts/" + rows[0][0];
}

inline std::string fileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Flips bit `bit` of byte `offset` of a file in place.
inline void flipBit(const std::string& path, std::size_t offset, int bit = 0) {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(static_cast<std::streamoff>(offset));
    char c = 0;
    f.get(c);
    c = static_cast<char>(c ^ (1 << bit));
    f.seekp(static_cast<std::streamoff>(offset));
    f.put(c);
}

/// A job's attempt rows: attempt, end_reason (NULL as ""), ended (1/0).
inline std::vector<std::vector<std::string>> attemptRows(const std::string& db,
                                                         const std::string& id) {
    return queryRows(db,
                     "SELECT attempt, coalesce(end_reason, ''), ended_at IS NOT NULL FROM "
                     "job_attempts WHERE job_id = ? ORDER BY attempt",
                     numericId(id));
}

/// Watches `id` until `accept(event)` or the stream ends (bounded by `seconds`); true if accepted.
inline bool watchUntil(Client& c, const std::string& id,
                       const std::function<bool(const v1::JobEvent&)>& accept,
                       double seconds = 60.0) {
    v1::WatchJobRequest req;
    req.set_id(id);
    auto ctx = c.context(seconds);
    auto reader = c.stub().WatchJob(ctx.get(), req);
    v1::JobEvent e;
    bool accepted = false;
    while (!accepted && reader->Read(&e)) accepted = accept(e);
    if (accepted) ctx->TryCancel();
    (void)reader->Finish();
    return accepted;
}

/// Polls `done` every 5 ms for at most `seconds`.
inline bool waitFor(const std::function<bool()>& done, double seconds = 60.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        if (done()) return true;
        ::usleep(5000);
    }
    return done();
}

/// A growth of the restart tests' root in the specimen job `specimen` (named by id).
inline v1::JobSpec growthOfJob(const std::string& specimen) {
    return parseSpec(R"({"growth": {"specimen": {"job_id": ")" + specimen +
                     R"("}, "roots": [{"diameter_m": 0.003, "total_length_m": 0.006, )"
                     R"("elongation_rate_m_per_s": 0.1, "expansion": {"max_strain_per_step": )"
                     R"(2e-5}}]}})");
}

}  // namespace rhizo::server::testing
