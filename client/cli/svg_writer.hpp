#pragma once
/// A small SVG 1.1 writer: the elements `rhizo plot` draws (lines, polylines, circles,
/// rectangles, text, groups), attribute values escaped, numbers printed compactly. Coordinates
/// are SVG user units (pixels), y down. Thread-safety: one writer per document.

#include <string>
#include <utility>
#include <vector>

namespace rhizo::cli {

class SvgWriter {
  public:
    /// A document of `width` × `height` px with a white background.
    SvgWriter(double width, double height);

    /// Opens a <g> with a class (and an optional `data-*` pair, e.g. {"points", "12"}).
    void beginGroup(const std::string& cssClass,
                    const std::vector<std::pair<std::string, std::string>>& data = {});
    void endGroup();
    void line(double x1, double y1, double x2, double y2, const std::string& stroke,
              double width = 1.0, const std::string& cssClass = "");
    /// A polyline through `points` (px), drawn with `stroke`, no fill.
    void polyline(const std::vector<std::pair<double, double>>& points, const std::string& stroke,
                  double width, const std::string& cssClass);
    void circle(double cx, double cy, double r, const std::string& fill,
                const std::string& cssClass = "", const std::string& stroke = "none");
    void rect(double x, double y, double w, double h, const std::string& fill,
              const std::string& stroke = "none", const std::string& cssClass = "");
    /// Text anchored "start", "middle" or "end"; rotated by `angleDeg` about its anchor.
    void text(double x, double y, const std::string& content, const std::string& cssClass,
              const std::string& anchor = "middle", double size = 12.0, double angleDeg = 0.0);
    /// The finished document.
    std::string finish() const;

  private:
    std::string body_;
    double width_, height_;
    int open_ = 0;
};

/// `text` with &, <, >, " and ' escaped for XML.
std::string xmlEscape(const std::string& text);
/// A number in the shortest form that round-trips to 6 significant digits ("0.0025", "1e+06").
std::string shortNumber(double v);
/// About `count` round tick values (1, 2 or 5 × 10^k steps) covering [lo, hi].
std::vector<double> niceTicks(double lo, double hi, int count = 5);
/// A perceptually ordered colour (viridis, by 9 stops) for t in [0, 1], as "#rrggbb".
std::string viridis(double t);

}  // namespace rhizo::cli
