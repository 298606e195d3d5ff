#pragma once
/// Server records → rhizo.v1 messages (the only place that knows both). Thread-safety: pure.

#include "rhizo/v1/jobs.pb.h"
#include "server/jobs/job_record.hpp"
#include "server/jobs/progress_bus.hpp"

namespace rhizo::server {

void toProto(const JobRecord& job, v1::Job& out);
void toProto(const ProgressSample& sample, v1::Progress& out);
void toProto(const JobWarning& warning, v1::Warning& out);
void toProto(const SeriesData& series, v1::Series& out);
void toProto(const TrajectoryData& trajectory, v1::RootPolyline& out);
void toTimestamp(double unixSeconds, google::protobuf::Timestamp& out);
double fromTimestamp(const google::protobuf::Timestamp& t);

}  // namespace rhizo::server
