#include "server/store/sqlite.hpp"

#include <cerrno>

namespace rhizo::server {

namespace {

/// A full disk (or a file-size limit) is a resource that ran out, not an internal error: the
/// executor re-queues the job that met it (server/jobs/executor.hpp).
/// (A write that crosses a file-size limit is SQLITE_FULL, one that starts past it an I/O error
/// whose system error is EFBIG.)
StatusCode codeOf(sqlite3* db, int rc) noexcept {
    const int e = sqlite3_system_errno(db);
    const bool full = (rc & 0xff) == SQLITE_FULL ||
                      ((rc & 0xff) == SQLITE_IOERR && (e == ENOSPC || e == EFBIG || e == EDQUOT));
    return full ? StatusCode::kResourceExhausted : StatusCode::kInternal;
}

}  // namespace

Statement& Statement::bind(int index, std::int64_t value) {
    sqlite3_bind_int64(stmt_, index, value);
    return *this;
}
Statement& Statement::bind(int index, double value) {
    sqlite3_bind_double(stmt_, index, value);
    return *this;
}
Statement& Statement::bind(int index, std::string_view value) {
    sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
    return *this;
}
Statement& Statement::bindNull(int index) {
    sqlite3_bind_null(stmt_, index);
    return *this;
}
Statement& Statement::bindBlob(int index, const void* data, std::size_t size) {
    sqlite3_bind_blob(stmt_, index, data, static_cast<int>(size), SQLITE_TRANSIENT);
    return *this;
}

bool Statement::step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) {
        status_ = {codeOf(sqlite3_db_handle(stmt_), rc), "sqlite: " + db_->errorMessage() +
                                                             " (database " + db_->path() +
                                                             ") in: " + sqlite3_sql(stmt_)};
    }
    return false;
}

Status Statement::run() {
    while (step()) {
    }
    return status_;
}

std::int64_t Statement::columnInt(int column) const { return sqlite3_column_int64(stmt_, column); }
double Statement::columnDouble(int column) const { return sqlite3_column_double(stmt_, column); }
std::string Statement::columnText(int column) const {
    const auto* text = sqlite3_column_text(stmt_, column);
    return text ? std::string(reinterpret_cast<const char*>(text)) : std::string();
}
bool Statement::columnIsNull(int column) const {
    return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

Result<std::unique_ptr<Db>> Db::open(const std::string& path, bool readOnly) {
    sqlite3* handle = nullptr;
    const int flags = readOnly
                          ? SQLITE_OPEN_READONLY
                          : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX);
    const int rc = sqlite3_open_v2(path.c_str(), &handle, flags, nullptr);
    if (rc != SQLITE_OK) {
        std::string why = handle ? sqlite3_errmsg(handle) : sqlite3_errstr(rc);
        sqlite3_close(handle);
        return Status(StatusCode::kFailedPrecondition, "cannot open database " + path + ": " + why);
    }
    sqlite3_busy_timeout(handle, 5000);
    return std::unique_ptr<Db>(new Db(handle, path));
}

Db::~Db() {
    for (auto& [sql, stmt] : cache_) sqlite3_finalize(stmt);
    sqlite3_close(db_);
}

Result<Statement> Db::prepare(const char* sql) {
    auto it = cache_.find(sql);
    if (it == cache_.end()) {
        sqlite3_stmt* stmt = nullptr;
        if (sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, &stmt, nullptr) !=
            SQLITE_OK) {
            return Status(StatusCode::kInternal,
                          "sqlite: " + errorMessage() + " preparing: " + std::string(sql));
        }
        it = cache_.emplace(sql, stmt).first;
    }
    sqlite3_reset(it->second);
    sqlite3_clear_bindings(it->second);
    return Statement(*this, it->second);
}

Status Db::exec(const char* sql) {
    char* error = nullptr;
    if (const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &error); rc != SQLITE_OK) {
        std::string why = error ? error : errorMessage();
        sqlite3_free(error);
        return {codeOf(db_, rc), "sqlite: " + why + " (database " + path_ + ")"};
    }
    return Status::ok();
}

Transaction::Transaction(Db& db) : db_(db), begun_(db.exec("BEGIN IMMEDIATE")) {}

Transaction::~Transaction() {
    if (!done_ && begun_.isOk()) (void)db_.exec("ROLLBACK");
}

Status Transaction::commit() {
    RHIZO_RETURN_IF_ERROR(begun_);
    Status s = db_.exec("COMMIT");
    if (s.isOk()) done_ = true;
    return s;
}

}  // namespace rhizo::server
