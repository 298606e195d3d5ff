// Results (metrics, series, trajectories, warnings) and artefact rows of the JobStore.
#include "server/store/job_store.hpp"

namespace rhizo::server {

Status JobStore::finish(JobId id, const JobOutput& output, JobState state, const std::string& error,
                        double now) {
    std::lock_guard lock(mutex_);
    Transaction tx(*db_);
    RHIZO_RETURN_IF_ERROR(tx.begun());
    RHIZO_RETURN_IF_ERROR(writeOutput(id, output));
    RHIZO_RETURN_IF_ERROR(setState(id, state, error, now));
    return tx.commit();
}

Status JobStore::writeOutput(JobId id, const JobOutput& output) {
    for (const Metric& m : output.metrics) {
        auto ins = db_->prepare(
            "INSERT OR REPLACE INTO metrics (job_id, name, value, unit) VALUES (?, ?, ?, ?)");
        if (!ins) return ins.status();
        RHIZO_RETURN_IF_ERROR(
            ins->bind(1, id).bind(2, m.name).bind(3, m.value).bind(4, m.unit).run());
    }
    for (const SeriesData& s : output.series) RHIZO_RETURN_IF_ERROR(writeSeries(id, s));
    for (const TrajectoryData& t : output.trajectories)
        RHIZO_RETURN_IF_ERROR(writeTrajectory(id, t));
    for (const Artefact& a : output.artefacts) RHIZO_RETURN_IF_ERROR(insertArtefact(a, 0.0));
    RHIZO_RETURN_IF_ERROR(writeWarnings(id, output.warnings));
    auto mode = db_->prepare("UPDATE jobs SET failure_mode = ? WHERE id = ?");
    if (!mode) return mode.status();
    return mode->bind(1, output.failureMode).bind(2, id).run();
}

Status JobStore::writeWarnings(JobId id, const std::vector<JobWarning>& warnings) {
    for (std::size_t k = 0; k < warnings.size(); ++k) {
        const JobWarning& w = warnings[k];
        auto ins = db_->prepare(
            "INSERT OR REPLACE INTO job_warnings (job_id, idx, code, reason, message, value, "
            "limit_value, unit) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
        if (!ins) return ins.status();
        RHIZO_RETURN_IF_ERROR(ins->bind(1, id)
                                  .bind(2, static_cast<std::int64_t>(k))
                                  .bind(3, w.code)
                                  .bind(4, w.reason)
                                  .bind(5, w.message)
                                  .bind(6, w.value)
                                  .bind(7, w.limit)
                                  .bind(8, w.unit)
                                  .run());
    }
    return Status::ok();
}

std::vector<JobWarning> JobStore::readWarnings(JobId id) {
    std::vector<JobWarning> out;
    auto q = db_->prepare(
        "SELECT code, reason, message, value, limit_value, unit FROM job_warnings "
        "WHERE job_id = ? ORDER BY idx");
    if (!q) return out;
    q->bind(1, id);
    while (q->step()) {
        out.push_back({q->columnText(0), q->columnText(1), q->columnText(2), q->columnDouble(3),
                       q->columnDouble(4), q->columnText(5)});
    }
    return out;
}

Status JobStore::writeSeries(JobId id, const SeriesData& s) {
    auto head = db_->prepare(
        "INSERT OR REPLACE INTO series (job_id, name, x_name, x_unit, "
        "y_name, y_unit) VALUES (?, ?, ?, ?, ?, ?)");
    if (!head) return head.status();
    RHIZO_RETURN_IF_ERROR(head->bind(1, id)
                              .bind(2, s.name)
                              .bind(3, s.xName)
                              .bind(4, s.xUnit)
                              .bind(5, s.yName)
                              .bind(6, s.yUnit)
                              .run());
    for (std::size_t k = 0; k < s.points.size(); ++k) {
        auto p = db_->prepare(
            "INSERT OR REPLACE INTO series_points (job_id, series, idx, x, y) "
            "VALUES (?, ?, ?, ?, ?)");
        if (!p) return p.status();
        RHIZO_RETURN_IF_ERROR(p->bind(1, id)
                                  .bind(2, s.name)
                                  .bind(3, static_cast<std::int64_t>(k))
                                  .bind(4, s.points[k].first)
                                  .bind(5, s.points[k].second)
                                  .run());
    }
    return Status::ok();
}

Status JobStore::writeTrajectory(JobId id, const TrajectoryData& t) {
    auto head = db_->prepare(
        "INSERT OR REPLACE INTO trajectories (job_id, root, parent, "
        "attach_node, branch_order, length_m, tortuosity, stopped_by_soil) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    if (!head) return head.status();
    RHIZO_RETURN_IF_ERROR(head->bind(1, id)
                              .bind(2, std::int64_t{t.root})
                              .bind(3, std::int64_t{t.parent})
                              .bind(4, std::int64_t{t.attachNode})
                              .bind(5, std::int64_t{t.order})
                              .bind(6, t.length)
                              .bind(7, t.tortuosity)
                              .bind(8, std::int64_t{t.stoppedBySoil ? 1 : 0})
                              .run());
    for (std::size_t k = 0; k < t.nodes.size(); ++k) {
        auto n = db_->prepare(
            "INSERT OR REPLACE INTO trajectory_nodes (job_id, root, idx, x_m, "
            "y_m, z_m, radius_m) VALUES (?, ?, ?, ?, ?, ?, ?)");
        if (!n) return n.status();
        const auto& node = t.nodes[k];
        RHIZO_RETURN_IF_ERROR(n->bind(1, id)
                                  .bind(2, std::int64_t{t.root})
                                  .bind(3, static_cast<std::int64_t>(k))
                                  .bind(4, node[0])
                                  .bind(5, node[1])
                                  .bind(6, node[2])
                                  .bind(7, node[3])
                                  .run());
    }
    return Status::ok();
}

Status JobStore::insertArtefact(const Artefact& a, double now) {
    auto ins = db_->prepare(
        "INSERT INTO artefacts (job_id, role, step, hash, file, bytes, "
        "created_at) VALUES (?, ?, ?, ?, ?, ?, ?)");
    if (!ins) return ins.status();
    return ins->bind(1, a.jobId)
        .bind(2, a.role)
        .bind(3, a.step)
        .bind(4, a.hash)
        .bind(5, a.file)
        .bind(6, a.bytes)
        .bind(7, now)
        .run();
}

Status JobStore::addArtefacts(const std::vector<Artefact>& artefacts, double now) {
    std::lock_guard lock(mutex_);
    Transaction tx(*db_);
    RHIZO_RETURN_IF_ERROR(tx.begun());
    for (const Artefact& a : artefacts) RHIZO_RETURN_IF_ERROR(insertArtefact(a, now));
    return tx.commit();
}

std::optional<Artefact> JobStore::latestArtefact(JobId id, const std::string& role) {
    std::lock_guard lock(mutex_);
    auto q = db_->prepare(
        "SELECT job_id, role, step, hash, file, bytes FROM artefacts "
        "WHERE job_id = ? AND role = ? ORDER BY step DESC, id DESC LIMIT 1");
    if (!q) return std::nullopt;
    q->bind(1, id).bind(2, role);
    if (!q->step()) return std::nullopt;
    return Artefact{q->columnInt(0),  q->columnText(1), q->columnInt(2),
                    q->columnText(3), q->columnText(4), q->columnInt(5)};
}

std::vector<Metric> JobStore::metrics(JobId id) {
    std::lock_guard lock(mutex_);
    std::vector<Metric> out;
    auto q = db_->prepare("SELECT name, value, unit FROM metrics WHERE job_id = ? ORDER BY name");
    if (!q) return out;
    q->bind(1, id);
    while (q->step()) out.push_back({q->columnText(0), q->columnDouble(1), q->columnText(2)});
    return out;
}

std::string JobStore::failureMode(JobId id) {
    std::lock_guard lock(mutex_);
    auto q = db_->prepare("SELECT failure_mode FROM jobs WHERE id = ?");
    if (!q) return {};
    q->bind(1, id);
    return q->step() ? q->columnText(0) : std::string();
}

std::vector<SeriesData> JobStore::series(JobId id, const std::string& name) {
    std::lock_guard lock(mutex_);
    std::vector<SeriesData> out;
    auto q = db_->prepare(
        "SELECT name, x_name, x_unit, y_name, y_unit FROM series WHERE "
        "job_id = ?1 AND (?2 = '' OR name = ?2) ORDER BY name");
    if (!q) return out;
    q->bind(1, id).bind(2, name);
    while (q->step()) {
        out.push_back({q->columnText(0),
                       q->columnText(1),
                       q->columnText(2),
                       q->columnText(3),
                       q->columnText(4),
                       {}});
    }
    for (SeriesData& s : out) {
        auto p = db_->prepare(
            "SELECT x, y FROM series_points WHERE job_id = ? AND series = ? "
            "ORDER BY idx");
        if (!p) break;
        p->bind(1, id).bind(2, s.name);
        while (p->step()) s.points.emplace_back(p->columnDouble(0), p->columnDouble(1));
    }
    return out;
}

std::vector<TrajectoryData> JobStore::trajectories(JobId id) {
    std::lock_guard lock(mutex_);
    std::vector<TrajectoryData> out;
    auto q = db_->prepare(
        "SELECT root, parent, attach_node, branch_order, length_m, tortuosity, stopped_by_soil "
        "FROM trajectories WHERE job_id = ? ORDER BY root");
    if (!q) return out;
    q->bind(1, id);
    while (q->step()) {
        TrajectoryData t;
        t.root = static_cast<int>(q->columnInt(0));
        t.parent = static_cast<int>(q->columnInt(1));
        t.attachNode = static_cast<int>(q->columnInt(2));
        t.order = static_cast<int>(q->columnInt(3));
        t.length = q->columnDouble(4);
        t.tortuosity = q->columnDouble(5);
        t.stoppedBySoil = q->columnInt(6) != 0;
        out.push_back(std::move(t));
    }
    for (TrajectoryData& t : out) {
        auto n = db_->prepare(
            "SELECT x_m, y_m, z_m, radius_m FROM trajectory_nodes WHERE "
            "job_id = ? AND root = ? ORDER BY idx");
        if (!n) break;
        n->bind(1, id).bind(2, std::int64_t{t.root});
        while (n->step()) {
            t.nodes.push_back(
                {n->columnDouble(0), n->columnDouble(1), n->columnDouble(2), n->columnDouble(3)});
        }
    }
    return out;
}

}  // namespace rhizo::server
