// `rhizo plot JOB`: fetches what the view needs (GetJob, GetSeries, GetTrajectory,
// StreamState) and writes the SVG the client draws (plot_chart, plot_scene, plot_sweep).
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "client/cli/commands_see.hpp"
#include "client/cli/enum_text.hpp"
#include "client/cli/errors.hpp"
#include "client/cli/plot_chart.hpp"
#include "client/cli/plot_scene.hpp"
#include "client/cli/plot_sweep.hpp"
#include "client/cli/state_reader.hpp"

namespace rhizo::cli {

namespace {

constexpr const char* kRoots = "roots";
constexpr const char* kDisplacement = "displacement";

/// What a plot needs of the server, fetched lazily; every getter fails with the call's exit code.
struct Fetch {
    Connection& c;
    std::string id;

    int job(v1::Job* out) {
        v1::GetJobRequest r;
        r.set_id(id);
        auto ctx = c.context();
        const auto s = c.stub().GetJob(ctx.get(), r, out);
        return s.ok() ? kExitOk : failed(s, c.server());
    }
    int series(const std::string& name, v1::GetSeriesResponse* out) {
        v1::GetSeriesRequest r;
        r.set_id(id);
        r.set_name(name);
        auto ctx = c.context();
        const auto s = c.stub().GetSeries(ctx.get(), r, out);
        if (!s.ok()) return failed(s, c.server());
        if (out->series_size() == 0) return fail(kExitNotFound, "job " + id + " has no series");
        return kExitOk;
    }
    int roots(v1::GetTrajectoryResponse* out) {
        v1::GetTrajectoryRequest r;
        r.set_id(id);
        auto ctx = c.context();
        const auto s = c.stub().GetTrajectory(ctx.get(), r, out);
        return s.ok() ? kExitOk : failed(s, c.server());
    }
    int state(StateData* out) {
        const auto s = readState(c, id, out);
        return s.ok() ? kExitOk : failed(s, c.server());
    }
};

/// "pullout" for JOB_KIND_PULLOUT.
std::string kindWord(v1::JobKind kind) {
    std::string s = kindText(kind);
    for (auto& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return s;
}

/// One panel of series `s`.
ChartPanel seriesPanel(const v1::Series& s, const std::string& title) {
    ChartPanel p;
    p.title = title;
    p.xLabel = axisLabel(s.x_name(), s.x_unit());
    p.yLabel = axisLabel(s.y_name(), s.y_unit());
    ChartSeries cs;
    cs.name = s.name();
    for (const auto& pt : s.points()) cs.points.emplace_back(pt.x(), pt.y());
    p.series.push_back(std::move(cs));
    return p;
}

/// The default view of a kind: its headline curves, or the scene in its box (a growth's root
/// system, a specimen's grains).
std::string defaultView(v1::JobKind kind) {
    if (kind == v1::JOB_KIND_PULLOUT) return "force_displacement";
    if (kind == v1::JOB_KIND_SHEAR) return "shear_stress,vertical_displacement";
    return kRoots;
}

std::vector<std::string> splitComma(const std::string& text) {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (std::size_t end; (end = text.find(',', start)) != std::string::npos; start = end + 1) {
        out.push_back(text.substr(start, end - start));
    }
    out.push_back(text.substr(start));
    return out;
}

int plotCurves(Fetch& f, const v1::Job& job, const std::string& names, std::string* svg) {
    std::vector<ChartPanel> panels;
    for (const std::string& name : splitComma(names)) {
        v1::GetSeriesResponse res;
        if (const int code = f.series(name, &res); code != kExitOk) return code;
        const v1::Series& s = res.series(0);
        panels.push_back(seriesPanel(s, job.id() + " " + kindWord(job.kind()) + ": " +
                                            axisLabel(s.y_name(), "") + " against " +
                                            axisLabel(s.x_name(), "")));
    }
    *svg = chartsSvg(panels);
    return kExitOk;
}

int plotScene(Fetch& f, const v1::Job& job, const std::string& view, std::string* svg) {
    v1::GetTrajectoryResponse roots;
    if (job.kind() == v1::JOB_KIND_GROWTH) {
        if (const int code = f.roots(&roots); code != kExitOk) return code;
    }
    StateData state;
    if (const int code = f.state(&state); code != kExitOk) return code;
    const std::string who = job.id() + " " + kindWord(job.kind());
    if (view == kRoots) {
        const bool rooted = roots.roots_size() > 0;
        *svg = rootSystemSvg(roots, &state,
                             who + (rooted ? ": root system by order" : ": grains in the box"));
        return kExitOk;
    }
    if (state.displacement.empty()) {
        return fail(kExitNotFound, "job " + job.id() + " is a " + kindWord(job.kind()) +
                                       ": its grains have no displacement (plot a growth, "
                                       "pullout or shear that starts from it)");
    }
    *svg = displacementSvg(
        state, roots,
        who + ": soil displacement since " + state.header.displacement_reference_id());
    return kExitOk;
}

int plotSweep(Fetch& f, const v1::Job& job, const PlotOptions& o, std::string* svg) {
    v1::GetSeriesResponse summary;
    if (const int code = f.series("", &summary); code != kExitOk) return code;
    ChartPanel panel;
    std::string error;
    if (!sweepPanel(summary, o.series, o.x, &panel, &error)) {
        return fail(kExitNotFound, "job " + job.id() + ": " + error);
    }
    panel.title = job.id() + " sweep: " + panel.title;
    *svg = chartsSvg({panel});
    return kExitOk;
}

}  // namespace

int requireSucceeded(const v1::Job& job, const std::string& what) {
    if (job.state() == v1::JOB_STATE_SUCCEEDED) return kExitOk;
    const bool pending =
        job.state() == v1::JOB_STATE_QUEUED || job.state() == v1::JOB_STATE_RUNNING;
    return fail(kExitNotFound, "job " + job.id() + " is " + stateText(job.state()) +
                                   ": it has nothing to " + what +
                                   (pending ? " until it succeeds (rhizo watch " + job.id() + ")"
                                            : " (only a succeeded job has results)"));
}

bool writeText(const std::string& path, const std::string& text, std::string* error) {
    if (path == "-") {
        std::fwrite(text.data(), 1, text.size(), stdout);
        return true;
    }
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) *error = "cannot write " + path + ": " + std::strerror(errno);
    return static_cast<bool>(out);
}

CLI::App* addPlotCommand(CLI::App& app, PlotOptions& o) {
    auto* p = app.add_subcommand("plot", "draw a job's curves or scene as SVG");
    p->add_option("id", o.id, "job id (j-N)")->required();
    p->add_option("--series", o.series,
                  "a series name (see `rhizo series JOB`; several: a,b), 'roots' or "
                  "'displacement'; for a sweep: the metric");
    p->add_option("--x", o.x, "a sweep's axis field (default: its first axis that is no seed)");
    p->add_option("-o,--output", o.output, "SVG file (default <id>.svg; - = stdout)");
    p->footer(
        "Views: pullout force_displacement (default); shear shear_stress and vertical_displacement "
        "(default); growth the root system by order (default, 'roots'), tip_axial_force, and "
        "'displacement' (the soil's displacement field since the specimen, also for pullout and "
        "shear); specimen its grains in the box (default); sweep: a metric against an axis, "
        "mean ± standard error over the other axes.\n"
        "Example: rhizo plot j-7 --series force_displacement -o pull.svg");
    return p;
}

int plotJob(Connection& c, const PlotOptions& o) {
    Fetch f{c, o.id};
    v1::Job job;
    if (const int code = f.job(&job); code != kExitOk) return code;
    if (const int code = requireSucceeded(job, "plot"); code != kExitOk) return code;
    std::string svg;
    int code = kExitOk;
    const std::string view = o.series.empty() ? defaultView(job.kind()) : o.series;
    if (job.kind() == v1::JOB_KIND_SWEEP) {
        code = plotSweep(f, job, o, &svg);
    } else if (view == kRoots || view == kDisplacement) {
        code = plotScene(f, job, view, &svg);
    } else {
        code = plotCurves(f, job, view, &svg);
    }
    if (code != kExitOk) return code;
    const std::string path = o.output.empty() ? o.id + ".svg" : o.output;
    std::string error;
    if (!writeText(path, svg, &error)) return fail(kExitOther, error);
    if (path != "-") std::printf("%s\n", path.c_str());
    return kExitOk;
}

}  // namespace rhizo::cli
