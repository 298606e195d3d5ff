// The pure parts of `rhizo plot` and `rhizo export`, without a server: a root system with a
// lateral in RSML (nested in its parent, valid against the RSML 1.0 schema), a sweep's mean ±
// standard error per axis value, tick values and XML escaping.
#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <libxml/xpath.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "client/cli/export_rsml.hpp"
#include "client/cli/plot_sweep.hpp"
#include "client/cli/svg_writer.hpp"
#include "tests/service/jobs/temp_dir.hpp"

namespace rhizo::cli {
namespace {

void addNode(v1::RootPolyline& r, double x, double y, double radius) {
    auto* n = r.add_nodes();
    n->set_x_m(x);
    n->set_y_m(y);
    n->set_radius_m(radius);
}

/// A primary root of three nodes and a first-order lateral from its second node.
v1::GetTrajectoryResponse branchedRoots() {
    v1::GetTrajectoryResponse roots;
    auto* p = roots.add_roots();
    p->set_root(0);
    p->set_parent(-1);
    p->set_attach_node(-1);
    addNode(*p, 0.01, 0.02, 0.0015);
    addNode(*p, 0.01, 0.018, 0.0014);
    addNode(*p, 0.01, 0.016, 0.0013);
    auto* l = roots.add_roots();
    l->set_root(1);
    l->set_parent(0);
    l->set_attach_node(1);
    l->set_order(1);
    addNode(*l, 0.0115, 0.0175, 0.0005);  // one node: the polyline starts at the attach node
    return roots;
}

double xpathNumber(const std::string& file, const std::string& expr) {
    xmlDocPtr doc = xmlReadFile(file.c_str(), nullptr, 0);
    if (!doc) return NAN;
    xmlXPathContextPtr ctx = xmlXPathNewContext(doc);
    xmlXPathObjectPtr r = xmlXPathEvalExpression(BAD_CAST expr.c_str(), ctx);
    const double v = r ? xmlXPathCastToNumber(r) : NAN;
    if (r) xmlXPathFreeObject(r);
    xmlXPathFreeContext(ctx);
    xmlFreeDoc(doc);
    return v;
}

TEST(Rsml, ALateralIsNestedInItsParentAndTheFileIsValid) {
    server::testing::TempDir dir;
    const std::string file = dir.file("roots.rsml");
    std::ofstream(file) << rsmlDocument(branchedRoots(), {"j-2", "2026-01-02T03:04:05Z", "lab", 2});
    const std::string cmd = "xmllint --noout --schema " RHIZO_RSML_XSD " " + file + " 2>/dev/null";
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
    EXPECT_EQ(xpathNumber(file, "count(/rsml/scene/plant)"), 1);
    EXPECT_EQ(xpathNumber(file, "count(/rsml/scene/plant/root/root)"), 1);  // inside its parent
    EXPECT_EQ(xpathNumber(file, "count(/rsml/scene/plant/root/geometry/polyline/point)"), 3);
    // The lateral's polyline: the parent's attach node, then its own node (mm).
    const std::string lateral = "/rsml/scene/plant/root/root";
    EXPECT_EQ(xpathNumber(file, "count(" + lateral + "/geometry/polyline/point)"), 2);
    EXPECT_EQ(xpathNumber(file, lateral + "/geometry/polyline/point[1]/@y"), 18.0);
    EXPECT_EQ(xpathNumber(file, lateral + "/geometry/polyline/point[2]/@x"), 11.5);
    // Diameter [mm] = 2 × radius, one sample per point.
    EXPECT_EQ(xpathNumber(file, "/rsml/scene/plant/root/functions/function/sample[1]/@value"), 3.0);
    EXPECT_EQ(xpathNumber(file, lateral + "/functions/function/sample[2]/@value"), 1.0);
    EXPECT_EQ(xpathNumber(file, "count(" + lateral + "/functions/function/sample)"), 2);
}

void addSeries(v1::GetSeriesResponse& r, const std::string& name, const std::string& unit,
               const std::vector<std::pair<double, double>>& points) {
    auto* s = r.add_series();
    s->set_name(name);
    s->set_y_unit(unit);
    for (const auto& [x, y] : points) {
        auto* p = s->add_points();
        p->set_x(x);
        p->set_y(y);
    }
}

TEST(SweepPanel, MeanAndStandardErrorOverTheSeedsPerAxisValue) {
    // Children 11–14: diameter 2 mm (seeds 1, 2) and 3 mm (seeds 1, 2).
    v1::GetSeriesResponse summary;
    addSeries(summary, "axis:growth.roots[0].diameter_m", "",
              {{11, 0.002}, {12, 0.002}, {13, 0.003}, {14, 0.003}});
    addSeries(summary, "axis:specimen.seed", "", {{11, 1}, {12, 2}, {13, 1}, {14, 2}});
    addSeries(summary, "metric:peak_force", "N/m", {{11, 10}, {12, 14}, {13, 20}, {14, 20}});
    ChartPanel panel;
    std::string error;
    ASSERT_TRUE(sweepPanel(summary, "", "", &panel, &error)) << error;
    EXPECT_EQ(panel.xLabel, "growth.roots[0].diameter_m");  // the first axis that is no seed
    EXPECT_EQ(panel.yLabel, "peak force [N/m], mean ± s.e.");
    ASSERT_EQ(panel.series.size(), 1u);
    const ChartSeries& s = panel.series[0];
    ASSERT_EQ(s.points.size(), 2u);
    EXPECT_EQ(s.points[0], std::make_pair(0.002, 12.0));
    EXPECT_EQ(s.points[1], std::make_pair(0.003, 20.0));
    EXPECT_DOUBLE_EQ(s.errors[0], 2.0);  // s = 2√2, s/√2 = 2
    EXPECT_DOUBLE_EQ(s.errors[1], 0.0);
    // Over the seed axis instead: the two diameters averaged per seed.
    ChartPanel bySeed;
    ASSERT_TRUE(sweepPanel(summary, "metric:peak_force", "specimen.seed", &bySeed, &error));
    ASSERT_EQ(bySeed.series.at(0).points.size(), 2u);
    EXPECT_EQ(bySeed.series[0].points[0], std::make_pair(1.0, 15.0));
    EXPECT_EQ(bySeed.series[0].points[1], std::make_pair(2.0, 17.0));
    EXPECT_DOUBLE_EQ(bySeed.series[0].errors[0], 5.0);  // 10, 20: s = √50, s/√2 = 5
    EXPECT_DOUBLE_EQ(bySeed.series[0].errors[1], 3.0);  // 14, 20: s = √18, s/√2 = 3
    EXPECT_FALSE(sweepPanel(summary, "nosuch", "", &panel, &error));
    EXPECT_NE(error.find("its metrics: peak_force"), std::string::npos) << error;
}

TEST(SweepPanel, SeveralMetricsGiveOnePanelEachAgainstTheSameAxis) {
    // Children 11–13: diameters 2, 3, 3 mm; two metrics; the study's figure of a sweep.
    v1::GetSeriesResponse summary;
    addSeries(summary, "axis:growth.roots[0].diameter_m", "",
              {{11, 0.002}, {12, 0.003}, {13, 0.003}});
    addSeries(summary, "axis:specimen.seed", "", {{11, 1}, {12, 1}, {13, 2}});
    addSeries(summary, "metric:porosity_reduction_ratio_r2_4", "1",
              {{11, 0.1}, {12, 0.2}, {13, 0.4}});
    addSeries(summary, "metric:heave_mean", "m", {{11, 1e-4}, {12, 3e-4}, {13, 5e-4}});
    std::vector<ChartPanel> panels;
    std::string error;
    ASSERT_TRUE(
        sweepPanels(summary, "heave_mean,porosity_reduction_ratio_r2_4", "", &panels, &error))
        << error;
    ASSERT_EQ(panels.size(), 2u);
    EXPECT_EQ(panels[0].yLabel, "heave mean [m], mean ± s.e.");
    EXPECT_EQ(panels[1].series.at(0).name, "porosity_reduction_ratio_r2_4");
    for (const ChartPanel& p : panels) EXPECT_EQ(p.xLabel, "growth.roots[0].diameter_m");
    ASSERT_EQ(panels[1].series[0].points.size(), 2u);
    EXPECT_DOUBLE_EQ(panels[1].series[0].points[1].second, 0.3);  // (0.2 + 0.4) / 2
    EXPECT_DOUBLE_EQ(panels[1].series[0].errors[1], 0.1);         // s = √0.02, s/√2 = 0.1
    EXPECT_DOUBLE_EQ(panels[0].series[0].points[0].second, 1e-4);
    // No list: the first metric alone, as before.
    panels.clear();
    ASSERT_TRUE(sweepPanels(summary, "", "", &panels, &error)) << error;
    ASSERT_EQ(panels.size(), 1u);
    EXPECT_EQ(panels[0].series.at(0).name, "porosity_reduction_ratio_r2_4");
    // A metric not in the summary is refused with the choices.
    panels.clear();
    EXPECT_FALSE(sweepPanels(summary, "heave_mean,nosuch", "", &panels, &error));
    EXPECT_NE(error.find("no metric 'nosuch'"), std::string::npos) << error;
}

TEST(SvgWriter, TicksAreRoundAndTextIsEscaped) {
    const std::vector<double> expected{0.0, 0.001, 0.002, 0.003};  // steps of 1, 2 or 5 × 10^k
    const auto small = niceTicks(0.0, 0.003, 5);
    ASSERT_EQ(small.size(), expected.size());
    for (std::size_t k = 0; k < small.size(); ++k) EXPECT_NEAR(small[k], expected[k], 1e-15);
    const auto ticks = niceTicks(-3.0, 17.0, 4);
    EXPECT_EQ(ticks, (std::vector<double>{0.0, 5.0, 10.0, 15.0}));
    EXPECT_EQ(xmlEscape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    EXPECT_EQ(viridis(0.0), "#440154");
    EXPECT_EQ(viridis(1.0), "#fde725");
}

}  // namespace
}  // namespace rhizo::cli
