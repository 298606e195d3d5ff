// See and export (issue 18): the StreamState RPC on a real rhizod, then the real `rhizo plot`
// and `rhizo export` against it. The SVG is read with libxml2 (axes, labels, the number of
// points), one plot is rendered by headless Chromium, the RSML is validated against the RSML
// 1.0 schema with xmllint, the VTK files are read back with VTK's own reader (python3-vtk9).
#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <libxml/xpath.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "server/store/sqlite.hpp"
#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/cli_harness.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

/// A stored state as the stream delivers it, and what the stream said of itself.
struct Streamed {
    grpc::Status status;
    v1::StateHeader header;
    std::vector<v1::GrainBlock> blocks;
    std::map<int, std::vector<double>> position, displacement;  ///< by stable id
};

Streamed stream(Client& c, const std::string& id, int chunk = 0) {
    v1::StreamStateRequest req;
    req.set_id(id);
    req.set_max_grains_per_chunk(chunk);
    auto ctx = c.context();
    auto reader = c.stub().StreamState(ctx.get(), req);
    Streamed s;
    v1::StateChunk m;
    while (reader->Read(&m)) {
        if (m.has_header()) s.header = m.header();
        if (m.has_grains()) s.blocks.push_back(m.grains());
    }
    s.status = reader->Finish();
    const int d = s.header.dimension();
    for (const auto& b : s.blocks) {
        for (int k = 0; k < b.id_size(); ++k) {
            s.position[b.id(k)].assign(b.position_m().begin() + d * k,
                                       b.position_m().begin() + d * (k + 1));
            if (b.displacement_m_size() > 0) {
                s.displacement[b.id(k)].assign(b.displacement_m().begin() + d * k,
                                               b.displacement_m().begin() + d * (k + 1));
            }
        }
    }
    return s;
}

/// One rhizod for this file's tests; each test asks for the finished jobs it reads (`need`),
/// so that a test run alone (ctest runs each in a process of its own) computes only those.
struct SeeLab {
    TempDir dir;
    std::unique_ptr<ChildServer> server;
    std::string cli;
    // A fast pullout, its growth and their specimen; a shear of that specimen; the same shear
    // of the growth (rooted: the first shear is its control); a sweep of soil specimens over
    // porosity × seed.
    std::string pullout, growth, specimen, shear, rooted, sweep;

    SeeLab() {
        server = std::make_unique<ChildServer>(std::vector<std::string>{
            "--listen", "127.0.0.1:0", "--db", dir.file("see.db"), "--slots", "2"});
        cli = std::string(RHIZO_CLI_PATH) + " --server 127.0.0.1:" + std::to_string(server->port());
    }
    /// Submits what is not yet submitted of `names` ("pullout", "growth", "shear", "rooted",
    /// "sweep"; a growth or a specimen is the pullout's when both are asked for), waits for all.
    void need(const std::vector<std::string>& names) {
        Client c(server->port());
        std::vector<std::string> waiting;
        for (const std::string& name : names) {
            std::string& id = slot(name);
            if (id.empty()) id = c.submitOk(specOf(name));
            waiting.push_back(id);
        }
        for (const std::string& id : waiting) {
            EXPECT_EQ(c.waitFinal(id), v1::JOB_STATE_SUCCEEDED) << id << ": " << c.get(id).error();
        }
        if (!pullout.empty() && growth.empty()) growth = c.get(pullout).input_ids(0);
        if (!growth.empty()) specimen = c.get(growth).input_ids(0);
    }
    std::string path(const std::string& name) const { return dir.file(name); }

  private:
    std::string& slot(const std::string& name) {
        return name == "pullout"  ? pullout
               : name == "growth" ? growth
               : name == "shear"  ? shear
               : name == "rooted" ? rooted
                                  : sweep;
    }
    static v1::JobSpec specOf(const std::string& name) {
        if (name == "pullout") return fastPulloutSpec();
        if (name == "growth") return growthSpec();  // the pullout's own growth, reused
        if (name == "shear" || name == "rooted") {
            v1::JobSpec s;
            if (name == "rooted")
                *s.mutable_shear()->mutable_growth() = growthSpec().growth();
            else
                *s.mutable_shear()->mutable_specimen() = specimenSpec(kSoilSpecimen).specimen();
            s.mutable_shear()->set_normal_stress_pa(5e3);
            s.mutable_shear()->set_max_displacement_m(0.001);
            return s;
        }
        return parseSpec(R"({"sweep": {"base": {"specimen": )" + std::string(kSoilSpecimen) +
                         R"(}, "axes": [{"field": "specimen.porosity", "values": [0.22, 0.24]},
                                        {"field": "specimen.seed", "values": [4, 5]}]}})");
    }
};

SeeLab& seeLab() {
    static SeeLab l;
    return l;
}

/// An SVG (or any XML) file parsed with libxml2, queried by XPath on local names.
class Xml {
  public:
    explicit Xml(const std::string& path) : doc_(xmlReadFile(path.c_str(), nullptr, 0)) {
        if (doc_) ctx_ = xmlXPathNewContext(doc_);
    }
    ~Xml() {
        if (ctx_) xmlXPathFreeContext(ctx_);
        if (doc_) xmlFreeDoc(doc_);
    }
    bool ok() const { return doc_ != nullptr; }
    /// The number a numeric XPath expression gives (count(...)), NaN when it fails.
    double number(const std::string& expr) const {
        xmlXPathObjectPtr r = ctx_ ? xmlXPathEvalExpression(BAD_CAST expr.c_str(), ctx_) : nullptr;
        const double v = r ? xmlXPathCastToNumber(r) : NAN;
        if (r) xmlXPathFreeObject(r);
        return v;
    }
    std::string text(const std::string& expr) const {
        xmlXPathObjectPtr r = ctx_ ? xmlXPathEvalExpression(BAD_CAST expr.c_str(), ctx_) : nullptr;
        xmlChar* s = r ? xmlXPathCastToString(r) : nullptr;
        std::string out = s ? reinterpret_cast<const char*>(s) : "";
        if (s) xmlFree(s);
        if (r) xmlXPathFreeObject(r);
        return out;
    }

  private:
    xmlDocPtr doc_ = nullptr;
    xmlXPathContextPtr ctx_ = nullptr;
};

/// `el` in SVG by local name, with class `cls` (a space-separated class list may hold it).
std::string svgEl(const std::string& el, const std::string& cls) {
    return "//*[local-name()='" + el + "' and contains(concat(' ', @class, ' '), ' " + cls + " ')]";
}

int pointsIn(const std::string& polylinePoints) {
    std::istringstream in(polylinePoints);
    int n = 0;
    for (std::string p; in >> p;) ++n;
    return n;
}

long seriesPoints(Client& c, const std::string& id, const std::string& name) {
    v1::GetSeriesRequest req;
    req.set_id(id);
    req.set_name(name);
    v1::GetSeriesResponse res;
    auto ctx = c.context();
    EXPECT_TRUE(c.stub().GetSeries(ctx.get(), req, &res).ok());
    return res.series_size() == 1 ? res.series(0).points_size() : -1;
}

v1::GetTrajectoryResponse trajectory(Client& c, const std::string& id) {
    v1::GetTrajectoryRequest req;
    req.set_id(id);
    v1::GetTrajectoryResponse res;
    auto ctx = c.context();
    EXPECT_TRUE(c.stub().GetTrajectory(ctx.get(), req, &res).ok());
    return res;
}

double metric(Client& c, const std::string& id, const std::string& name) {
    const v1::JobResult result = c.result(id);
    for (const auto& m : result.metrics())
        if (m.name() == name) return m.value();
    ADD_FAILURE() << id << " has no metric " << name;
    return NAN;
}

/// The blocks of a stream of at most `chunk` grains: in order, in full, ids ascending.
void expectBlocks(const Streamed& s, int chunk) {
    const int d = s.header.dimension();
    EXPECT_EQ(s.header.chunks(), (s.header.grains() + chunk - 1) / chunk);
    EXPECT_EQ(static_cast<long>(s.blocks.size()), s.header.chunks());
    long seen = 0;
    int lastId = -1;
    for (const auto& b : s.blocks) {
        EXPECT_EQ(b.first(), seen);
        EXPECT_LE(b.id_size(), chunk);
        EXPECT_EQ(b.position_m_size(), d * b.id_size());
        EXPECT_EQ(b.velocity_m_per_s_size(), d * b.id_size());
        EXPECT_EQ(b.displacement_m_size(), d * b.id_size());
        for (int id : b.id()) {
            EXPECT_GT(id, lastId);
            lastId = id;
        }
        seen += b.id_size();
    }
    EXPECT_EQ(seen, s.header.grains());
}

TEST(StreamState, APulloutsAndAShearsStatesStreamInBlocksWithTheirDisplacementSinceTheSpecimen) {
    ASSERT_GT(seeLab().server->port(), 0) << seeLab().server->banner();
    seeLab().need({"pullout", "shear"});
    Client c(seeLab().server->port());
    const Streamed pulled = stream(c, seeLab().pullout, 50);
    ASSERT_TRUE(pulled.status.ok()) << pulled.status.error_message();
    const v1::StateHeader& h = pulled.header;
    EXPECT_EQ(h.job_id(), seeLab().pullout);
    EXPECT_EQ(h.dimension(), 2);
    EXPECT_EQ(h.displacement_reference_id(), seeLab().specimen);
    EXPECT_EQ(h.displacement_source(), "states");  // a pullout has no displacement artefact
    ASSERT_GT(h.grains(), 100);
    expectBlocks(pulled, 50);
    ASSERT_EQ(h.box_hi_m_size(), 2);
    EXPECT_NEAR(h.box_hi_m(0) - h.box_lo_m(0), 0.025, 0.005);

    // The displacement is the pulled position less the specimen's, grain by grain.
    const Streamed soil = stream(c, seeLab().specimen);
    ASSERT_TRUE(soil.status.ok()) << soil.status.error_message();
    EXPECT_TRUE(soil.header.displacement_reference_id().empty());
    EXPECT_TRUE(soil.displacement.empty());
    EXPECT_EQ(soil.header.chunks(), 1);           // the default block holds 4096 grains
    EXPECT_EQ(soil.header.grains(), h.grains());  // growth adds root nodes, not grains
    double largest = 0.0;
    for (const auto& [id, u] : pulled.displacement) {
        const auto& before = soil.position.at(id);
        const auto& after = pulled.position.at(id);
        for (int a = 0; a < 2; ++a) EXPECT_EQ(u[a], after[a] - before[a]) << "grain " << id;
        largest = std::max(largest, std::hypot(u[0], u[1]));
    }
    EXPECT_GT(largest, 1e-5);  // the root pushed its soil aside and dragged it on the way out

    // A shear keeps its final state too (the split box keeps every id of its specimen).
    const Streamed sheared = stream(c, seeLab().shear, 64);
    ASSERT_TRUE(sheared.status.ok()) << sheared.status.error_message();
    EXPECT_EQ(sheared.header.displacement_reference_id(), seeLab().specimen);
    EXPECT_EQ(sheared.header.grains(), h.grains());
    expectBlocks(sheared, 64);

    const Streamed tooBig = stream(c, seeLab().pullout, 70000);
    EXPECT_EQ(tooBig.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(tooBig.status.error_message().find("max_grains_per_chunk = 70000"),
              std::string::npos);
    EXPECT_EQ(stream(c, "j-9999").status.error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST(Plot, APulloutsAndAShearsCurvesHaveTheirAxesUnitsAndEveryPoint) {
    seeLab().need({"pullout", "shear"});
    Client c(seeLab().server->port());
    const std::string svg = seeLab().path("pull.svg");
    const CliRun r = runCommand(seeLab().cli + " plot " + seeLab().pullout + " -o " + svg);
    ASSERT_EQ(r.code, 0) << r.err;
    Xml x(svg);
    ASSERT_TRUE(x.ok()) << readAllText(svg);
    EXPECT_EQ(x.number("count(" + svgEl("g", "chart") + ")"), 1);
    EXPECT_EQ(x.text(svgEl("g", "x-axis") + "/*[@class='axis-label']"), "displacement [m]");
    EXPECT_EQ(x.text(svgEl("g", "y-axis") + "/*[@class='axis-label']"), "pull force [N/m]");
    EXPECT_GE(x.number("count(" + svgEl("g", "x-axis") + "/*[@class='tick'])"), 3);
    const long n = seriesPoints(c, seeLab().pullout, "force_displacement");
    ASSERT_GT(n, 10);
    EXPECT_EQ(x.number(svgEl("g", "series") + "/@data-points"), n);
    EXPECT_EQ(pointsIn(x.text(svgEl("polyline", "curve") + "/@points")), n);

    // A shear: stress and dilation, two panels.
    const std::string shear = seeLab().path("shear.svg");
    ASSERT_EQ(runCommand(seeLab().cli + " plot " + seeLab().shear + " -o " + shear).code, 0);
    Xml y(shear);
    ASSERT_TRUE(y.ok());
    EXPECT_EQ(y.number("count(" + svgEl("g", "chart") + ")"), 2);
    EXPECT_EQ(y.text("(" + svgEl("g", "y-axis") + ")[1]/*[@class='axis-label']"),
              "shear stress [Pa]");
    EXPECT_EQ(y.text("(" + svgEl("g", "y-axis") + ")[2]/*[@class='axis-label']"),
              "vertical displacement [m]");
    EXPECT_EQ(y.number("(" + svgEl("g", "series") + ")[2]/@data-points"),
              seriesPoints(c, seeLab().shear, "vertical_displacement"));
}

TEST(Plot, WithOtherJobsDrawsTheirSameSeriesInEachPanelNamedByJob) {
    // A rooted shear with the unrooted one (`--with`): each panel holds both curves, each named
    // by its job and holding every point of that job's series.
    seeLab().need({"pullout", "shear", "rooted"});
    Client c(seeLab().server->port());
    const std::string svg = seeLab().path("with.svg");
    const CliRun r = runCommand(seeLab().cli + " plot " + seeLab().rooted + " --with " +
                                seeLab().shear + " -o " + svg);
    ASSERT_EQ(r.code, 0) << r.err;
    Xml x(svg);
    ASSERT_TRUE(x.ok()) << readAllText(svg);
    const std::string series = "(" + svgEl("g", "series") + ")";
    EXPECT_EQ(x.number("count(" + svgEl("g", "chart") + ")"), 2);
    EXPECT_EQ(x.number("count(" + svgEl("g", "series") + ")"), 4);  // 2 panels × 2 jobs
    EXPECT_EQ(x.text(series + "[1]/@data-name"), seeLab().rooted);
    EXPECT_EQ(x.text(series + "[2]/@data-name"), seeLab().shear);
    EXPECT_EQ(x.number(series + "[1]/@data-points"),
              seriesPoints(c, seeLab().rooted, "shear_stress"));
    EXPECT_EQ(x.number(series + "[2]/@data-points"),
              seriesPoints(c, seeLab().shear, "shear_stress"));
    EXPECT_EQ(x.number(series + "[4]/@data-points"),
              seriesPoints(c, seeLab().shear, "vertical_displacement"));
    EXPECT_EQ(x.number("count(//*[local-name()='text' and @class='legend'])"), 4);
    // A job without the series (a shear has no force_displacement): not found, exit 4.
    const CliRun missing = runCommand(seeLab().cli + " plot " + seeLab().pullout + " --with " +
                                      seeLab().shear + " -o " + seeLab().path("none.svg"));
    EXPECT_EQ(missing.code, 4) << missing.err;
    // A scene has no curves to add: a usage error naming the flag.
    const CliRun scene = runCommand(seeLab().cli + " plot " + seeLab().rooted +
                                    " --series roots --with " + seeLab().shear + " -o -");
    EXPECT_EQ(scene.code, 2);
    EXPECT_NE(scene.err.find("--with"), std::string::npos) << scene.err;
}

TEST(Plot, ASweepsMetricAgainstItsAxisWithErrorBarsOverSeeds) {
    seeLab().need({"sweep"});
    const std::string svg = seeLab().path("sweep.svg");
    const CliRun r =
        runCommand(seeLab().cli + " plot " + seeLab().sweep + " --series coordination -o " + svg);
    ASSERT_EQ(r.code, 0) << r.err;
    Xml x(svg);
    ASSERT_TRUE(x.ok());
    EXPECT_EQ(x.text(svgEl("g", "x-axis") + "/*[@class='axis-label']"), "specimen.porosity");
    EXPECT_EQ(x.text(svgEl("g", "y-axis") + "/*[@class='axis-label']"),
              "coordination [-], mean ± s.e.");
    EXPECT_EQ(x.number("count(" + svgEl("circle", "point") + ")"), 2);  // two porosities
    EXPECT_EQ(x.number("count(" + svgEl("line", "error-bar") + ")"), 2);
    const CliRun bad = runCommand(seeLab().cli + " plot " + seeLab().sweep + " --series nosuch");
    EXPECT_EQ(bad.code, 4);
    EXPECT_NE(bad.err.find("coordination"), std::string::npos) << bad.err;  // lists the metrics
    // A job that failed has nothing to plot or export: said, with exit 4.
    Client c(seeLab().server->port());
    const std::string failedJob = c.submitOk(specimenSpec(kFailingSpecimen));
    ASSERT_EQ(c.waitFinal(failedJob), v1::JOB_STATE_FAILED);
    const CliRun nothing = runCommand(seeLab().cli + " plot " + failedJob);
    EXPECT_EQ(nothing.code, 4);
    EXPECT_NE(nothing.err.find("is FAILED: it has nothing to plot"), std::string::npos)
        << nothing.err;
    EXPECT_EQ(runCommand(seeLab().cli + " export " + failedJob + " --format csv").code, 4);
    // A sweep has no state of its own to stream.
    const Streamed state = stream(c, seeLab().sweep);
    EXPECT_EQ(state.status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
    EXPECT_NE(state.status.error_message().find("is a sweep"), std::string::npos);
}

/// Headless Chromium renders the growth's root system as a picture that is not blank.
void expectRenderedByChromium() {
    const std::string svg = seeLab().path("render.svg"), png = seeLab().path("render.png");
    ASSERT_EQ(runCommand(seeLab().cli + " plot " + seeLab().growth + " -o " + svg).code, 0);
    const CliRun shot = runCommand(
        "chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
        "--user-data-dir=" +
        seeLab().path("chromium-profile") +  // CI may have no $HOME
        " --window-size=810,670 --screenshot=" + png + " file://" + svg);
    ASSERT_EQ(shot.code, 0) << shot.err;
    // Colours the PNG holds, counted with VTK's PNG reader (python3-vtk9): white and more.
    const CliRun colours = runCommand(
        "/usr/bin/python3 -c \"import vtk\n"
        "r = vtk.vtkPNGReader(); r.SetFileName('" +
        png +
        "'); r.Update()\n"
        "a = r.GetOutput().GetPointData().GetScalars(); seen = set(); dark = 0\n"
        "for i in range(a.GetNumberOfTuples()):\n"
        " t = a.GetTuple(i)[:3]; seen.add(t); dark += sum(t) < 600\n"
        "print(a.GetNumberOfTuples(), len(seen), dark)\"");
    ASSERT_EQ(colours.code, 0) << colours.err;
    long pixels = 0, distinct = 0, dark = 0;
    std::istringstream(colours.out) >> pixels >> distinct >> dark;
    EXPECT_EQ(pixels, 810L * 670L);         // the root system's page: a 560 px box and margins
    EXPECT_GT(distinct, 5) << colours.out;  // background, grains, root, axes, text, antialiasing
    EXPECT_GT(dark, 500) << colours.out;    // the root, the axes and the labels are drawn
}

/// The growth's RSML is valid against the RSML 1.0 schema and says what the growth grew.
void expectValidRsml() {
    const std::string rsml = seeLab().path("roots.rsml");
    const CliRun r =
        runCommand(seeLab().cli + " export " + seeLab().growth + " --format rsml -o " + rsml);
    ASSERT_EQ(r.code, 0) << r.err;
    const CliRun valid = runCommand("xmllint --noout --schema " RHIZO_RSML_XSD " " + rsml);
    EXPECT_EQ(valid.code, 0) << valid.err;
    Xml x(rsml);
    ASSERT_TRUE(x.ok());
    EXPECT_EQ(x.text("/rsml/metadata/unit"), "mm");
    EXPECT_EQ(x.text("/rsml/metadata/file-key"), seeLab().growth);
    const double points = x.number("count(//root/geometry/polyline/point)");
    EXPECT_GE(points, 3);
    EXPECT_EQ(x.number("count(//function[@name='diameter']/sample)"), points);
    // The diameter is 3 mm at the base (growthSpec's root: 0.003 m).
    EXPECT_NEAR(x.number("(//function[@name='diameter']/sample)[1]/@value"), 3.0, 0.3);
    // A specimen has no root system: not found.
    EXPECT_EQ(runCommand(seeLab().cli + " export " + seeLab().specimen + " --format rsml").code, 4);
}

/// The growth's VTK files read back with VTK's own readers, with the stream's counts and values.
void expectVtkReadBack() {
    Client c(seeLab().server->port());
    const std::string dir = seeLab().path("vtk");
    const CliRun r =
        runCommand(seeLab().cli + " export " + seeLab().growth + " --format vtk -o " + dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const Streamed state = stream(c, seeLab().growth);
    v1::GetTrajectoryRequest tr;
    tr.set_id(seeLab().growth);
    v1::GetTrajectoryResponse roots;
    auto ctx = c.context();
    ASSERT_TRUE(c.stub().GetTrajectory(ctx.get(), tr, &roots).ok());
    ASSERT_EQ(roots.roots_size(), 1);
    const std::string g = dir + "/" + seeLab().growth;
    const CliRun read = runCommand(
        "/usr/bin/python3 -c \"import vtk\n"
        "def rd(f):\n r = vtk.vtkXMLPolyDataReader(); r.SetFileName(f); r.Update(); "
        "return r.GetOutput()\n"
        "g = rd('" +
        g + "-grains.vtp'); t = rd('" + g +
        "-roots.vtp')\n"
        "import xml.etree.ElementTree as et, os\n"
        "pvd = [rd(os.path.join('" +
        dir +
        "', e.get('file'))).GetNumberOfPoints()"
        " for e in et.parse('" +
        g +
        ".pvd').iter('DataSet')]\n"
        "d = g.GetPointData()\n"
        "print(g.GetNumberOfPoints(), g.GetNumberOfVerts(), d.GetArray('radius').GetValue(0),"
        " d.GetArray('displacement').GetNumberOfComponents(), d.GetArray('velocity') is not None,"
        " t.GetNumberOfLines(), t.GetNumberOfPoints(),"
        " t.GetPointData().GetArray('radius').GetValue(0),"
        " pvd == [g.GetNumberOfPoints()] * 2 + [t.GetNumberOfPoints()])\"");
    ASSERT_EQ(read.code, 0) << read.err;
    std::istringstream in(read.out);
    long points = 0, verts = 0, comps = 0, lines = 0, nodes = 0;
    double radius = 0.0, rootRadius = 0.0;
    std::string hasVelocity, pvdListsAll;
    in >> points >> verts >> radius >> comps >> hasVelocity >> lines >> nodes >> rootRadius >>
        pvdListsAll;
    EXPECT_EQ(points, state.header.grains()) << read.out;
    EXPECT_EQ(verts, points);
    EXPECT_DOUBLE_EQ(radius, state.blocks.at(0).radius_m(0));
    EXPECT_EQ(comps, 3);
    EXPECT_EQ(hasVelocity, "True");
    EXPECT_EQ(lines, 1);
    EXPECT_EQ(nodes, roots.roots(0).nodes_size());
    EXPECT_DOUBLE_EQ(rootRadius, roots.roots(0).nodes(0).radius_m());
    // The .pvd lists, readable, the specimen's grains, then the growth's grains and its roots.
    EXPECT_EQ(pvdListsAll, "True");
}

TEST(Plot, AGrowthsRootSystemAndItsSoilsDisplacementFieldRenderInChromium) {
    seeLab().need({"growth"});
    const std::string roots = seeLab().path("roots.svg");
    ASSERT_EQ(runCommand(seeLab().cli + " plot " + seeLab().growth + " -o " + roots).code, 0);
    Xml r(roots);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.number("count(" + svgEl("rect", "box") + ")"), 1);
    EXPECT_EQ(r.number("count(" + svgEl("polyline", "root") + ")"), 1);
    EXPECT_GE(r.number("//*[@data-order='0']/@data-nodes"), 3);
    EXPECT_EQ(r.text(svgEl("g", "y-axis") + "/*[@class='axis-label']"), "y [m]");

    Client c(seeLab().server->port());
    const Streamed state = stream(c, seeLab().growth);
    const std::string field = seeLab().path("field.svg");
    const CliRun f = runCommand(seeLab().cli + " plot " + seeLab().growth +
                                " --series displacement -o " + field);
    ASSERT_EQ(f.code, 0) << f.err;
    Xml x(field);
    ASSERT_TRUE(x.ok());
    EXPECT_EQ(x.number(svgEl("g", "grains") + "/@data-points"), state.header.grains());
    EXPECT_EQ(x.number("count(" + svgEl("circle", "grain") + ")"), state.header.grains());
    EXPECT_EQ(x.text(svgEl("g", "colorbar") + "/*[@class='axis-label']"), "|displacement| [m]");
    // A specimen has no displacement: said, with exit 4 (not found).
    const CliRun none =
        runCommand(seeLab().cli + " plot " + seeLab().specimen + " --series displacement");
    EXPECT_EQ(none.code, 4);
    EXPECT_NE(none.err.find("no displacement"), std::string::npos) << none.err;
    expectRenderedByChromium();
}

TEST(Export, AGrowthAsRsmlValidAgainstItsSchemaAndAsVtkThatVtkReadsBack) {
    seeLab().need({"growth"});
    expectValidRsml();
    expectVtkReadBack();
}

TEST(Export, CsvOfSeriesTrajectoriesAndGrains) {
    seeLab().need({"pullout"});
    Client c(seeLab().server->port());
    const CliRun series = runCommand(seeLab().cli + " export " + seeLab().pullout +
                                     " --format csv --series force_displacement -o -");
    ASSERT_EQ(series.code, 0) << series.err;
    std::istringstream in(series.out);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header, "series,x_name,x_unit,y_name,y_unit,x,y");
    long rows = 0;
    for (std::string line; std::getline(in, line);) {
        EXPECT_EQ(line.rfind("force_displacement,displacement,m,pull_force,N/m,", 0), 0u) << line;
        ++rows;
    }
    EXPECT_EQ(rows, seriesPoints(c, seeLab().pullout, "force_displacement"));
    const CliRun traj = runCommand(seeLab().cli + " export " + seeLab().growth +
                                   " --format csv --series trajectory -o -");
    ASSERT_EQ(traj.code, 0) << traj.err;
    EXPECT_EQ(traj.out.rfind("root,parent,order,node,x_m,y_m,z_m,radius_m\n0,-1,0,0,", 0), 0u)
        << traj.out.substr(0, 200);
    const CliRun grains = runCommand(seeLab().cli + " export " + seeLab().pullout +
                                     " --format csv --series grains -o -");
    ASSERT_EQ(grains.code, 0) << grains.err;
    EXPECT_EQ(grains.out.rfind("id,x_m,y_m,radius_m,vx_m_per_s,vy_m_per_s,ux_m,uy_m\n", 0), 0u)
        << grains.out.substr(0, 200);
    long lines = 0;
    for (char ch : grains.out) lines += ch == '\n';
    EXPECT_EQ(lines - 1, stream(c, seeLab().pullout).header.grains());
}

/// The points and lines of a VTK .vtp file, read back with VTK's own reader.
std::pair<long, long> vtpCounts(const std::string& file) {
    const CliRun read = runCommand(
        "/usr/bin/python3 -c \"import vtk\n"
        "r = vtk.vtkXMLPolyDataReader(); r.SetFileName('" +
        file +
        "'); r.Update(); o = r.GetOutput()\nprint(o.GetNumberOfPoints(), o.GetNumberOfLines())\"");
    EXPECT_EQ(read.code, 0) << read.err;
    std::istringstream in(read.out);
    long points = -1, lines = -1;
    in >> points >> lines;
    return {points, lines};
}

TEST(Export, APulloutsAndARootedShearsRootsAreThoseOfTheirFinalStates) {
    seeLab().need({"pullout", "rooted"});
    Client c(seeLab().server->port());
    const v1::GetTrajectoryResponse grown = trajectory(c, seeLab().growth);
    const v1::GetTrajectoryResponse pulled = trajectory(c, seeLab().pullout);
    ASSERT_EQ(grown.roots_size(), 1);
    ASSERT_EQ(pulled.roots_size(), 1);
    const int nodes = grown.roots(0).nodes_size();
    ASSERT_EQ(pulled.roots(0).nodes_size(), nodes);
    // The clamp moved the root's base by more than the displacement at the peak and by the
    // pull's 3 mm (fastPulloutSpec; the pull stops at the first step past it, 1 % covers that
    // step): the polyline is the pulled root, not the grown one.
    const auto& a = grown.roots(0).nodes(0);
    const auto& b = pulled.roots(0).nodes(0);
    const double moved = std::hypot(b.x_m() - a.x_m(), b.y_m() - a.y_m());
    EXPECT_GE(moved, metric(c, seeLab().pullout, "displacement_at_peak_m"));
    EXPECT_LE(moved, 0.003 * 1.01);
    EXPECT_GT(b.y_m(), a.y_m());  // pulled up, out of the soil

    const std::string dir = seeLab().path("pull-vtk");
    const CliRun vtk =
        runCommand(seeLab().cli + " export " + seeLab().pullout + " --format vtk -o " + dir);
    ASSERT_EQ(vtk.code, 0) << vtk.err;
    EXPECT_EQ(vtpCounts(dir + "/" + seeLab().pullout + "-roots.vtp"),
              std::make_pair(long{nodes}, 1L));
    const CliRun csv = runCommand(seeLab().cli + " export " + seeLab().pullout +
                                  " --format csv --series trajectory -o -");
    ASSERT_EQ(csv.code, 0) << csv.err;
    const auto rows = textLines(csv.out);
    ASSERT_EQ(static_cast<int>(rows.size()), nodes + 1) << csv.out;
    char first[128];
    std::snprintf(first, sizeof first, "0,-1,0,0,%.17g,%.17g,", b.x_m(), b.y_m());
    EXPECT_EQ(rows[1].rfind(first, 0), 0u) << rows[1];

    // The rooted shear's root, sheared with its soil; the unrooted control has none.
    const v1::GetTrajectoryResponse sheared = trajectory(c, seeLab().rooted);
    ASSERT_EQ(sheared.roots_size(), 1);
    EXPECT_EQ(sheared.roots(0).nodes_size(), nodes);
    std::string control;
    const v1::Job rootedJob = c.get(seeLab().rooted);
    for (const auto& in : rootedJob.input_ids())
        if (c.get(in).kind() == v1::JOB_KIND_SHEAR) control = in;
    ASSERT_FALSE(control.empty());
    EXPECT_EQ(trajectory(c, control).roots_size(), 0);
    const std::string shearDir = seeLab().path("shear-vtk");
    const CliRun sv =
        runCommand(seeLab().cli + " export " + seeLab().rooted + " --format vtk -o " + shearDir);
    ASSERT_EQ(sv.code, 0) << sv.err;
    EXPECT_EQ(vtpCounts(shearDir + "/" + seeLab().rooted + "-roots.vtp"),
              std::make_pair(long{nodes}, 1L));
}

/// Renames the artefact `role` of job `id` to `to` in the server's database (as a growth from
/// before rhizo-0.3.0 has no displacement artefact).
void renameArtefact(const std::string& id, const std::string& role, const std::string& to) {
    auto db = Db::open(seeLab().path("see.db"));
    ASSERT_TRUE(db) << db.status().message();
    auto q = (*db)->prepare("UPDATE artefacts SET role = ? WHERE job_id = ? AND role = ?");
    ASSERT_TRUE(q);
    q->bind(1, to).bind(2, std::int64_t{std::stoll(id.substr(2))}).bind(3, role);
    ASSERT_TRUE(q->run()) << q->status().message();
}

TEST(StreamState, AGrowthsDisplacementIsItsArtefactsAndAnOlderGrowthsIsFromTheTwoStates) {
    seeLab().need({"growth"});
    Client c(seeLab().server->port());
    v1::GetDisplacementRequest req;
    req.set_id(seeLab().growth);
    v1::DisplacementField field;
    {
        auto ctx = c.context();
        ASSERT_TRUE(c.stub().GetDisplacement(ctx.get(), req, &field).ok());
    }
    const Streamed s = stream(c, seeLab().growth);
    ASSERT_TRUE(s.status.ok()) << s.status.error_message();
    EXPECT_EQ(s.header.displacement_source(), "artefact");
    EXPECT_EQ(s.header.displacement_reference_id(), seeLab().specimen);
    ASSERT_EQ(field.grain_id_size(), s.header.grains());
    for (int k = 0; k < field.grain_id_size(); ++k) {
        const auto& u = s.displacement.at(static_cast<int>(field.grain_id(k)));
        EXPECT_EQ(u[0], field.dx_m(k));
        EXPECT_EQ(u[1], field.dy_m(k));
    }
    // The plot draws the artefact: its grains, at their positions before the growth.
    const std::string svg = seeLab().path("artefact.svg");
    const CliRun plot =
        runCommand(seeLab().cli + " plot " + seeLab().growth + " --series displacement -o " + svg);
    ASSERT_EQ(plot.code, 0) << plot.err;
    Xml x(svg);
    ASSERT_TRUE(x.ok());
    EXPECT_NE(x.text("//*[@class='title']").find("(its displacement artefact)"), std::string::npos)
        << x.text("//*[@class='title']");
    EXPECT_EQ(x.number(svgEl("g", "grains") + "/@data-points"), field.grain_id_size());

    // Without the artefact (a growth from before rhizo-0.3.0): from the two states, the same.
    renameArtefact(seeLab().growth, "displacement", "displacement-hidden");
    {
        auto ctx = c.context();
        v1::DisplacementField none;
        EXPECT_EQ(c.stub().GetDisplacement(ctx.get(), req, &none).error_code(),
                  grpc::StatusCode::NOT_FOUND);
    }
    const Streamed old = stream(c, seeLab().growth);
    ASSERT_TRUE(old.status.ok()) << old.status.error_message();
    EXPECT_EQ(old.header.displacement_source(), "states");
    EXPECT_EQ(old.header.displacement_reference_id(), seeLab().specimen);
    for (int k = 0; k < field.grain_id_size(); ++k) {
        const auto& u = old.displacement.at(static_cast<int>(field.grain_id(k)));
        EXPECT_DOUBLE_EQ(u[0], field.dx_m(k));
        EXPECT_DOUBLE_EQ(u[1], field.dy_m(k));
    }
    const CliRun fallback =
        runCommand(seeLab().cli + " plot " + seeLab().growth + " --series displacement -o " + svg);
    EXPECT_EQ(fallback.code, 0) << fallback.err;
    Xml y(svg);
    EXPECT_NE(y.text("//*[@class='title']").find("since " + seeLab().specimen), std::string::npos)
        << y.text("//*[@class='title']");
    renameArtefact(seeLab().growth, "displacement-hidden", "displacement");
}

}  // namespace
}  // namespace rhizo::server::testing
