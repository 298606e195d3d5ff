#pragma once
/// The x–y charts of `rhizo plot`: one or more panels stacked, each with its axes (ticks, a
/// label with the unit), its curves and, for a sweep, markers with error bars. The SVG's
/// structure is part of the contract the tests read: every panel is a <g class="chart">, its
/// axes <g class="axis x-axis|y-axis"> holding <text class="axis-label">, every curve a
/// <g class="series" data-name=… data-points=N> with one <polyline class="curve"> of N points
/// (and, with markers, N <circle class="point"> and N <line class="error-bar">).
/// Thread-safety: pure functions.

#include <string>
#include <utility>
#include <vector>

#include "client/cli/svg_writer.hpp"

namespace rhizo::cli {

struct ChartSeries {
    std::string name;                               ///< legend text
    std::vector<std::pair<double, double>> points;  ///< data (x, y), in the axes' units
    std::vector<double> errors;  ///< ± per point in y (standard error); empty = none
    bool markers = false;        ///< a circle at every point
};

struct ChartPanel {
    std::string title;
    std::string xLabel, yLabel;  ///< with the unit: "displacement [m]"
    std::vector<ChartSeries> series;
};

/// "name [unit]", or the name alone for an empty unit ("1" reads as "[-]").
std::string axisLabel(const std::string& name, const std::string& unit);

/// Draws `panel` into the rectangle (x, y, w, h) px of `svg`.
void drawChart(SvgWriter& svg, const ChartPanel& panel, double x, double y, double w, double h);

/// A document of the panels stacked vertically, 720 px wide.
std::string chartsSvg(const std::vector<ChartPanel>& panels);

}  // namespace rhizo::cli
