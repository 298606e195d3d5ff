// The roots in a direct shear (direct_shear.hpp, ShearSample): the root nodes on each side of
// the plane, the force they carry across it, their rise and interfacial slip; and the box's size
// against its grains. Internal to the shear scene (declared in direct_shear_state.hpp).

#include <algorithm>
#include <limits>
#include <vector>

#include "core/observe/body_forces.hpp"
#include "core/scenes/shear/direct_shear_state.hpp"

namespace rhizo {

/// The largest diameter of the free bodies that belong to no bond (the soil's grains) [m].
template <int D>
double largestGrain(const WorldState<D>& w) {
    const auto& ps = w.particles;
    std::vector<std::uint8_t> bonded(ps.indexOfId.size(), 0);
    for (std::size_t b = 0; b < w.bonds.size(); ++b)
        bonded[w.bonds.a[b]] = bonded[w.bonds.b[b]] = 1;
    double d = 0.0;
    for (std::size_t k = 0; k < ps.size(); ++k) {
        if (ps.motion[k] == Motion::kFree && !bonded[ps.id[k]]) d = std::max(d, 2.0 * ps.radius[k]);
    }
    return d;
}

/// The box's width between the lower frame's faces and its height from the bottom wall to the
/// platen [m].
template <int D>
void lowerFaces(const WorldState<D>& w, const BodySet& lowerFrame, double& lo, double& hi) {
    const auto& ps = w.particles;
    // The lower frame's bottom row: its two faces only (its shelf lies along the plane).
    double bottomRow = std::numeric_limits<double>::infinity();
    for (ParticleId id : lowerFrame.ids) {
        bottomRow = std::min(bottomRow, ps.position[ps.indexOf(id)][D - 1]);
    }
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (ParticleId id : lowerFrame.ids) {
        const std::int32_t k = ps.indexOf(id);
        if (ps.position[k][D - 1] != bottomRow) continue;
        lo = std::min(lo, ps.position[k][0] + ps.radius[k]);
        hi = std::max(hi, ps.position[k][0] - ps.radius[k]);
    }
}

template <int D>
void boxSize(const WorldState<D>& w, const ShearBox<D>& box, double& width, double& height) {
    double lo = 0.0, hi = 0.0;
    lowerFaces(w, box.lowerFrame, lo, hi);
    width = hi - lo;
    double bottom = 0.0;
    for (const auto& wall : w.walls.spec) {
        if (wall.normal.isApprox(Vec<D>::Unit(D - 1))) bottom = wall.point[D - 1];
    }
    height = w.walls.spec[box.platen].point[D - 1] - bottom;
}

namespace {

/// The bonded bodies (root nodes) above and below the plane, when an intact bond crosses it.
template <int D>
void rootSides(const WorldState<D>& w, double split, BodySet& above, BodySet& below) {
    const auto& ps = w.particles;
    const auto& bs = w.bonds;
    std::vector<ParticleId> up, down;
    std::vector<std::uint8_t> seen(ps.indexOfId.size(), 0);
    for (std::size_t b = 0; b < bs.size(); ++b) {
        if (bs.broken[b]) continue;
        for (ParticleId id : {bs.a[b], bs.b[b]}) {
            if (seen[id]) continue;
            seen[id] = 1;
            (ps.position[ps.indexOf(id)][D - 1] > split ? up : down).push_back(id);
        }
    }
    above = BodySet::of(up);
    below = BodySet::of(down);
}

}  // namespace

/// The root nodes on each side of the plane, every body's start position and the roots' axis.
template <int D>
void startRootWatch(const WorldState<D>& w, ShearState<D>& st) {
    rootSides(w, st.splitHeight, st.rootAbove, st.rootBelow);
    std::vector<ParticleId> all = st.rootAbove.ids;
    all.insert(all.end(), st.rootBelow.ids.begin(), st.rootBelow.ids.end());
    st.rootAll = BodySet::of(all);
    const auto& ps = w.particles;
    st.start.resize(ps.indexOfId.size());
    for (std::size_t id = 0; id < ps.indexOfId.size(); ++id) {
        st.start[id] = ps.position[ps.indexOfId[id]];
    }
    auto height = [&](ParticleId id) { return st.start[id][D - 1]; };
    const auto [low, high] = std::minmax_element(
        all.begin(), all.end(), [&](ParticleId a, ParticleId b) { return height(a) < height(b); });
    const Vec<D> axis = st.start[*high] - st.start[*low];
    st.rootAxis = axis.norm() > 0.0 ? Vec<D>(axis.normalized()) : Vec<D>(Vec<D>::Unit(D - 1));
    st.upper.mask.assign(ps.indexOfId.size(), 0);
}

/// One step's root forces (ShearSample): the bonds' share and all the roots carry. The upper
/// half is kinematic: the grains that have moved along x by more than half the frame's
/// displacement (a grain's height says little inside a shear band several grains thick).
template <int D>
void addRootForces(const WorldState<D>& w, ShearState<D>& st) {
    const Vec<D> bond = forceOnSet(w, st.rootAbove, false, &st.rootBelow);
    st.bondShearSum -= bond[0];
    st.bondNormalSum -= bond[D - 1];
    const auto& ps = w.particles;
    if (st.upper.mask.size() != ps.indexOfId.size()) st.upper.mask.assign(ps.indexOfId.size(), 0);
    for (std::size_t k = 0; k < ps.size(); ++k) {
        const ParticleId id = ps.id[k];
        st.upper.mask[id] = ps.motion[k] == Motion::kFree && !st.rootAll.contains(id) &&
                            ps.position[k][0] - st.start[id][0] > 0.5 * st.u;
    }
    const Vec<D> soil = forceOnSet(w, st.rootAll, false, &st.upper);
    st.rootShearSum += soil[0];
    st.rootNormalSum += soil[D - 1];
}

/// The roots' mean rise and interfacial slip since the start [m] (ShearSample).
template <int D>
void rootMovement(const WorldState<D>& w, const ShearState<D>& st, double& rise, double& slip) {
    const auto& ps = w.particles;
    rise = slip = 0.0;
    int touched = 0;
    for (ParticleId node : st.rootAll.ids) {
        const std::int32_t n = ps.indexOf(node);
        const Vec<D> moved = ps.position[n] - st.start[node];
        rise += moved[D - 1] / static_cast<double>(st.rootAll.ids.size());
        Vec<D> around = Vec<D>::Zero();
        int count = 0;
        for (std::size_t k = 0; k < ps.size(); ++k) {
            if (ps.motion[k] != Motion::kFree || st.rootAll.contains(ps.id[k])) continue;
            if ((ps.position[k] - ps.position[n]).norm() > ps.radius[k] + ps.radius[n]) continue;
            around += ps.position[k] - st.start[ps.id[k]];
            ++count;
        }
        if (count == 0) continue;
        slip += (moved - around / count).dot(st.rootAxis);
        ++touched;
    }
    if (touched > 0) slip /= touched;
}

template double largestGrain<2>(const WorldState<2>&);
template double largestGrain<3>(const WorldState<3>&);
template void lowerFaces<2>(const WorldState<2>&, const BodySet&, double&, double&);
template void lowerFaces<3>(const WorldState<3>&, const BodySet&, double&, double&);
template void boxSize<2>(const WorldState<2>&, const ShearBox<2>&, double&, double&);
template void boxSize<3>(const WorldState<3>&, const ShearBox<3>&, double&, double&);
template void startRootWatch<2>(const WorldState<2>&, ShearState<2>&);
template void startRootWatch<3>(const WorldState<3>&, ShearState<3>&);
template void addRootForces<2>(const WorldState<2>&, ShearState<2>&);
template void addRootForces<3>(const WorldState<3>&, ShearState<3>&);
template void rootMovement<2>(const WorldState<2>&, const ShearState<2>&, double&, double&);
template void rootMovement<3>(const WorldState<3>&, const ShearState<3>&, double&, double&);

}  // namespace rhizo
