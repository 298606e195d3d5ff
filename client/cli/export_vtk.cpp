#include "client/cli/export_vtk.hpp"

#include <cstdint>
#include <cstdio>
#include <type_traits>

namespace rhizo::cli {

namespace {

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

const char* kHeader =
    "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
    "byte_order=\"LittleEndian\">\n  <PolyData>\n";
const char* kFooter = "  </PolyData>\n</VTKFile>\n";

/// A DataArray of `comps` components from `values` (d per entry, padded to 3 when comps is 3).
std::string vectorArray(const std::string& name, const std::vector<double>& values, int d) {
    std::string out = "        <DataArray type=\"Float64\" Name=\"" + name +
                      "\" NumberOfComponents=\"3\" format=\"ascii\">\n         ";
    const std::size_t n = values.size() / static_cast<std::size_t>(d);
    for (std::size_t k = 0; k < n; ++k) {
        for (int a = 0; a < 3; ++a) {
            out += ' ';
            out += a < d ? num(values[k * static_cast<std::size_t>(d) + a]) : std::string("0");
        }
        if (k % 4 == 3) out += "\n         ";
    }
    return out + "\n        </DataArray>\n";
}

template <class T>
std::string scalarArray(const std::string& type, const std::string& name,
                        const std::vector<T>& values) {
    std::string out = "        <DataArray type=\"" + type + "\" Name=\"" + name +
                      "\" format=\"ascii\">\n         ";
    for (std::size_t k = 0; k < values.size(); ++k) {
        out += ' ';
        if constexpr (std::is_floating_point_v<T>)
            out += num(values[k]);
        else
            out += std::to_string(values[k]);
        if (k % 12 == 11) out += "\n         ";
    }
    return out + "\n        </DataArray>\n";
}

}  // namespace

std::string grainsVtp(const StateData& s) {
    const std::size_t n = s.grains();
    std::string out = kHeader;
    out += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" +
           std::to_string(n) + "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    out += "      <PointData Scalars=\"radius\">\n";
    out += scalarArray("Int32", "id", s.id);
    out += scalarArray("Float64", "radius", s.radius);
    out += vectorArray("velocity", s.velocity, s.dimension());
    if (!s.displacement.empty()) out += vectorArray("displacement", s.displacement, s.dimension());
    out += "      </PointData>\n      <Points>\n";
    out += vectorArray("Points", s.position, s.dimension());
    out += "      </Points>\n      <Verts>\n";
    std::vector<std::int64_t> connectivity(n), offsets(n);
    for (std::size_t k = 0; k < n; ++k) {
        connectivity[k] = static_cast<std::int64_t>(k);
        offsets[k] = static_cast<std::int64_t>(k + 1);
    }
    out += scalarArray("Int64", "connectivity", connectivity);
    out += scalarArray("Int64", "offsets", offsets);
    out += "      </Verts>\n    </Piece>\n";
    return out + kFooter;
}

std::string rootsVtp(const v1::GetTrajectoryResponse& roots) {
    std::vector<double> points, radius;
    std::vector<std::int64_t> connectivity, offsets;
    std::vector<std::int32_t> root, parent, order;
    for (const auto& r : roots.roots()) {
        for (const auto& n : r.nodes()) {
            connectivity.push_back(static_cast<std::int64_t>(radius.size()));
            points.insert(points.end(), {n.x_m(), n.y_m(), n.z_m()});
            radius.push_back(n.radius_m());
        }
        offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
        root.push_back(r.root());
        parent.push_back(r.parent());
        order.push_back(r.order());
    }
    std::string out = kHeader;
    out += "    <Piece NumberOfPoints=\"" + std::to_string(radius.size()) +
           "\" NumberOfVerts=\"0\" NumberOfLines=\"" + std::to_string(offsets.size()) +
           "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    out += "      <PointData Scalars=\"radius\">\n" + scalarArray("Float64", "radius", radius) +
           "      </PointData>\n";
    out += "      <CellData Scalars=\"order\">\n" + scalarArray("Int32", "root", root) +
           scalarArray("Int32", "parent", parent) + scalarArray("Int32", "order", order) +
           "      </CellData>\n";
    out += "      <Points>\n" + vectorArray("Points", points, 3) + "      </Points>\n";
    out += "      <Lines>\n" + scalarArray("Int64", "connectivity", connectivity) +
           scalarArray("Int64", "offsets", offsets) + "      </Lines>\n    </Piece>\n";
    return out + kFooter;
}

std::string pvdCollection(const std::vector<PvdPart>& parts) {
    std::string out =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
        "byte_order=\"LittleEndian\">\n  <Collection>\n";
    for (const auto& p : parts) {
        out += "    <DataSet timestep=\"" + num(p.time) + "\" group=\"\" part=\"" +
               std::to_string(p.part) + "\" file=\"" + p.file + "\"/>\n";
    }
    return out + "  </Collection>\n</VTKFile>\n";
}

}  // namespace rhizo::cli
