#pragma once
/// Reading a job spec file (JSON of rhizo.v1.JobSpec) with errors a new user can act on: why the
/// file cannot be read (the errno text), where a JSON syntax error is (line and column), and for
/// a misspelt field the nearest field of the message at that path ("did you mean diameter_m?").
/// `//` and `/* */` comments are skipped (`rhizo spec example` comments every field so).

#include <string>

#include "rhizo/v1/jobs.pb.h"

namespace rhizo::cli {

/// Reads `file` ("-": standard input) into `spec`; false with `*error` ("spec.json:3:14: ...")
/// when it cannot.
bool readSpecFile(const std::string& file, v1::JobSpec* spec, std::string* error);

/// Parses `text` (from `file`, for messages) into `spec`; false with `*error` when it cannot.
bool parseSpec(const std::string& text, const std::string& file, v1::JobSpec* spec,
               std::string* error);

}  // namespace rhizo::cli
