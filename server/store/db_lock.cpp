#include "server/store/db_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace rhizo::server {

namespace {

/// The holder's text ("pid 123, serving 127.0.0.1:50051"), read from the lock file.
std::string holderOf(int fd) {
    char text[256] = {};
    const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
    std::string s = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : std::string();
    while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
    return s.empty() ? "a process that has not written its PID yet" : s;
}

}  // namespace

Result<std::unique_ptr<DbLock>> DbLock::acquire(const std::string& dbPath,
                                                const std::string& listen) {
    const std::string path = dbPath + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
        return Status(StatusCode::kFailedPrecondition,
                      "cannot open the lock file " + path + ": " + std::strerror(errno));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int error = errno;
        std::string why = error == EWOULDBLOCK
                              ? "is in use by another rhizod (" + holderOf(fd) +
                                    "): one writer per database; read it with "
                                    "sqlite3 -readonly, or stop that rhizod"
                              : std::string("cannot be locked: ") + std::strerror(error);
        ::close(fd);
        return Status(StatusCode::kFailedPrecondition,
                      "refusing database " + dbPath + ": it " + why + " (lock file " + path + ")");
    }
    std::unique_ptr<DbLock> lock(new DbLock(fd, path));
    lock->describe(listen);
    return lock;
}

void DbLock::describe(const std::string& listen) {
    const std::string text = "pid " + std::to_string(::getpid()) + ", serving " + listen + "\n";
    if (::ftruncate(fd_, 0) != 0) return;  // the lock holds without its text
    (void)!::pwrite(fd_, text.data(), text.size(), 0);
}

DbLock::~DbLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace rhizo::server
