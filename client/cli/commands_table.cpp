// `rhizo table SWEEP` and `rhizo compare JOB...`: results side by side. `table` reads the
// summary a sweep records (its series "axis:<field>" and "metric:<name>", x = the child's job
// number; server/run/runners.hpp) and, with --mean-over FIELD, gives the mean ± standard error
// of every metric per group of the other axes; `compare` puts jobs' metrics in columns with
// their differences from the first job.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "client/cli/commands.hpp"
#include "client/cli/enum_text.hpp"
#include "client/cli/errors.hpp"
#include "client/cli/text_table.hpp"

namespace rhizo::cli {

namespace {

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
}

/// The column of one summary series: its name without the prefix and its unit.
struct Column {
    std::string name, unit;
    std::map<long long, double> byChild;  ///< child job number → value
};

/// A sweep's summary: its axes and metrics by child.
struct Summary {
    std::vector<Column> axes, metrics;
    std::vector<long long> children;  ///< in job order
};

Summary summaryOf(const v1::GetSeriesResponse& series) {
    Summary s;
    std::map<long long, bool> seen;
    for (const auto& one : series.series()) {
        const bool axis = one.name().rfind("axis:", 0) == 0;
        if (!axis && one.name().rfind("metric:", 0) != 0) continue;
        Column c{one.name().substr(one.name().find(':') + 1), one.y_unit(), {}};
        for (const auto& p : one.points()) {
            c.byChild[std::llround(p.x())] = p.y();
            seen[std::llround(p.x())] = true;
        }
        (axis ? s.axes : s.metrics).push_back(std::move(c));
    }
    for (const auto& [child, yes] : seen) s.children.push_back(child);
    return s;
}

std::string header(const Column& c) {
    return c.unit.empty() || c.unit == "1" ? c.name : c.name + " [" + c.unit + "]";
}

std::string cell(const Column& c, long long child) {
    auto it = c.byChild.find(child);
    return it == c.byChild.end() ? "" : number(it->second);
}

/// Mean and standard error (s/√n, s with n − 1) of `v`; the error is NaN for one value.
std::pair<double, double> meanAndError(const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x;
    const double mean = sum / static_cast<double>(v.size());
    if (v.size() < 2) return {mean, std::nan("")};
    double sq = 0.0;
    for (double x : v) sq += (x - mean) * (x - mean);
    const double n = static_cast<double>(v.size());
    return {mean, std::sqrt(sq / (n - 1.0)) / std::sqrt(n)};
}

void printRows(const TextTable& t, const nlohmann::json& rows, Format f) {
    if (f == Format::kJson)
        std::printf("%s\n", rows.dump(2).c_str());
    else
        std::printf("%s", f == Format::kCsv ? t.csv().c_str() : t.aligned().c_str());
}

int printChildren(const Summary& s, Format f) {
    std::vector<std::string> head = {"CHILD"};
    for (const auto& a : s.axes) head.push_back(header(a));
    for (const auto& m : s.metrics) head.push_back(header(m));
    TextTable t(head);
    nlohmann::json rows = nlohmann::json::array();
    for (long long child : s.children) {
        std::vector<std::string> row = {"j-" + std::to_string(child)};
        nlohmann::json j = {{"child", "j-" + std::to_string(child)}};
        for (const auto* cols : {&s.axes, &s.metrics}) {
            for (const auto& c : *cols) {
                row.push_back(cell(c, child));
                if (auto it = c.byChild.find(child); it != c.byChild.end()) j[c.name] = it->second;
            }
        }
        t.add(row);
        rows.push_back(j);
    }
    printRows(t, rows, f);
    return kExitOk;
}

int printGroups(const Summary& s, std::size_t over, Format f) {
    std::vector<std::string> head;
    for (std::size_t a = 0; a < s.axes.size(); ++a)
        if (a != over) head.push_back(header(s.axes[a]));
    head.push_back("N");
    for (const auto& m : s.metrics) head.push_back(header(m) + " (mean ± se)");
    // Groups keyed by the other axes' values, in the order first met.
    std::vector<std::pair<std::vector<std::string>, std::vector<long long>>> groups;
    for (long long child : s.children) {
        std::vector<std::string> key;
        for (std::size_t a = 0; a < s.axes.size(); ++a)
            if (a != over) key.push_back(cell(s.axes[a], child));
        auto it = std::find_if(groups.begin(), groups.end(),
                               [&](const auto& g) { return g.first == key; });
        if (it == groups.end()) it = groups.insert(groups.end(), {key, {}});
        it->second.push_back(child);
    }
    TextTable t(head);
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& [key, children] : groups) {
        std::vector<std::string> row = key;
        nlohmann::json j = nlohmann::json::object();
        for (std::size_t a = 0, k = 0; a < s.axes.size(); ++a)
            if (a != over) j[s.axes[a].name] = key[k++];
        row.push_back(std::to_string(children.size()));
        j["n"] = children.size();
        for (const auto& m : s.metrics) {
            std::vector<double> values;
            for (long long child : children)
                if (auto it = m.byChild.find(child); it != m.byChild.end())
                    values.push_back(it->second);
            if (values.empty()) {
                row.push_back("");
                continue;
            }
            const auto [mean, error] = meanAndError(values);
            row.push_back(number(mean) + (std::isnan(error) ? "" : " ± " + number(error)));
            nlohmann::json stat = {{"mean", mean}, {"n", values.size()}};
            stat["se"] = std::isnan(error) ? nlohmann::json() : nlohmann::json(error);
            j[m.name] = stat;
        }
        t.add(row);
        rows.push_back(j);
    }
    printRows(t, rows, f);
    return kExitOk;
}

class TableCommands final : public CommandGroup {
  public:
    void add(CLI::App& app) override {
        table_ = app.add_subcommand("table", "one row per child of a sweep: axes and metrics");
        table_->add_option("sweep", sweep_, "sweep job id (j-N)")->required();
        table_->add_option("--mean-over", meanOver_,
                           "an axis (e.g. seed): mean ± standard error over it per group");
        addFormat(table_, tableFormat_);
        table_->footer(
            "Reads the summary the sweep records once its children succeeded.\nExamples:\n"
            "  rhizo table j-12\n  rhizo table j-12 --mean-over seed -o csv");
        compare_ = app.add_subcommand("compare", "jobs' metrics side by side, with differences");
        compare_->add_option("jobs", jobs_, "two or more job ids")->required()->expected(2, -1);
        addFormat(compare_, compareFormat_);
        compare_->footer(
            "Δ columns: each job minus the first, and relative to it.\nExample:\n"
            "  rhizo compare j-4 j-9 j-11");
    }
    bool parsed() const override { return table_->parsed() || compare_->parsed(); }
    int run(Connection& c) override {
        parseFormat(table_->parsed() ? tableFormat_ : compareFormat_, &f_);
        return table_->parsed() ? table(c) : compare(c);
    }

  private:
    static void addFormat(CLI::App* cmd, std::string& format) {
        cmd->add_option("-o,--output", format, "table|json|csv")
            ->check(CLI::IsMember({"table", "json", "csv"}))
            ->capture_default_str();
    }

    int table(Connection& c) {
        v1::GetJobRequest jr;
        jr.set_id(sweep_);
        v1::Job job;
        auto jctx = c.context();
        if (auto s = c.stub().GetJob(jctx.get(), jr, &job); !s.ok()) return failed(s, c.server());
        if (job.kind() != v1::JOB_KIND_SWEEP) {
            return fail(kExitInvalid, sweep_ + " is a " + kindText(job.kind()) +
                                          ", not a sweep (rhizo compare puts jobs side by side)");
        }
        v1::GetSeriesRequest r;
        r.set_id(sweep_);
        v1::GetSeriesResponse series;
        auto ctx = c.context();
        if (auto s = c.stub().GetSeries(ctx.get(), r, &series); !s.ok())
            return failed(s, c.server());
        const Summary s = summaryOf(series);
        if (s.children.empty()) {
            return fail(kExitNotFound, "sweep " + sweep_ + " has no summary yet (it is " +
                                           stateText(job.state()) +
                                           "; the summary is recorded once every child succeeded)");
        }
        if (meanOver_.empty()) return printChildren(s, f_);
        std::vector<std::string> names;
        for (std::size_t a = 0; a < s.axes.size(); ++a) {
            const std::string& n = s.axes[a].name;
            names.push_back(n);
            const bool tail =
                n.size() >= meanOver_.size() &&
                n.compare(n.size() - meanOver_.size(), meanOver_.size(), meanOver_) == 0 &&
                (n.size() == meanOver_.size() || n[n.size() - meanOver_.size() - 1] == '.');
            if (tail) return printGroups(s, a, f_);
        }
        std::vector<std::string> lastNames;  // "seed" of "specimen.seed"
        for (const auto& n : names) lastNames.push_back(n.substr(n.find_last_of('.') + 1));
        std::string near = nearest(meanOver_, names);
        if (near.empty()) {
            const std::string last = nearest(meanOver_, lastNames);
            for (std::size_t k = 0; k < names.size() && !last.empty(); ++k)
                if (lastNames[k] == last) near = names[k];
        }
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        return fail(kExitUsage, "--mean-over " + meanOver_ + ": not an axis of " + sweep_ +
                                    (near.empty() ? " (its axes: " + list + ")"
                                                  : "; did you mean '" + near + "'?"));
    }

    int compare(Connection& c) {
        std::vector<v1::JobResult> results;
        for (const auto& id : jobs_) {
            v1::GetResultRequest r;
            r.set_id(id);
            v1::JobResult res;
            auto ctx = c.context();
            if (auto s = c.stub().GetResult(ctx.get(), r, &res); !s.ok())
                return failed(s, c.server());
            results.push_back(std::move(res));
        }
        if (f_ == Format::kJson) {
            nlohmann::json all = nlohmann::json::array();
            for (const auto& r : results) all.push_back(nlohmann::json::parse(toJson(r)));
            std::printf("%s\n", all.dump(2).c_str());
            return kExitOk;
        }
        std::vector<std::pair<std::string, std::string>> metrics;  // name, unit; first seen
        for (const auto& r : results)
            for (const auto& m : r.metrics())
                if (std::find(metrics.begin(), metrics.end(), std::pair{m.name(), m.unit()}) ==
                    metrics.end())
                    metrics.emplace_back(m.name(), m.unit());
        std::vector<std::string> head = {"METRIC", "UNIT"};
        for (const auto& r : results) head.push_back(r.job_id());
        for (std::size_t k = 1; k < results.size(); ++k) {
            head.push_back("Δ " + results[k].job_id());
            head.push_back("Δ% " + results[k].job_id());
        }
        TextTable t(head);
        auto valueOf = [](const v1::JobResult& r, const std::pair<std::string, std::string>& m,
                          double* out) {
            for (const auto& x : r.metrics())
                if (x.name() == m.first && x.unit() == m.second) return (*out = x.value(), true);
            return false;
        };
        for (const auto& m : metrics) {
            std::vector<std::string> row = {m.first, m.second};
            double first = 0.0;
            const bool hasFirst = valueOf(results[0], m, &first);
            std::vector<std::string> deltas;
            for (std::size_t k = 0; k < results.size(); ++k) {
                double v = 0.0;
                const bool has = valueOf(results[k], m, &v);
                row.push_back(has ? number(v) : "");
                if (k == 0) continue;
                deltas.push_back(has && hasFirst ? number(v - first) : "");
                deltas.push_back(has && hasFirst && first != 0.0
                                     ? number(100.0 * (v - first) / std::abs(first))
                                     : "");
            }
            row.insert(row.end(), deltas.begin(), deltas.end());
            t.add(row);
        }
        std::printf("%s", f_ == Format::kCsv ? t.csv().c_str() : t.aligned().c_str());
        return kExitOk;
    }

    CLI::App *table_ = nullptr, *compare_ = nullptr;
    std::string sweep_, meanOver_, tableFormat_ = "table", compareFormat_ = "table";
    std::vector<std::string> jobs_;
    Format f_ = Format::kTable;
};

}  // namespace

std::unique_ptr<CommandGroup> makeTableCommands() { return std::make_unique<TableCommands>(); }

}  // namespace rhizo::cli
