#include "core/world/checkpoint_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace rhizo {

namespace {

/// A Status for a failed system call on `path`, from errno.
Status ioError(const std::string& what, const std::string& path, int err) {
    std::string message = what + " " + path + ": " + std::strerror(err);
    if (err == ENOENT) return {StatusCode::kNotFound, std::move(message)};
    if (err == ENOSPC || err == EDQUOT) return {StatusCode::kResourceExhausted, std::move(message)};
    return failedPrecondition(std::move(message));
}

/// Closes a descriptor on every path out of a function.
class Fd {
  public:
    explicit Fd(int fd) noexcept : fd_(fd) {}
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    ~Fd() {
        if (fd_ >= 0) ::close(fd_);
    }
    int get() const noexcept { return fd_; }
    /// Closes now and reports the error close() may carry (deferred write errors on NFS).
    int release() noexcept {
        const int rc = ::close(fd_);
        fd_ = -1;
        return rc;
    }

  private:
    int fd_;
};

Status writeAll(int fd, const std::byte* data, std::size_t size, const std::string& path) {
    while (size > 0) {
        const ssize_t n = ::write(fd, data, size);
        if (n < 0) {
            if (errno == EINTR) continue;
            return ioError("cannot write checkpoint file", path, errno);
        }
        data += n;
        size -= static_cast<std::size_t>(n);
    }
    return Status::ok();
}

std::string directoryOf(const std::string& path) {
    const std::size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

Status writeCheckpointBytes(const std::vector<std::byte>& bytes, const std::string& path) {
    const std::string temp = path + ".tmp." + std::to_string(::getpid());
    {
        Fd fd(::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
        if (fd.get() < 0) return ioError("cannot create checkpoint file", temp, errno);
        Status written = writeAll(fd.get(), bytes.data(), bytes.size(), temp);
        if (written && ::fsync(fd.get()) != 0) {
            written = ioError("cannot flush checkpoint file", temp, errno);
        }
        if (written && fd.release() != 0) {
            written = ioError("cannot close checkpoint file", temp, errno);
        }
        if (!written) {
            ::unlink(temp.c_str());
            return written;
        }
    }
    if (::rename(temp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        ::unlink(temp.c_str());
        return ioError("cannot rename " + temp + " to checkpoint file", path, err);
    }
    // The rename is durable once the directory entry is on disk.
    const std::string dir = directoryOf(path);
    Fd dirFd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
    if (dirFd.get() < 0 || ::fsync(dirFd.get()) != 0) {
        return ioError("cannot flush the directory of checkpoint file", path, errno);
    }
    return Status::ok();
}

Result<std::vector<std::byte>> readCheckpointBytes(const std::string& path) {
    Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0) return ioError("cannot open checkpoint file", path, errno);
    struct stat info {};
    if (::fstat(fd.get(), &info) != 0) return ioError("cannot stat checkpoint file", path, errno);
    if (!S_ISREG(info.st_mode)) {
        return failedPrecondition("checkpoint file " + path + " is not a regular file");
    }
    std::vector<std::byte> bytes(static_cast<std::size_t>(info.st_size));
    std::size_t at = 0;
    while (at < bytes.size()) {
        const ssize_t n = ::read(fd.get(), bytes.data() + at, bytes.size() - at);
        if (n < 0) {
            if (errno == EINTR) continue;
            return ioError("cannot read checkpoint file", path, errno);
        }
        if (n == 0) break;  // shrank while reading: the loader reports the truncation
        at += static_cast<std::size_t>(n);
    }
    bytes.resize(at);
    return bytes;
}

template <int D>
Status writeCheckpointFile(const World<D>& world, const std::string& path) {
    return writeCheckpointBytes(world.saveCheckpoint(), path);
}

template <int D>
Result<World<D>> readCheckpointFile(const std::string& path, int threads) {
    Result<std::vector<std::byte>> bytes = readCheckpointBytes(path);
    if (!bytes) return bytes.status();
    Result<World<D>> world = World<D>::loadCheckpoint(*bytes, threads);
    if (!world) {
        return Status(world.status().code(),
                      "checkpoint file " + path + ": " + world.status().message());
    }
    return world;
}

template Status writeCheckpointFile<2>(const World<2>&, const std::string&);
template Status writeCheckpointFile<3>(const World<3>&, const std::string&);
template Result<World<2>> readCheckpointFile<2>(const std::string&, int);
template Result<World<3>> readCheckpointFile<3>(const std::string&, int);

}  // namespace rhizo
