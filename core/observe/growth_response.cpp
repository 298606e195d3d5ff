#include "core/observe/growth_response.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rhizo {

namespace {

template <int D>
double distanceToSegment(const Vec<D>& x, const Vec<D>& a, const Vec<D>& b) {
    const Vec<D> ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (x - (a + t * ab)).norm();
}

template <int D>
double distanceToAxes(const Vec<D>& x, const std::vector<std::vector<Vec<D>>>& axes) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& poly : axes) {
        if (poly.size() == 1) d = std::min(d, (x - poly[0]).norm());
        for (std::size_t k = 1; k < poly.size(); ++k)
            d = std::min(d, distanceToSegment<D>(x, poly[k - 1], poly[k]));
    }
    return d;
}

template <int D>
bool inside(const Vec<D>& x, const AxisBox<D>& box) {
    for (int a = 0; a < D; ++a) {
        if (x[a] < box.lo[a] || x[a] >= box.hi[a]) return false;
    }
    return true;
}

/// Calls f(point) for the centres of a grid of spacing h over the box.
template <int D, class F>
void forEachSample(const AxisBox<D>& box, double h, const F& f) {
    std::int64_t n[D];
    std::int64_t total = 1;
    for (int a = 0; a < D; ++a) {
        n[a] = std::max<std::int64_t>(
            1, static_cast<std::int64_t>(std::floor((box.hi[a] - box.lo[a]) / h)));
        total *= n[a];
    }
    for (std::int64_t k = 0; k < total; ++k) {
        std::int64_t rest = k;
        Vec<D> x;
        for (int a = 0; a < D; ++a) {
            x[a] = box.lo[a] + (static_cast<double>(rest % n[a]) + 0.5) * (box.hi[a] - box.lo[a]) /
                                   static_cast<double>(n[a]);
            rest /= n[a];
        }
        f(x);
    }
}

/// Answers "does any grain cover x?" for one snapshot, through a uniform grid of grain centres.
template <int D>
class Coverage {
  public:
    explicit Coverage(const SoilSnapshot<D>& s) : s_(s) {
        double rmax = 0.0;
        lo_ = Vec<D>::Constant(std::numeric_limits<double>::infinity());
        Vec<D> hi = -lo_;
        for (std::size_t id = 0; id < s.radius.size(); ++id) {
            if (s.radius[id] <= 0.0) continue;
            rmax = std::max(rmax, s.radius[id]);
            lo_ = lo_.cwiseMin(s.position[id]);
            hi = hi.cwiseMax(s.position[id]);
        }
        if (rmax == 0.0) return;
        cell_ = 2.0 * rmax;
        std::int64_t total = 1;
        for (int a = 0; a < D; ++a) {
            dims_[a] = static_cast<std::int64_t>((hi[a] - lo_[a]) / cell_) + 1;
            total *= dims_[a];
        }
        start_.assign(static_cast<std::size_t>(total + 1), 0);
        std::vector<std::int64_t> key(s.radius.size(), -1);
        for (std::size_t id = 0; id < s.radius.size(); ++id) {
            if (s.radius[id] <= 0.0) continue;
            key[id] = keyOf(s.position[id]);
            ++start_[key[id] + 1];
        }
        for (std::int64_t c = 0; c < total; ++c) start_[c + 1] += start_[c];
        items_.resize(static_cast<std::size_t>(start_.back()));
        std::vector<std::int64_t> fill(start_.begin(), start_.end() - 1);
        for (std::size_t id = 0; id < key.size(); ++id) {
            if (key[id] >= 0) items_[fill[key[id]]++] = static_cast<std::int32_t>(id);
        }
    }
    bool covered(const Vec<D>& x) const {
        if (cell_ == 0.0) return false;
        std::int64_t c0[D], c1[D], c[D];
        for (int a = 0; a < D; ++a) {
            const auto k = static_cast<std::int64_t>(std::floor((x[a] - lo_[a]) / cell_));
            c0[a] = std::max<std::int64_t>(0, k - 1);
            c1[a] = std::min<std::int64_t>(dims_[a] - 1, k + 1);
            if (c0[a] > c1[a]) return false;
            c[a] = c0[a];
        }
        for (;;) {
            std::int64_t key = 0;
            for (int a = D - 1; a >= 0; --a) key = key * dims_[a] + c[a];
            for (std::int64_t n = start_[key]; n < start_[key + 1]; ++n) {
                const std::int32_t id = items_[n];
                if ((x - s_.position[id]).squaredNorm() < s_.radius[id] * s_.radius[id])
                    return true;
            }
            int a = 0;
            while (a < D && ++c[a] > c1[a]) {
                c[a] = c0[a];
                ++a;
            }
            if (a == D) return false;
        }
    }

  private:
    std::int64_t keyOf(const Vec<D>& x) const {
        std::int64_t key = 0;
        for (int a = D - 1; a >= 0; --a) {
            const auto k = std::clamp<std::int64_t>(
                static_cast<std::int64_t>((x[a] - lo_[a]) / cell_), 0, dims_[a] - 1);
            key = key * dims_[a] + k;
        }
        return key;
    }
    const SoilSnapshot<D>& s_;
    Vec<D> lo_;
    double cell_ = 0.0;
    std::int64_t dims_[D] = {};
    std::vector<std::int64_t> start_;
    std::vector<std::int32_t> items_;
};

}  // namespace

template <int D>
SoilSnapshot<D> takeSoilSnapshot(const WorldState<D>& w,
                                 const std::vector<std::uint8_t>& soilMaterial) {
    const auto& ps = w.particles;
    const std::size_t ids = ps.indexOfId.size();
    SoilSnapshot<D> s;
    s.position.assign(ids, Vec<D>::Constant(std::numeric_limits<double>::quiet_NaN()));
    s.volume.assign(ids, 0.0);
    s.radius.assign(ids, 0.0);
    s.stressShare.assign(ids, 0.0);
    auto isSoil = [&](std::size_t p) {
        const MaterialId m = ps.material[p];
        return m >= soilMaterial.size() || soilMaterial[m] != 0;
    };
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (!isSoil(p)) continue;
        s.position[ps.id[p]] = ps.position[p];
        s.volume[ps.id[p]] = bodyVolume<D>(ps.radius[p]);
        s.radius[ps.id[p]] = ps.radius[p];
    }
    const auto& pl = w.pairs;
    for (std::size_t c = 0; c < pl.size(); ++c) {
        const std::int32_t i = pl.i[c], j = pl.j[c];
        const Vec<D> d = ps.position[j] - ps.position[i];
        const double dist = d.norm();
        const double overlap = ps.radius[i] + ps.radius[j] - dist;
        if (overlap <= 0.0 || dist == 0.0) continue;
        const double fn = pl.forceOnJ[c].dot(d / dist);
        if (isSoil(static_cast<std::size_t>(i)))
            s.stressShare[ps.id[i]] += fn * (ps.radius[i] - 0.5 * overlap);
        if (isSoil(static_cast<std::size_t>(j)))
            s.stressShare[ps.id[j]] += fn * (ps.radius[j] - 0.5 * overlap);
    }
    const auto& wp = w.wallPairs;
    for (std::size_t c = 0; c < wp.size(); ++c) {
        const std::int32_t p = wp.particle[c];
        if (!isSoil(static_cast<std::size_t>(p))) continue;
        const WallSpec<D>& wall = w.walls.spec[wp.wall[c]];
        const double overlap = ps.radius[p] - (ps.position[p] - wall.point).dot(wall.normal);
        if (overlap <= 0.0) continue;
        const double fn = -wp.forceOnWall[c].dot(wall.normal);  // force on the wall along −normal
        s.stressShare[ps.id[p]] += fn * (ps.radius[p] - 0.5 * overlap);
    }
    return s;
}

template <int D>
std::vector<RegionResponse> measureGrowthResponse(const SoilSnapshot<D>& before,
                                                  const SoilSnapshot<D>& after,
                                                  const std::vector<std::vector<Vec<D>>>& axes,
                                                  const AxisBox<D>& box,
                                                  const std::vector<ResponseBand>& bands,
                                                  double sampleSpacing) {
    std::vector<RegionResponse> out(bands.size());
    for (std::size_t b = 0; b < bands.size(); ++b) {
        out[b].inner = bands[b].inner;
        out[b].outer = bands[b].outer;
    }
    // Bands may overlap: a point counts in every band that contains it.
    auto forEachBand = [&](const Vec<D>& x, const auto& f) {
        if (!inside<D>(x, box)) return;
        const double d = distanceToAxes<D>(x, axes);
        for (std::size_t b = 0; b < bands.size(); ++b) {
            if (d >= bands[b].inner && d < bands[b].outer) f(b);
        }
    };
    double cellVolume = 1.0;
    std::int64_t n[D];
    for (int a = 0; a < D; ++a) {
        n[a] = std::max<std::int64_t>(
            1, static_cast<std::int64_t>(std::floor((box.hi[a] - box.lo[a]) / sampleSpacing)));
        cellVolume *= (box.hi[a] - box.lo[a]) / static_cast<double>(n[a]);
    }
    const Coverage<D> covered0(before), covered1(after);
    std::vector<double> void0(bands.size(), 0.0), void1(bands.size(), 0.0);
    forEachSample<D>(box, sampleSpacing, [&](const Vec<D>& x) {
        bool known = false, void0x = false, void1x = false;
        forEachBand(x, [&](std::size_t b) {
            if (!known) {
                void0x = !covered0.covered(x);
                void1x = !covered1.covered(x);
                known = true;
            }
            out[b].volume += cellVolume;
            if (void0x) void0[b] += cellVolume;
            if (void1x) void1[b] += cellVolume;
        });
    });
    std::vector<double> stress0(bands.size(), 0.0), stress1(bands.size(), 0.0);
    for (std::size_t id = 0; id < before.volume.size(); ++id) {
        if (before.volume[id] <= 0.0) continue;
        forEachBand(before.position[id],
                    [&](std::size_t b) { stress0[b] += before.stressShare[id]; });
    }
    for (std::size_t id = 0; id < after.volume.size(); ++id) {
        if (after.volume[id] <= 0.0) continue;
        forEachBand(after.position[id], [&](std::size_t b) {
            stress1[b] += after.stressShare[id];
            ++out[b].grains;
        });
    }
    for (std::size_t b = 0; b < bands.size(); ++b) {
        RegionResponse& r = out[b];
        if (r.volume <= 0.0) continue;
        r.porosityBefore = void0[b] / r.volume;
        r.porosityAfter = void1[b] / r.volume;
        r.porosityReductionRatio =
            r.porosityBefore > 0.0 ? (r.porosityBefore - r.porosityAfter) / r.porosityBefore : 0.0;
        r.meanStressBefore = stress0[b] / (D * r.volume);
        r.meanStressAfter = stress1[b] / (D * r.volume);
        r.stressIncreaseRatio =
            r.meanStressBefore != 0.0 ? r.meanStressAfter / r.meanStressBefore : 0.0;
    }
    return out;
}

template <int D>
DisplacementField<D> displacementField(const SoilSnapshot<D>& before, const SoilSnapshot<D>& after,
                                       const AxisBox<D>& box, double cell) {
    DisplacementField<D> f;
    f.lo = box.lo;
    f.cell = cell;
    std::int64_t total = 1;
    for (int a = 0; a < D; ++a) {
        f.dims.push_back(
            std::max(1, static_cast<std::int32_t>(std::ceil((box.hi[a] - box.lo[a]) / cell))));
        total *= f.dims.back();
    }
    f.displacement.assign(static_cast<std::size_t>(total), Vec<D>::Zero());
    f.grains.assign(static_cast<std::size_t>(total), 0);
    const std::size_t ids = std::min(before.volume.size(), after.volume.size());
    for (std::size_t id = 0; id < ids; ++id) {
        if (before.volume[id] <= 0.0 || after.volume[id] <= 0.0) continue;
        const Vec<D>& x = before.position[id];
        if (!inside<D>(x, box)) continue;
        std::int64_t k = 0, stride = 1;
        for (int a = 0; a < D; ++a) {
            const auto c = std::min<std::int64_t>(
                f.dims[a] - 1, static_cast<std::int64_t>((x[a] - box.lo[a]) / cell));
            k += c * stride;
            stride *= f.dims[a];
        }
        f.displacement[k] += after.position[id] - x;
        ++f.grains[k];
    }
    for (std::size_t k = 0; k < f.displacement.size(); ++k) {
        if (f.grains[k] > 0) f.displacement[k] /= static_cast<double>(f.grains[k]);
    }
    return f;
}

template SoilSnapshot<2> takeSoilSnapshot<2>(const WorldState<2>&,
                                             const std::vector<std::uint8_t>&);
template SoilSnapshot<3> takeSoilSnapshot<3>(const WorldState<3>&,
                                             const std::vector<std::uint8_t>&);
template std::vector<RegionResponse> measureGrowthResponse<2>(
    const SoilSnapshot<2>&, const SoilSnapshot<2>&, const std::vector<std::vector<Vec2>>&,
    const AxisBox<2>&, const std::vector<ResponseBand>&, double);
template std::vector<RegionResponse> measureGrowthResponse<3>(
    const SoilSnapshot<3>&, const SoilSnapshot<3>&, const std::vector<std::vector<Vec3>>&,
    const AxisBox<3>&, const std::vector<ResponseBand>&, double);
template DisplacementField<2> displacementField<2>(const SoilSnapshot<2>&, const SoilSnapshot<2>&,
                                                   const AxisBox<2>&, double);
template DisplacementField<3> displacementField<3>(const SoilSnapshot<3>&, const SoilSnapshot<3>&,
                                                   const AxisBox<3>&, double);

}  // namespace rhizo
