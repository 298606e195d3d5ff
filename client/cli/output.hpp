#pragma once
/// How the CLI prints what it reads: `--output table|json|csv` of every read command. json is the
/// protobuf JSON of the response (field names as in the .proto); csv has one header row and never
/// mixes two tables; table is aligned text for a terminal. Times are UTC ISO-8601.
/// Thread-safety: pure functions (the printing ones write to stdout).

#include <google/protobuf/message.h>
#include <google/protobuf/timestamp.pb.h>

#include <string>

#include "rhizo/v1/service.pb.h"

namespace rhizo::cli {

enum class Format { kTable, kJson, kCsv };

/// Parses "table", "json" or "csv"; false for anything else.
bool parseFormat(const std::string& text, Format* out);

/// The protobuf JSON of `m` (proto field names, indented).
std::string toJson(const google::protobuf::Message& m);

/// `t` as UTC ISO-8601 ("2024-05-01T12:00:00Z"), or "" when unset.
std::string isoTime(const google::protobuf::Timestamp& t);

/// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& text);

/// "k1=v1,k2=v2" in key order.
std::string labelsText(const google::protobuf::Map<std::string, std::string>& labels);

void printJob(const v1::Job& job, Format f);
void printJobs(const v1::ListJobsResponse& jobs, Format f);
void printResult(const v1::JobResult& result, Format f);
/// Every series as a table of its own (table, json); csv takes exactly one series.
void printSeries(const v1::GetSeriesResponse& series, Format f);
void printTrajectory(const v1::GetTrajectoryResponse& roots, Format f);

}  // namespace rhizo::cli
