#include "client/cli/export_rsml.hpp"

#include <cstdio>
#include <map>
#include <vector>

#include "client/cli/svg_writer.hpp"

namespace rhizo::cli {

namespace {

constexpr double kMm = 1e3;  ///< mm per m

std::string fixed(double v, int digits = 6) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

std::string point(const v1::TrajectoryNode& n, int dimension) {
    std::string p = "<point x=\"" + fixed(n.x_m() * kMm) + "\" y=\"" + fixed(n.y_m() * kMm) + "\"";
    if (dimension == 3) p += " z=\"" + fixed(n.z_m() * kMm) + "\"";
    return p + "/>";
}

struct Tree {
    const v1::GetTrajectoryResponse& roots;
    std::map<int, std::vector<int>> children;  ///< root index → its laterals (positions)
    std::map<int, int> at;                     ///< root index → position in roots
    int dimension;
};

/// The nodes a root's polyline has: its own, after its parent's attach node when it has fewer
/// than two (RSML wants two points), repeated if still one.
std::vector<v1::TrajectoryNode> polylineOf(const Tree& t, const v1::RootPolyline& r) {
    std::vector<v1::TrajectoryNode> nodes(r.nodes().begin(), r.nodes().end());
    if (nodes.size() < 2 && r.parent() >= 0 && t.at.count(r.parent())) {
        const auto& p = t.roots.roots(t.at.at(r.parent()));
        if (r.attach_node() >= 0 && r.attach_node() < p.nodes_size()) {
            nodes.insert(nodes.begin(), p.nodes(r.attach_node()));
        }
    }
    while (!nodes.empty() && nodes.size() < 2) nodes.push_back(nodes.back());
    return nodes;
}

void writeRoot(const Tree& t, int position, int depth, std::string& out) {
    const v1::RootPolyline& r = t.roots.roots(position);
    const std::string pad(static_cast<std::size_t>(2 * depth), ' ');
    out += pad + "<root id=\"root-" + std::to_string(r.root()) + "\" label=\"" +
           (r.order() == 0 ? "primary" : "lateral") + "\">\n";
    out += pad + "  <properties><order>" + std::to_string(r.order()) + "</order><length>" +
           fixed(r.length_m() * kMm) + "</length><tortuosity>" + fixed(r.tortuosity()) +
           "</tortuosity></properties>\n";
    const auto nodes = polylineOf(t, r);
    out += pad + "  <geometry>\n" + pad + "    <polyline>\n";
    for (const auto& n : nodes) out += pad + "      " + point(n, t.dimension) + "\n";
    out += pad + "    </polyline>\n" + pad + "  </geometry>\n";
    out += pad + "  <functions>\n" + pad +
           "    <function name=\"diameter\" domain=\"polyline\" origin=\"base\">\n";
    for (const auto& n : nodes) {
        out += pad + "      <sample value=\"" + fixed(2.0 * n.radius_m() * kMm) + "\"/>\n";
    }
    out += pad + "    </function>\n" + pad + "  </functions>\n";
    if (auto it = t.children.find(r.root()); it != t.children.end()) {
        for (int child : it->second) writeRoot(t, child, depth + 1, out);
    }
    out += pad + "</root>\n";
}

}  // namespace

std::string rsmlDocument(const v1::GetTrajectoryResponse& roots, const RsmlMeta& meta) {
    Tree t{roots, {}, {}, meta.dimension};
    for (int k = 0; k < roots.roots_size(); ++k) t.at[roots.roots(k).root()] = k;
    std::vector<int> primaries;
    for (int k = 0; k < roots.roots_size(); ++k) {
        const auto& r = roots.roots(k);
        if (r.parent() >= 0 && t.at.count(r.parent()))
            t.children[r.parent()].push_back(k);
        else
            primaries.push_back(k);
    }
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<rsml>\n  <metadata>\n";
    out += "    <version>1</version>\n    <unit>mm</unit>\n    <resolution>1</resolution>\n";
    out += "    <last-modified>" + xmlEscape(meta.lastModified) + "</last-modified>\n";
    out += "    <software>rhizo</software>\n    <user>" + xmlEscape(meta.user) + "</user>\n";
    out += "    <file-key>" + xmlEscape(meta.fileKey) + "</file-key>\n";
    out +=
        "    <property-definitions>\n"
        "      <property-definition><label>diameter</label><type>float</type>"
        "<unit>mm</unit></property-definition>\n"
        "      <property-definition><label>order</label><type>integer</type>"
        "</property-definition>\n"
        "      <property-definition><label>length</label><type>float</type>"
        "<unit>mm</unit></property-definition>\n"
        "      <property-definition><label>tortuosity</label><type>float</type>"
        "</property-definition>\n"
        "    </property-definitions>\n  </metadata>\n  <scene>\n";
    for (int p : primaries) {
        out += "    <plant id=\"plant-" + std::to_string(roots.roots(p).root()) + "\">\n";
        std::string body;
        writeRoot(t, p, 3, body);
        out += body + "    </plant>\n";
    }
    out += "  </scene>\n</rsml>\n";
    return out;
}

}  // namespace rhizo::cli
