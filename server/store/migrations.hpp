#pragma once
/// The schema of the results database and its migrations (the README's "Service" section
/// documents every table). `openSchema` refuses a file that is not a SQLite database, is
/// shorter than its header says (truncated), fails its integrity check, is not a rhizo
/// database, or was written by a newer schema version — without writing to it. Otherwise it
/// switches to WAL and applies the missing migrations, each in its own transaction together with
/// the new version number.

#include <memory>
#include <string>

#include "core/base/status.hpp"
#include "server/store/sqlite.hpp"

namespace rhizo::server {

/// The schema version this build writes.
int latestSchemaVersion() noexcept;

/// Opens `path` and brings its schema to `targetVersion` (tests migrate step by step).
Result<std::unique_ptr<Db>> openSchema(const std::string& path,
                                       int targetVersion = latestSchemaVersion());

}  // namespace rhizo::server
