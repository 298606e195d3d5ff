#pragma once
/// The specs `rhizo spec example KIND` prints: one small valid spec per kind (specimen, growth,
/// pullout, shear, sweep), quick enough to try on a laptop, and the shipped studies — every
/// `*.json` in the studies folder ($RHIZO_STUDIES_DIR, else the source tree's tests/studies/),
/// named by their file's stem. The CLI test dry-runs every one against a real server.
/// Thread-safety: pure functions (the studies folder is read on each call).

#include <string>
#include <vector>

namespace rhizo::cli {

struct SpecExample {
    std::string name;     ///< "growth", or a study's file stem
    std::string summary;  ///< one line: what it runs
    std::string json;     ///< a rhizo.v1.JobSpec in protobuf's JSON mapping
};

/// The kinds' examples, then the studies (in file-name order).
std::vector<SpecExample> specExamples();

/// The folder the studies are read from.
std::string studiesDir();

}  // namespace rhizo::cli
