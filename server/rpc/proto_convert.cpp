#include "server/rpc/proto_convert.hpp"

#include <cmath>

#include "server/convert/spec_json.hpp"

namespace rhizo::server {

void toTimestamp(double unixSeconds, google::protobuf::Timestamp& out) {
    const double whole = std::floor(unixSeconds);
    out.set_seconds(static_cast<std::int64_t>(whole));
    out.set_nanos(static_cast<std::int32_t>((unixSeconds - whole) * 1e9));
}

double fromTimestamp(const google::protobuf::Timestamp& t) {
    return static_cast<double>(t.seconds()) + 1e-9 * t.nanos();
}

void toProto(const JobRecord& job, v1::Job& out) {
    out.set_id(formatJobId(job.id));
    out.set_kind(static_cast<v1::JobKind>(job.kind));
    out.set_state(static_cast<v1::JobState>(job.state));
    (void)fromJson(job.specJson, *out.mutable_spec(), "stored spec");
    out.set_spec_hash(job.specHash);
    for (const auto& [k, v] : job.labels) (*out.mutable_labels())[k] = v;
    for (JobId input : job.inputs) out.add_input_ids(formatJobId(input));
    if (job.parentId > 0) out.set_parent_id(formatJobId(job.parentId));
    toTimestamp(job.createdAt, *out.mutable_created_at());
    if (job.startedAt > 0) toTimestamp(job.startedAt, *out.mutable_started_at());
    if (job.finishedAt > 0) toTimestamp(job.finishedAt, *out.mutable_finished_at());
    out.set_error(job.error);
    out.set_seed(job.seed);
    out.set_model_version(job.modelVersion);
    out.set_threads(job.threads);
    out.set_attempts(job.attempts);
    for (const JobWarning& w : job.warnings) toProto(w, *out.add_warnings());
    out.set_owner(job.owner);
}

void toProto(const JobWarning& w, v1::Warning& out) {
    out.set_code(w.code);
    out.set_reason(w.reason);
    out.set_message(w.message);
    out.set_value(w.value);
    out.set_limit(w.limit);
    out.set_unit(w.unit);
}

void toProto(const ProgressSample& s, v1::Progress& out) {
    out.set_fraction(s.fraction);
    out.set_step(s.step);
    out.set_simulated_time_s(s.simulatedTime);
    out.set_eta_s(s.eta);
    for (const auto& [name, value] : s.values) (*out.mutable_values())[name] = value;
}

void toProto(const SeriesData& s, v1::Series& out) {
    out.set_name(s.name);
    out.set_x_name(s.xName);
    out.set_x_unit(s.xUnit);
    out.set_y_name(s.yName);
    out.set_y_unit(s.yUnit);
    for (const auto& [x, y] : s.points) {
        auto* p = out.add_points();
        p->set_x(x);
        p->set_y(y);
    }
}

void toProto(const TrajectoryData& t, v1::RootPolyline& out) {
    out.set_root(t.root);
    out.set_parent(t.parent);
    out.set_attach_node(t.attachNode);
    out.set_order(t.order);
    out.set_length_m(t.length);
    out.set_tortuosity(t.tortuosity);
    out.set_stopped_by_soil(t.stoppedBySoil);
    for (const auto& n : t.nodes) {
        auto* node = out.add_nodes();
        node->set_x_m(n[0]);
        node->set_y_m(n[1]);
        node->set_z_m(n[2]);
        node->set_radius_m(n[3]);
    }
}

}  // namespace rhizo::server
