#include "client/cli/svg_writer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace rhizo::cli {

namespace {

std::string px(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    std::string s = buf;
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s == "-0" ? "0" : s;
}

std::string classAttr(const std::string& cssClass) {
    return cssClass.empty() ? "" : " class=\"" + xmlEscape(cssClass) + "\"";
}

}  // namespace

std::string xmlEscape(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string shortNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::vector<double> niceTicks(double lo, double hi, int count) {
    if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
    const double raw = (hi - lo) / std::max(1, count);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        step = m * mag;
        if (step >= raw) break;
    }
    std::vector<double> ticks;
    const double first = std::ceil(lo / step - 1e-9);
    for (double k = first; k * step <= hi + 1e-9 * step; k += 1.0) {
        ticks.push_back(k == 0.0 ? 0.0 : k * step);  // whole multiples: no drift, no −0
    }
    return ticks;
}

std::string viridis(double t) {
    static constexpr std::array<std::array<int, 3>, 9> kStops = {{{68, 1, 84},
                                                                  {71, 44, 122},
                                                                  {59, 81, 139},
                                                                  {44, 113, 142},
                                                                  {33, 144, 141},
                                                                  {39, 173, 129},
                                                                  {92, 200, 99},
                                                                  {170, 220, 50},
                                                                  {253, 231, 37}}};
    const double u = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 8.0;
    const auto k = static_cast<std::size_t>(std::min(7.0, std::floor(u)));
    const double f = u - static_cast<double>(k);
    char buf[8];
    int c[3];
    for (int i = 0; i < 3; ++i) {
        c[i] = static_cast<int>(std::lround(kStops[k][i] + f * (kStops[k + 1][i] - kStops[k][i])));
    }
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
    return buf;
}

SvgWriter::SvgWriter(double width, double height) : width_(width), height_(height) {
    rect(0, 0, width, height, "#ffffff", "none", "background");
}

void SvgWriter::beginGroup(const std::string& cssClass,
                           const std::vector<std::pair<std::string, std::string>>& data) {
    body_ += "<g" + classAttr(cssClass);
    for (const auto& [k, v] : data) body_ += " data-" + k + "=\"" + xmlEscape(v) + "\"";
    body_ += ">\n";
    ++open_;
}

void SvgWriter::endGroup() {
    if (open_ == 0) return;
    body_ += "</g>\n";
    --open_;
}

void SvgWriter::line(double x1, double y1, double x2, double y2, const std::string& stroke,
                     double width, const std::string& cssClass) {
    body_ += "<line" + classAttr(cssClass) + " x1=\"" + px(x1) + "\" y1=\"" + px(y1) + "\" x2=\"" +
             px(x2) + "\" y2=\"" + px(y2) + "\" stroke=\"" + stroke + "\" stroke-width=\"" +
             px(width) + "\"/>\n";
}

void SvgWriter::polyline(const std::vector<std::pair<double, double>>& points,
                         const std::string& stroke, double width, const std::string& cssClass) {
    body_ += "<polyline" + classAttr(cssClass) + " fill=\"none\" stroke=\"" + stroke +
             "\" stroke-width=\"" + px(width) + "\" stroke-linejoin=\"round\" points=\"";
    for (std::size_t k = 0; k < points.size(); ++k) {
        if (k > 0) body_ += ' ';
        body_ += px(points[k].first);
        body_ += ',';
        body_ += px(points[k].second);
    }
    body_ += "\"/>\n";
}

void SvgWriter::circle(double cx, double cy, double r, const std::string& fill,
                       const std::string& cssClass, const std::string& stroke) {
    body_ += "<circle" + classAttr(cssClass) + " cx=\"" + px(cx) + "\" cy=\"" + px(cy) + "\" r=\"" +
             px(r) + "\" fill=\"" + fill + "\"" +
             (stroke == "none" ? "" : " stroke=\"" + stroke + "\" stroke-width=\"0.5\"") + "/>\n";
}

void SvgWriter::rect(double x, double y, double w, double h, const std::string& fill,
                     const std::string& stroke, const std::string& cssClass) {
    body_ += "<rect" + classAttr(cssClass) + " x=\"" + px(x) + "\" y=\"" + px(y) + "\" width=\"" +
             px(w) + "\" height=\"" + px(h) + "\" fill=\"" + fill + "\"" +
             (stroke == "none" ? "" : " stroke=\"" + stroke + "\"") + "/>\n";
}

void SvgWriter::text(double x, double y, const std::string& content, const std::string& cssClass,
                     const std::string& anchor, double size, double angleDeg) {
    body_ += "<text" + classAttr(cssClass) + " x=\"" + px(x) + "\" y=\"" + px(y) +
             "\" font-family=\"sans-serif\" font-size=\"" + px(size) + "\" text-anchor=\"" +
             anchor + "\"";
    if (angleDeg != 0.0) {
        body_ += " transform=\"rotate(" + px(angleDeg) + " " + px(x) + " " + px(y) + ")\"";
    }
    body_ += '>';
    body_ += xmlEscape(content);
    body_ += "</text>\n";
}

std::string SvgWriter::finish() const {
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + px(width_) +
           "\" height=\"" + px(height_) + "\" viewBox=\"0 0 " + px(width_) + " " + px(height_) +
           "\">\n";
    out += body_;
    for (int k = 0; k < open_; ++k) out += "</g>\n";
    out += "</svg>\n";
    return out;
}

}  // namespace rhizo::cli
