// `rhizo export JOB --format rsml|vtk|csv`: a growth's root system as RSML, a job's final state
// (and its roots) as VTK XML for ParaView, series, trajectories or grains as CSV.
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "client/cli/commands_see.hpp"
#include "client/cli/errors.hpp"
#include "client/cli/export_rsml.hpp"
#include "client/cli/export_vtk.hpp"
#include "client/cli/output.hpp"
#include "client/cli/state_reader.hpp"

namespace rhizo::cli {

namespace {

int getJob(Connection& c, const std::string& id, v1::Job* out) {
    v1::GetJobRequest r;
    r.set_id(id);
    auto ctx = c.context();
    const auto s = c.stub().GetJob(ctx.get(), r, out);
    return s.ok() ? kExitOk : failed(s, c.server());
}

int getRoots(Connection& c, const std::string& id, v1::GetTrajectoryResponse* out) {
    v1::GetTrajectoryRequest r;
    r.set_id(id);
    auto ctx = c.context();
    const auto s = c.stub().GetTrajectory(ctx.get(), r, out);
    return s.ok() ? kExitOk : failed(s, c.server());
}

/// The dimension of a growth: its specimen's (its first input).
int dimensionOf(Connection& c, const v1::Job& job) {
    if (job.input_ids_size() == 0) return 2;
    v1::Job specimen;
    if (getJob(c, job.input_ids(0), &specimen) != kExitOk) return 2;
    return specimen.spec().specimen().dimension() == 3 ? 3 : 2;
}

std::string nowUtc() {
    const std::time_t t = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&t, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
}

int writeOrFail(const std::string& path, const std::string& text) {
    std::string error;
    if (!writeText(path, text, &error)) return fail(kExitOther, error);
    if (path != "-") std::printf("%s\n", path.c_str());
    return kExitOk;
}

int exportRsml(Connection& c, const v1::Job& job, const std::string& path) {
    v1::GetTrajectoryResponse roots;
    if (const int code = getRoots(c, job.id(), &roots); code != kExitOk) return code;
    if (roots.roots_size() == 0) {
        return fail(kExitNotFound,
                    "job " + job.id() + " has no root system (RSML is a succeeded growth's)");
    }
    const char* user = std::getenv("USER");
    const RsmlMeta meta{job.id(), nowUtc(), user ? user : "rhizo", dimensionOf(c, job)};
    return writeOrFail(path.empty() ? job.id() + ".rsml" : path, rsmlDocument(roots, meta));
}

/// Writes `text` to dir/file and lists it in `parts`; false with `*error` set when it cannot.
bool writePart(const std::string& dir, PvdPart part, const std::string& text,
               std::vector<PvdPart>* parts, std::string* error) {
    if (!writeText(dir + "/" + part.file, text, error)) return false;
    std::printf("%s/%s\n", dir.c_str(), part.file.c_str());
    parts->push_back(std::move(part));
    return true;
}

/// The job's final grains (and its roots: a growth's, a pullout's or a rooted shear's as they
/// end) and, first, the grains of the specimen its
/// displacements are measured from: a .pvd of two states, from the specimen to the end.
int exportVtk(Connection& c, const v1::Job& job, const std::string& dirPath) {
    StateData state;
    if (auto s = readState(c, job.id(), &state); !s.ok()) return failed(s, c.server());
    StateData reference;
    const std::string& ref = state.header.displacement_reference_id();
    if (!ref.empty()) {
        if (auto s = readState(c, ref, &reference); !s.ok()) return failed(s, c.server());
    }
    v1::GetTrajectoryResponse roots;  // a growth's, or a pullout's or rooted shear's at its end
    if (job.kind() != v1::JOB_KIND_SPECIMEN) {
        if (const int code = getRoots(c, job.id(), &roots); code != kExitOk) return code;
    }
    const std::string dir = dirPath.empty() ? job.id() + "-vtk" : dirPath;
    if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
        return fail(kExitOther, "cannot create directory " + dir + ": " + std::strerror(errno));
    }
    std::vector<PvdPart> parts;
    std::string error;
    const double t = state.header.simulated_time_s();
    bool ok =
        ref.empty() || writePart(dir, {ref + "-grains.vtp", reference.header.simulated_time_s(), 0},
                                 grainsVtp(reference), &parts, &error);
    ok = ok && writePart(dir, {job.id() + "-grains.vtp", t, 0}, grainsVtp(state), &parts, &error);
    if (ok && roots.roots_size() > 0) {
        ok = writePart(dir, {job.id() + "-roots.vtp", t, 1}, rootsVtp(roots), &parts, &error);
    }
    if (!ok) return fail(kExitOther, error);
    return writeOrFail(dir + "/" + job.id() + ".pvd", pvdCollection(parts));
}

std::string seriesCsv(const v1::GetSeriesResponse& res) {
    std::string out = "series,x_name,x_unit,y_name,y_unit,x,y\n";
    char num[64];
    for (const auto& s : res.series()) {
        const std::string head = csvField(s.name()) + "," + csvField(s.x_name()) + "," +
                                 csvField(s.x_unit()) + "," + csvField(s.y_name()) + "," +
                                 csvField(s.y_unit()) + ",";
        for (const auto& p : s.points()) {
            std::snprintf(num, sizeof num, "%.17g,%.17g\n", p.x(), p.y());
            out += head + num;
        }
    }
    return out;
}

std::string trajectoryCsv(const v1::GetTrajectoryResponse& roots) {
    std::string out = "root,parent,order,node,x_m,y_m,z_m,radius_m\n";
    char line[160];
    for (const auto& r : roots.roots()) {
        for (int k = 0; k < r.nodes_size(); ++k) {
            const auto& n = r.nodes(k);
            std::snprintf(line, sizeof line, "%d,%d,%d,%d,%.17g,%.17g,%.17g,%.17g\n", r.root(),
                          r.parent(), r.order(), k, n.x_m(), n.y_m(), n.z_m(), n.radius_m());
            out += line;
        }
    }
    return out;
}

std::string grainsCsv(const StateData& s) {
    const auto d = static_cast<std::size_t>(s.dimension());
    const char* axes[] = {"x", "y", "z"};
    std::string out = "id";
    for (const char* what : {"", "v", "u"}) {
        if (*what == 'u' && s.displacement.empty()) continue;
        for (std::size_t a = 0; a < d; ++a) {
            out += std::string(",") + what + axes[a] + (*what == 'v' ? "_m_per_s" : "_m");
        }
        if (*what == '\0') out += ",radius_m";
    }
    out += "\n";
    char num[32];
    for (std::size_t k = 0; k < s.grains(); ++k) {
        out += std::to_string(s.id[k]);
        const auto add = [&](double v) {
            std::snprintf(num, sizeof num, ",%.17g", v);
            out += num;
        };
        for (std::size_t a = 0; a < d; ++a) add(s.position[k * d + a]);
        add(s.radius[k]);
        for (std::size_t a = 0; a < d; ++a) add(s.velocity[k * d + a]);
        if (!s.displacement.empty()) {
            for (std::size_t a = 0; a < d; ++a) add(s.displacement[k * d + a]);
        }
        out += "\n";
    }
    return out;
}

int exportCsv(Connection& c, const v1::Job& job, const ExportOptions& o) {
    const std::string path = o.output.empty() ? job.id() + ".csv" : o.output;
    if (o.series == "trajectory") {
        v1::GetTrajectoryResponse roots;
        if (const int code = getRoots(c, job.id(), &roots); code != kExitOk) return code;
        if (roots.roots_size() == 0) {
            return fail(kExitNotFound, "job " + job.id() + " has no root trajectories");
        }
        return writeOrFail(path, trajectoryCsv(roots));
    }
    if (o.series == "grains") {
        StateData state;
        if (auto s = readState(c, job.id(), &state); !s.ok()) return failed(s, c.server());
        return writeOrFail(path, grainsCsv(state));
    }
    v1::GetSeriesRequest r;
    r.set_id(job.id());
    r.set_name(o.series);
    v1::GetSeriesResponse res;
    auto ctx = c.context();
    if (auto s = c.stub().GetSeries(ctx.get(), r, &res); !s.ok()) return failed(s, c.server());
    if (res.series_size() == 0) return fail(kExitNotFound, "job " + job.id() + " has no series");
    return writeOrFail(path, seriesCsv(res));
}

}  // namespace

CLI::App* addExportCommand(CLI::App& app, ExportOptions& o) {
    auto* e = app.add_subcommand("export", "write a job's results for other tools");
    e->add_option("id", o.id, "job id (j-N)")->required();
    e->add_option("--format", o.format, "rsml|vtk|csv")
        ->required()
        ->check(CLI::IsMember({"rsml", "vtk", "csv"}));
    e->add_option("-o,--output", o.output,
                  "file (rsml, csv; - = stdout) or directory (vtk); default named after the job");
    e->add_option(
        "--series", o.series,
        "csv: one series, 'trajectory' (root nodes at the end) or 'grains' (the final state); "
        "default every series");
    e->footer(
        "rsml: a growth's root system (RSML 1.0: laterals inside their parent, a diameter "
        "function per node, mm). vtk: the final state's grains (radius, velocity, displacement "
        "since the specimen) and the roots of a growth, pullout or rooted shear in that state "
        "(radius per point) as .vtp files, the "
        "specimen's grains before them, and a .pvd of both states for ParaView. csv: series in "
        "long form (series,x_name,x_unit,y_name,y_unit,x,y).\n"
        "Example: rhizo export j-3 --format vtk -o j-3-vtk && paraview j-3-vtk/j-3.pvd");
    return e;
}

int exportJob(Connection& c, const ExportOptions& o) {
    v1::Job job;
    if (const int code = getJob(c, o.id, &job); code != kExitOk) return code;
    if (const int code = requireSucceeded(job, "export"); code != kExitOk) return code;
    if (o.format == "rsml") return exportRsml(c, job, o.output);
    if (o.format == "vtk") return exportVtk(c, job, o.output);
    return exportCsv(c, job, o);
}

}  // namespace rhizo::cli
