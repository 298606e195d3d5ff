#pragma once
/// The lines `rhizo watch` prints: an event as one JSON line, a progress sample as text, a
/// job's progress bar and a sweep's children rolled up into one bar. Thread-safety: pure
/// functions.

#include <string>

#include "client/cli/watch_board.hpp"
#include "rhizo/v1/service.pb.h"

namespace rhizo::cli {

/// {"job_id": id, <the event's field>: ...} on one line (protobuf JSON, proto field names).
std::string eventLine(const std::string& id, const v1::JobEvent& e);

/// "45.2%  step 1200  t = 0.012 s  eta 1m05s  root_length_m = 0.0031".
std::string progressText(const WatchedJob& j);

/// "j-3 GROWTH   [##########..............]  45.2%  step ...", or its state before any progress.
std::string barLine(const WatchedJob& j, const std::string& indent);

/// "  children [####....] 3/10 succeeded, 2 running, 5 queued"; "" for no children.
std::string childrenLine(const ChildCounts& c);

}  // namespace rhizo::cli
