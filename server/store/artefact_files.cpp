#include "server/store/artefact_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "core/base/hasher.hpp"

namespace rhizo::server {

namespace {

/// A full disk or a file-size limit (ulimit -f) is kResourceExhausted: the executor re-queues
/// the job that met it (server/jobs/executor.hpp).
Status ioError(const std::string& what, const std::string& path) {
    const int e = errno;
    const bool full = e == ENOSPC || e == EFBIG || e == EDQUOT;
    return {full ? StatusCode::kResourceExhausted : StatusCode::kFailedPrecondition,
            what + " " + path + ": " + std::strerror(e)};
}

Status syncDirectory(const std::string& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd < 0) return ioError("cannot open directory", dir);
    const int rc = ::fsync(fd);
    ::close(fd);
    return rc == 0 ? Status::ok() : ioError("cannot sync directory", dir);
}

Status writeAll(int fd, std::span<const std::byte> bytes, const std::string& path) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return ioError("cannot write", path);
        done += static_cast<std::size_t>(n);
    }
    return ::fsync(fd) == 0 ? Status::ok() : ioError("cannot sync", path);
}

}  // namespace

std::string hexHash(std::span<const std::byte> bytes) {
    Hasher h;
    h.bytes(bytes.data(), bytes.size());
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h.digest()));
    return text;
}

Status ArtefactFiles::prepare() const {
    if (::mkdir(dir_.c_str(), 0755) != 0 && errno != EEXIST) {
        return ioError("cannot create artefact directory", dir_);
    }
    return Status::ok();
}

Result<Artefact> ArtefactFiles::write(JobId job, const std::string& role, std::int64_t step,
                                      std::span<const std::byte> bytes) const {
    static std::atomic<unsigned> counter{0};
    Artefact a{job, role, step, hexHash(bytes), "", static_cast<std::int64_t>(bytes.size())};
    a.file = a.hash + "." + role;
    const std::string path = dir_ + "/" + a.file;
    const std::string tmp =
        path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) return ioError("cannot create", tmp);
    Status s = writeAll(fd, bytes, tmp);
    ::close(fd);
    if (s && ::rename(tmp.c_str(), path.c_str()) != 0) s = ioError("cannot rename", tmp);
    if (!s) {
        ::unlink(tmp.c_str());
        return s;
    }
    RHIZO_RETURN_IF_ERROR(syncDirectory(dir_));
    return a;
}

Result<std::vector<std::byte>> ArtefactFiles::read(const Artefact& a) const {
    const std::string path = dir_ + "/" + a.file;
    std::ifstream in(path, std::ios::binary);
    if (!in) return Status(StatusCode::kNotFound, "artefact " + path + " is missing");
    std::vector<std::byte> bytes(static_cast<std::size_t>(a.bytes));
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    const auto got = in.gcount();
    if (got != static_cast<std::streamsize>(bytes.size()) || in.peek() != EOF) {
        return Status(StatusCode::kDataLoss, "artefact " + path + " is " +
                                                 (in.eof() ? "truncated" : "longer than recorded") +
                                                 " (the database recorded " +
                                                 std::to_string(a.bytes) + " bytes)");
    }
    if (const std::string hash = hexHash(bytes); hash != a.hash) {
        return Status(StatusCode::kDataLoss, "artefact " + path + " does not match its hash (" +
                                                 hash + ", recorded " + a.hash + ")");
    }
    return bytes;
}

}  // namespace rhizo::server
