#pragma once
/// A thin RAII layer over SQLite: a connection and prepared statements, nothing else. Every SQL
/// text is a compile-time constant; values go through `bind`, never into the text. Errors are
/// values (Status) naming the statement and SQLite's message. Thread-safety: a Db is used by one
/// thread at a time (JobStore serialises access with its mutex).

#include <sqlite3.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "core/base/status.hpp"

namespace rhizo::server {

class Db;

/// A prepared statement, reset and cleared on each use. Bind indices start at 1.
class Statement {
  public:
    Statement(Db& db, sqlite3_stmt* stmt) : db_(&db), stmt_(stmt) {}
    Statement(Statement&& other) noexcept
        : db_(other.db_), stmt_(std::exchange(other.stmt_, nullptr)), status_(other.status_) {}
    Statement& operator=(Statement&&) = delete;
    Statement(const Statement&) = delete;
    /// Resets the statement, so that no read snapshot outlives its use.
    ~Statement() {
        if (stmt_) sqlite3_reset(stmt_);
    }

    Statement& bind(int index, std::int64_t value);
    Statement& bind(int index, double value);
    Statement& bind(int index, std::string_view value);
    Statement& bindNull(int index);
    Statement& bindBlob(int index, const void* data, std::size_t size);
    /// Next row: true with a row, false when done; an error sets `status()`.
    bool step();
    /// Runs to completion (INSERT/UPDATE/DELETE); returns the first error.
    Status run();
    const Status& status() const noexcept { return status_; }

    std::int64_t columnInt(int column) const;
    double columnDouble(int column) const;
    std::string columnText(int column) const;
    bool columnIsNull(int column) const;

  private:
    Db* db_;
    sqlite3_stmt* stmt_;
    Status status_;
};

class Db {
  public:
    /// Opens an existing or new database file (no schema work; see migrations.hpp).
    static Result<std::unique_ptr<Db>> open(const std::string& path, bool readOnly = false);
    ~Db();
    Db(const Db&) = delete;
    Db& operator=(const Db&) = delete;

    /// A cached prepared statement for `sql` (a string literal), reset for a new use.
    Result<Statement> prepare(const char* sql);
    /// Runs SQL without parameters (pragmas, schema); multiple statements allowed.
    Status exec(const char* sql);
    std::int64_t lastInsertId() const { return sqlite3_last_insert_rowid(db_); }
    std::string errorMessage() const { return sqlite3_errmsg(db_); }
    const std::string& path() const noexcept { return path_; }

  private:
    Db(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
    sqlite3* db_;
    std::string path_;
    std::map<const char*, sqlite3_stmt*> cache_;
};

/// BEGIN IMMEDIATE … COMMIT, rolled back unless `commit()` succeeded.
class Transaction {
  public:
    explicit Transaction(Db& db);
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    const Status& begun() const noexcept { return begun_; }
    Status commit();

  private:
    Db& db_;
    Status begun_;
    bool done_ = false;
};

}  // namespace rhizo::server
