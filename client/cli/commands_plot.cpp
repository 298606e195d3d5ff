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
    /// The growth's displacement artefact; *found = false (exit 0) when the job has none.
    int displacement(v1::DisplacementField* out, bool* found) {
        v1::GetDisplacementRequest r;
        r.set_id(id);
        auto ctx = c.context();
        const auto s = c.stub().GetDisplacement(ctx.get(), r, out);
        *found = s.ok();
        return s.ok() || s.error_code() == grpc::StatusCode::NOT_FOUND ? kExitOk
                                                                       : failed(s, c.server());
    }
};

/// The box [m] of the specimen job `specimenId` (lo at the origin), empty when unknown.
std::vector<double> specimenBox(Connection& c, const std::string& specimenId) {
    v1::GetJobRequest r;
    r.set_id(specimenId);
    v1::Job job;
    auto ctx = c.context();
    if (!c.stub().GetJob(ctx.get(), r, &job).ok()) return {};
    const auto& box = job.spec().specimen().box_m();
    return {box.begin(), box.end()};
}

/// A growth's displacement artefact as the grains to draw: at their centres before the growth
/// (the study's Figure 3 maps |u| over the initial positions), radius after it, in the walls'
/// box of its specimen.
StateData fieldAsState(const v1::DisplacementField& f, const std::vector<double>& box) {
    StateData s;
    const int d = f.dimension() == 3 ? 3 : 2;
    s.header.set_dimension(d);
    s.header.set_step(f.step());
    s.header.set_grains(f.grain_id_size());
    s.header.set_displacement_source("artefact");
    if (static_cast<int>(box.size()) == d) {
        for (int a = 0; a < d; ++a) {
            s.header.add_box_lo_m(0.0);
            s.header.add_box_hi_m(box[static_cast<std::size_t>(a)]);
        }
    }
    for (int k = 0; k < f.grain_id_size(); ++k) {
        s.id.push_back(static_cast<std::int32_t>(f.grain_id(k)));
        s.radius.push_back(k < f.radius_m_size() ? f.radius_m(k) : 0.0);
        const double x[3] = {f.x_m(k), f.y_m(k), d == 3 ? f.z_m(k) : 0.0};
        const double u[3] = {f.dx_m(k), f.dy_m(k), d == 3 ? f.dz_m(k) : 0.0};
        for (int a = 0; a < d; ++a) {
            s.position.push_back(x[a]);
            s.displacement.push_back(u[a]);
            s.velocity.push_back(0.0);
        }
    }
    return s;
}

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

/// Adds series `name` of each job in `with` to `panel` as a curve named by its job id; the
/// jobs must have succeeded and their series share the panel's units.
int addOtherCurves(Fetch& f, const std::vector<std::string>& with, const v1::Series& first,
                   ChartPanel* panel) {
    for (const std::string& id : with) {
        Fetch other{f.c, id};
        v1::Job job;
        if (const int code = other.job(&job); code != kExitOk) return code;
        if (const int code = requireSucceeded(job, "plot"); code != kExitOk) return code;
        v1::GetSeriesResponse res;
        if (const int code = other.series(first.name(), &res); code != kExitOk) return code;
        const v1::Series& s = res.series(0);
        if (s.x_unit() != first.x_unit() || s.y_unit() != first.y_unit()) {
            return fail(kExitInvalid, "job " + id + "'s " + first.name() + " is in [" + s.x_unit() +
                                          "], [" + s.y_unit() + "], " + f.id + "'s in [" +
                                          first.x_unit() + "], [" + first.y_unit() +
                                          "]: not one chart");
        }
        ChartSeries cs;
        cs.name = id;
        for (const auto& pt : s.points()) cs.points.emplace_back(pt.x(), pt.y());
        panel->series.push_back(std::move(cs));
    }
    return kExitOk;
}

int plotCurves(Fetch& f, const v1::Job& job, const std::string& names,
               const std::vector<std::string>& with, std::string* svg) {
    std::vector<ChartPanel> panels;
    for (const std::string& name : splitComma(names)) {
        v1::GetSeriesResponse res;
        if (const int code = f.series(name, &res); code != kExitOk) return code;
        const v1::Series& s = res.series(0);
        std::string title = job.id() + " " + kindWord(job.kind()) + ": " +
                            axisLabel(s.y_name(), "") + " against " + axisLabel(s.x_name(), "");
        for (std::size_t k = 0; k < with.size(); ++k)
            title += (k == 0 ? ", with " : ", ") + with[k];
        panels.push_back(seriesPanel(s, title));
        if (with.empty()) continue;
        panels.back().series.front().name = job.id();
        if (const int code = addOtherCurves(f, with, s, &panels.back()); code != kExitOk) {
            return code;
        }
    }
    *svg = chartsSvg(panels);
    return kExitOk;
}

/// The displacement field of a growth from its artefact (GetDisplacement, the growth's soil
/// response); of anything else, or a growth from before rhizo-0.3.0, from the final state
/// (StreamState: the server's displacement, from the artefact or this state less the
/// specimen's). `what` ends the title with where it came from.
int displacementField(Fetch& f, const v1::Job& job, StateData* state, std::string* what) {
    if (job.kind() == v1::JOB_KIND_GROWTH) {
        v1::DisplacementField field;
        bool found = false;
        if (const int code = f.displacement(&field, &found); code != kExitOk) return code;
        if (found) {
            const std::string specimen = job.input_ids_size() > 0 ? job.input_ids(0) : "";
            *state = fieldAsState(field, specimenBox(f.c, specimen));
            state->header.set_displacement_reference_id(specimen);
            *what =
                ": soil displacement by the growth (its displacement artefact), at the "
                "grains' positions in " +
                specimen;
            return kExitOk;
        }
    }
    if (const int code = f.state(state); code != kExitOk) return code;
    *what = ": soil displacement since " + state->header.displacement_reference_id();
    return kExitOk;
}

int plotScene(Fetch& f, const v1::Job& job, const std::string& view, std::string* svg) {
    v1::GetTrajectoryResponse roots;  // a growth's, or a pullout's or rooted shear's at its end
    if (job.kind() != v1::JOB_KIND_SPECIMEN) {
        if (const int code = f.roots(&roots); code != kExitOk) return code;
    }
    const std::string who = job.id() + " " + kindWord(job.kind());
    StateData state;
    if (view == kDisplacement) {
        std::string what;
        if (const int code = displacementField(f, job, &state, &what); code != kExitOk) return code;
        if (state.displacement.empty()) {
            return fail(kExitNotFound, "job " + job.id() + " is a " + kindWord(job.kind()) +
                                           ": its grains have no displacement (plot a growth, "
                                           "pullout or shear that starts from it)");
        }
        *svg = displacementSvg(state, roots, who + what);
        return kExitOk;
    }
    if (const int code = f.state(&state); code != kExitOk) return code;
    const bool rooted = roots.roots_size() > 0;
    *svg = rootSystemSvg(roots, &state,
                         who + (rooted ? ": root system by order" : ": grains in the box"));
    return kExitOk;
}

int plotSweep(Fetch& f, const v1::Job& job, const PlotOptions& o, std::string* svg) {
    v1::GetSeriesResponse summary;
    if (const int code = f.series("", &summary); code != kExitOk) return code;
    std::vector<ChartPanel> panels;
    std::string error;
    if (!sweepPanels(summary, o.series, o.x, &panels, &error)) {
        return fail(kExitNotFound, "job " + job.id() + ": " + error);
    }
    for (ChartPanel& panel : panels) panel.title = job.id() + " sweep: " + panel.title;
    *svg = chartsSvg(panels);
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
                  "'displacement'; for a sweep: the metric (several: a,b, one panel each)");
    p->add_option("--x", o.x, "a sweep's axis field (default: its first axis that is no seed)");
    p->add_option("-o,--output", o.output, "SVG file (default <id>.svg; - = stdout)");
    p->add_option("--with", o.with,
                  "other jobs (a,b) whose same series are drawn in each panel, one curve per job "
                  "named by its id (e.g. a rooted shear with its unrooted control)");
    p->footer(
        "Views: pullout force_displacement (default); shear shear_stress and vertical_displacement "
        "(default); growth the root system by order (default, 'roots'), tip_axial_force, and "
        "'displacement' (the soil's displacement by the growth, from its displacement artefact, "
        "at the grains' positions before it; for pullout and shear, since the specimen, at "
        "their final positions); specimen its grains in the box (default); sweep: a metric against "
        "an axis, "
        "mean ± standard error over the other axes (--series a,b: a panel per metric).\n"
        "Example: rhizo plot j-7 --series force_displacement -o pull.svg; "
        "rhizo plot j-9 --with j-8 (a shear beside another)");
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
    const std::vector<std::string> with =
        o.with.empty() ? std::vector<std::string>{} : splitComma(o.with);
    const bool curves = job.kind() != v1::JOB_KIND_SWEEP && view != kRoots && view != kDisplacement;
    if (!with.empty() && !curves) {
        return fail(kExitUsage, "--with draws other jobs' curves beside " + o.id +
                                    "'s: a sweep, 'roots' and 'displacement' have none");
    }
    if (job.kind() == v1::JOB_KIND_SWEEP) {
        code = plotSweep(f, job, o, &svg);
    } else if (view == kRoots || view == kDisplacement) {
        code = plotScene(f, job, view, &svg);
    } else {
        code = plotCurves(f, job, view, with, &svg);
    }
    if (code != kExitOk) return code;
    const std::string path = o.output.empty() ? o.id + ".svg" : o.output;
    std::string error;
    if (!writeText(path, svg, &error)) return fail(kExitOther, error);
    if (path != "-") std::printf("%s\n", path.c_str());
    return kExitOk;
}

}  // namespace rhizo::cli
