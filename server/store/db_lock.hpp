#pragma once
/// One writer per database: an exclusive advisory lock (flock) on "<db>.lock" beside the SQLite
/// file, holding the holder's PID and listen address. The kernel releases it when the process
/// dies (even by kill -9), so it is never left stuck; the file itself stays (an unlocked file is
/// stale text, never a reason to refuse). Read-only readers (sqlite3 -readonly) do not take it.
/// Thread-safety: one owner; `describe` may be called once the lock is held.

#include <memory>
#include <string>

#include "core/base/status.hpp"

namespace rhizo::server {

class DbLock {
  public:
    /// Takes the lock of `dbPath` without waiting. Held by another process (or another server
    /// in this one) → kFailedPrecondition naming the holder's PID and address.
    static Result<std::unique_ptr<DbLock>> acquire(const std::string& dbPath,
                                                   const std::string& listen);
    ~DbLock();
    DbLock(const DbLock&) = delete;
    DbLock& operator=(const DbLock&) = delete;
    /// Rewrites the holder's text (e.g. once the real port is known).
    void describe(const std::string& listen);
    const std::string& path() const noexcept { return path_; }

  private:
    DbLock(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
    int fd_ = -1;
    std::string path_;
};

}  // namespace rhizo::server
