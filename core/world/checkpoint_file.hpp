#pragma once
/// Checkpoints as files: `World::saveCheckpoint` bytes written atomically to a path and read back.
///
/// Writing goes to a temporary file beside the target (`<path>.tmp.<pid>`), which is flushed to
/// disk (fsync) and then renamed over the target, and the directory is fsynced: a reader sees the
/// old file or the complete new one, never a torn one, even across a crash. Errors name the path
/// and the system's reason: kNotFound (no such file or directory), kResourceExhausted (disk full
/// or quota), kFailedPrecondition (any other I/O failure: permissions, read-only file system);
/// a file whose contents are not a valid checkpoint is kDataLoss, as from `loadCheckpoint`.
/// Thread-safety: the world is only read; distinct paths may be written concurrently.

#include <cstddef>
#include <string>
#include <vector>

#include "core/base/status.hpp"
#include "core/world/world.hpp"

namespace rhizo {

/// Writes `bytes` (any saved state: a world's, a grower's) to `path` atomically, as above.
Status writeCheckpointBytes(const std::vector<std::byte>& bytes, const std::string& path);

/// Reads back what writeCheckpointBytes wrote; errors as above (the contents are not checked).
Result<std::vector<std::byte>> readCheckpointBytes(const std::string& path);

/// Saves `world` to `path`, replacing any file there only once the new one is complete.
template <int D>
Status writeCheckpointFile(const World<D>& world, const std::string& path);

/// Restores a world saved by `writeCheckpointFile`, with an execution arena of `threads`.
template <int D>
Result<World<D>> readCheckpointFile(const std::string& path, int threads = 1);

}  // namespace rhizo
