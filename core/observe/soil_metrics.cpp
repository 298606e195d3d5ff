#include "core/observe/soil_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rhizo {

namespace {

/// Volume of the part of a body of radius r beyond a plane at distance h from its centre
/// (0 ≤ h < r): a circular segment (2D, per metre) or a spherical cap (3D) [m³].
template <int D>
double capVolume(double r, double h) {
    if (h >= r) return 0.0;
    h = std::fmax(h, -r);
    if constexpr (D == 2) {
        return r * r * std::acos(h / r) - h * std::sqrt(std::fmax(0.0, r * r - h * h));
    } else {
        const double a = r - h;
        return M_PI * a * a * (3.0 * r - a) / 3.0;
    }
}

template <int D>
bool touching(const ParticleStore<D>& ps, std::int32_t i, std::int32_t j) {
    const double touch = ps.radius[i] + ps.radius[j];
    return (ps.position[j] - ps.position[i]).squaredNorm() < touch * touch;
}

}  // namespace

template <int D>
AxisBox<D> wallBox(const WorldState<D>& w) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    AxisBox<D> box;
    box.lo.setConstant(-kInf);
    box.hi.setConstant(kInf);
    for (const WallSpec<D>& wall : w.walls.spec) {
        for (int a = 0; a < D; ++a) {
            if (wall.normal[a] > 0.999999) box.lo[a] = std::fmax(box.lo[a], wall.point[a]);
            if (wall.normal[a] < -0.999999) box.hi[a] = std::fmin(box.hi[a], wall.point[a]);
        }
    }
    const auto& ps = w.particles;
    for (int a = 0; a < D; ++a) {
        if (std::isinf(box.lo[a]) || std::isinf(box.hi[a])) {
            double lo = kInf, hi = -kInf;
            for (std::size_t p = 0; p < ps.size(); ++p) {
                lo = std::fmin(lo, ps.position[p][a] - ps.radius[p]);
                hi = std::fmax(hi, ps.position[p][a] + ps.radius[p]);
            }
            if (std::isinf(box.lo[a])) box.lo[a] = ps.size() > 0 ? lo : 0.0;
            if (std::isinf(box.hi[a])) box.hi[a] = ps.size() > 0 ? hi : 0.0;
        }
    }
    return box;
}

template <int D>
double solidVolume(const WorldState<D>& w, const AxisBox<D>& box) {
    const auto& ps = w.particles;
    double total = 0.0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        const double r = ps.radius[p];
        const Vec<D>& x = ps.position[p];
        bool inside = true;
        for (int a = 0; a < D; ++a) inside = inside && x[a] >= box.lo[a] && x[a] <= box.hi[a];
        if (!inside) continue;  // centre outside: counted by no box (measurement regions)
        double v = bodyVolume<D>(r);
        for (int a = 0; a < D; ++a) {
            v -= capVolume<D>(r, x[a] - box.lo[a]);
            v -= capVolume<D>(r, box.hi[a] - x[a]);
        }
        total += std::fmax(0.0, v);
    }
    return total;
}

template <int D>
double porosity(const WorldState<D>& w, const AxisBox<D>& box) {
    const double v = box.volume();
    return v > 0.0 ? 1.0 - solidVolume(w, box) / v : 0.0;
}

template <int D>
double coordinationNumber(const WorldState<D>& w) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    std::int64_t contacts = 0;
    for (std::size_t c = 0; c < pl.size(); ++c) contacts += touching(ps, pl.i[c], pl.j[c]) ? 1 : 0;
    return ps.size() > 0 ? 2.0 * static_cast<double>(contacts) / static_cast<double>(ps.size())
                         : 0.0;
}

template <int D>
Eigen::Matrix<double, D, D> stressTensor(const WorldState<D>& w, const AxisBox<D>& box) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    const auto& wp = w.wallPairs;
    Eigen::Matrix<double, D, D> sum = Eigen::Matrix<double, D, D>::Zero();
    for (std::size_t c = 0; c < pl.size(); ++c) {
        const std::int32_t i = pl.i[c], j = pl.j[c];
        if (!touching(ps, i, j) && pl.bond[c] < 0) continue;
        sum += pl.forceOnJ[c] * (ps.position[j] - ps.position[i]).transpose();
    }
    for (std::size_t c = 0; c < wp.size(); ++c) {
        const std::int32_t p = wp.particle[c];
        const WallSpec<D>& wall = w.walls.spec[wp.wall[c]];
        const double dist = (ps.position[p] - wall.point).dot(wall.normal);
        if (dist >= ps.radius[p]) continue;
        // Force on the particle is −forceOnWall; the branch runs from the contact point to the
        // particle centre, i.e. dist · normal.
        sum += (-wp.forceOnWall[c]) * (dist * wall.normal).transpose();
    }
    const double v = box.volume();
    return v > 0.0 ? Eigen::Matrix<double, D, D>(sum / v) : Eigen::Matrix<double, D, D>::Zero();
}

template <int D>
double meanStress(const WorldState<D>& w, const AxisBox<D>& box) {
    return stressTensor(w, box).trace() / D;
}

template <int D>
double unbalancedForceRatio(const WorldState<D>& w) {
    return measureSoil(w, wallBox(w)).unbalancedRatio;
}

template <int D>
SoilMetrics measureSoil(const WorldState<D>& w, const AxisBox<D>& box) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    const auto& wp = w.wallPairs;
    SoilMetrics m;
    double contactForceSum = 0.0;
    double overlapSum = 0.0;
    for (std::size_t c = 0; c < pl.size(); ++c) {
        const std::int32_t i = pl.i[c], j = pl.j[c];
        if (!touching(ps, i, j)) continue;
        ++m.contacts;
        contactForceSum += pl.forceOnJ[c].norm();
        const double overlap =
            ps.radius[i] + ps.radius[j] - (ps.position[j] - ps.position[i]).norm();
        const double ratio = overlap / std::fmin(ps.radius[i], ps.radius[j]);
        overlapSum += ratio;
        m.maxOverlapRatio = std::fmax(m.maxOverlapRatio, ratio);
    }
    for (std::size_t c = 0; c < wp.size(); ++c) {
        const std::int32_t p = wp.particle[c];
        const WallSpec<D>& wall = w.walls.spec[wp.wall[c]];
        if ((ps.position[p] - wall.point).dot(wall.normal) >= ps.radius[p]) continue;
        ++m.wallContacts;
        contactForceSum += wp.forceOnWall[c].norm();
    }
    double unbalancedSum = 0.0;
    std::int64_t free = 0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (ps.motion[p] != Motion::kFree) continue;
        ++free;
        unbalancedSum += (ps.force[p] + ps.mass[p] * w.settings.gravity).norm();
    }
    const std::int64_t touches = m.contacts + m.wallContacts;
    const double meanUnbalanced = free > 0 ? unbalancedSum / static_cast<double>(free) : 0.0;
    const double meanContact = touches > 0 ? contactForceSum / static_cast<double>(touches) : 0.0;
    if (meanContact > 0.0) {
        m.unbalancedRatio = meanUnbalanced / meanContact;
    } else {
        m.unbalancedRatio = meanUnbalanced > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
    }
    m.meanOverlapRatio = m.contacts > 0 ? overlapSum / static_cast<double>(m.contacts) : 0.0;
    m.coordination = ps.size() > 0
                         ? 2.0 * static_cast<double>(m.contacts) / static_cast<double>(ps.size())
                         : 0.0;
    m.porosity = porosity(w, box);
    m.meanStress = meanStress(w, box);
    return m;
}

#define RHIZO_SOIL_METRICS(D)                                                                      \
    template AxisBox<D> wallBox<D>(const WorldState<D>&);                                          \
    template double solidVolume<D>(const WorldState<D>&, const AxisBox<D>&);                       \
    template double porosity<D>(const WorldState<D>&, const AxisBox<D>&);                          \
    template double coordinationNumber<D>(const WorldState<D>&);                                   \
    template Eigen::Matrix<double, D, D> stressTensor<D>(const WorldState<D>&, const AxisBox<D>&); \
    template double meanStress<D>(const WorldState<D>&, const AxisBox<D>&);                        \
    template double unbalancedForceRatio<D>(const WorldState<D>&);                                 \
    template SoilMetrics measureSoil<D>(const WorldState<D>&, const AxisBox<D>&);
RHIZO_SOIL_METRICS(2)
RHIZO_SOIL_METRICS(3)
#undef RHIZO_SOIL_METRICS

}  // namespace rhizo
