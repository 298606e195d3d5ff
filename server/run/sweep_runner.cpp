// Sweep jobs: a sweep runs once all its children succeeded and records their summary, one row
// per child, as series the CLI reads with GetSeries (runners.hpp documents the form).
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "server/convert/sweep_expand.hpp"
#include "server/run/runners.hpp"

namespace rhizo::server {

namespace {

using nlohmann::json;

/// A job's stored spec with its inputs embedded again, as the sweep's base embeds them (the
/// submission stores each job's spec without its inputs): the paths of the sweep's axes then
/// reach a child's values whatever job holds them.
json embeddedSpec(RunContext& ctx, JobId id, int depth = 0) {
    auto job = ctx.record(id);
    if (!job || depth > 8) return json::object();
    json doc = json::parse(job->specJson, nullptr, false);
    if (doc.is_discarded()) return json::object();
    if (job->kind == JobKind::kShear) {
        for (JobId in : job->inputs) {
            auto up = ctx.record(in);
            if (!up || up->kind == JobKind::kShear) continue;  // the control
            const char* field = up->kind == JobKind::kGrowth ? "growth" : "specimen";
            doc["shear"][field] = embeddedSpec(ctx, in, depth + 1)[field];
        }
    } else if (!job->inputs.empty()) {
        const JobId in = job->inputs[0];
        if (job->kind == JobKind::kGrowth) {
            doc["growth"]["specimen"]["spec"] = embeddedSpec(ctx, in, depth + 1)["specimen"];
        } else if (job->kind == JobKind::kPullout) {
            doc["pullout"]["growth"]["spec"] = embeddedSpec(ctx, in, depth + 1)["growth"];
        }
    }
    return doc;
}

/// The number a spec field holds: a JSON number, or a 64-bit integer, which protobuf's JSON
/// prints as a string ("seed": "4"); nullopt for anything else.
std::optional<double> numberAt(const json* v) {
    if (v == nullptr) return std::nullopt;
    if (v->is_number()) return v->get<double>();
    if (!v->is_string()) return std::nullopt;
    const std::string& text = v->get_ref<const std::string&>();
    char* end = nullptr;
    const double parsed = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) return std::nullopt;
    return parsed;
}

/// The summary's columns: one series per axis and per (metric, unit), each with a point
/// (child job number, value) for every child that has it.
class SweepTable {
  public:
    void add(const std::string& name, const std::string& unit, double child, double value) {
        const auto key = std::make_pair(name, unit);
        auto it = columns_.find(key);
        if (it == columns_.end()) {
            order_.push_back(key);
            it = columns_.emplace(key, std::vector<std::pair<double, double>>{}).first;
        }
        it->second.emplace_back(child, value);
    }
    std::vector<SeriesData> series() const {
        std::map<std::string, int> units;  // how many units a name has
        for (const auto& key : order_) ++units[key.first];
        std::vector<SeriesData> out;
        for (const auto& key : order_) {
            const auto& [name, unit] = key;
            const std::string label = units[name] > 1 ? name + " (" + unit + ")" : name;
            const std::string yName = name.substr(name.find(':') + 1);
            out.push_back({label, "child_job", "1", yName, unit, columns_.at(key)});
        }
        return out;
    }

  private:
    std::vector<std::pair<std::string, std::string>> order_;
    std::map<std::pair<std::string, std::string>, std::vector<std::pair<double, double>>> columns_;
};

class SweepRunner final : public JobRunner {
  public:
    RunResult run(RunContext& ctx) override {
        auto spec = storedSpec(ctx.job);
        if (!spec) return {Outcome::kFailed, {}, spec.status().message()};
        std::vector<std::string> axes;
        for (const auto& axis : spec->sweep().axes()) {
            axes.push_back(axis.field());
            for (const auto& link : axis.linked()) axes.push_back(link.field());
        }
        SweepTable table;
        for (JobId child : ctx.job.inputs) {
            const double row = static_cast<double>(child);
            const json doc = embeddedSpec(ctx, child);
            for (const std::string& field : axes) {
                if (auto v = numberAt(fieldAt(doc, field))) table.add("axis:" + field, "", row, *v);
            }
            for (const Metric& m : ctx.metrics(child)) {
                if (m.name == "resumed_from_step") continue;  // bookkeeping, not a result
                table.add("metric:" + m.name, m.unit, row, m.value);
            }
        }
        RunResult r{Outcome::kSucceeded, {}, ""};
        r.output.metrics = {{"children", static_cast<double>(ctx.job.inputs.size()), "1"},
                            {"axes", static_cast<double>(axes.size()), "1"}};
        r.output.series = table.series();
        return r;
    }
};

}  // namespace

std::unique_ptr<JobRunner> makeSweepRunner() { return std::make_unique<SweepRunner>(); }

}  // namespace rhizo::server
