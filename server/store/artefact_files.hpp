#pragma once
/// Artefact files beside the database, named by the FNV-1a 64 hash of their bytes. A file is
/// written to a temporary name, fsynced, renamed, and its directory fsynced before the row that
/// refers to it is committed: a row never points at a torn or missing file. Identical contents
/// share one file. Thread-safety: distinct files may be written concurrently.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/base/status.hpp"
#include "server/jobs/job_record.hpp"

namespace rhizo::server {

class ArtefactFiles {
  public:
    explicit ArtefactFiles(std::string directory) : dir_(std::move(directory)) {}
    /// Creates the directory if needed.
    Status prepare() const;
    /// Writes and syncs `bytes`; returns the row to record (jobId, role, step filled in).
    Result<Artefact> write(JobId job, const std::string& role, std::int64_t step,
                           std::span<const std::byte> bytes) const;
    Result<std::vector<std::byte>> read(const Artefact& artefact) const;
    const std::string& directory() const noexcept { return dir_; }

  private:
    std::string dir_;
};

std::string hexHash(std::span<const std::byte> bytes);

}  // namespace rhizo::server
