#pragma once
/// Dimension traits. The core is templated on D ∈ {2, 3}: a 2D scene stores 2-vectors, a scalar
/// spin and a scalar tangential history; a 3D scene stores 3-vectors throughout.
///
/// - `Vec<D>`: position, velocity, force [SI units of the quantity].
/// - `Spin<D>`: angular velocity, torque, moment: `double` (the z component) in 2D, `Vec3` in 3D.
/// - `Tangent<D>`: a tangential contact quantity. In 2D a scalar along t̂ = perp(n̂) = (−n_y, n_x);
///   in 3D a vector in the contact plane. With n̂ pointing from body i to body j, a 2D scalar
///   keeps its value when the pair is swapped (both n̂ and t̂ flip); a 3D vector (force on j)
///   changes sign.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace rhizo {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;
using Vec2 = Vec<2>;
using Vec3 = Vec<3>;

template <int D>
struct DimTraits;

template <>
struct DimTraits<2> {
    using Spin = double;
    using Tangent = double;
};
template <>
struct DimTraits<3> {
    using Spin = Vec3;
    using Tangent = Vec3;
};

template <int D>
using Spin = typename DimTraits<D>::Spin;
template <int D>
using Tangent = typename DimTraits<D>::Tangent;

template <int D>
inline Spin<D> zeroSpin() {
    if constexpr (D == 2) {
        return 0.0;
    } else {
        return Vec3::Zero();
    }
}

/// ω × r: velocity of a point at lever r on a body spinning at ω.
inline Vec2 cross(double w, const Vec2& r) { return {-w * r.y(), w * r.x()}; }
inline Vec3 cross(const Vec3& w, const Vec3& r) { return w.cross(r); }
/// r × f: torque of a force f at lever r (scalar z component in 2D).
inline double cross(const Vec2& r, const Vec2& f) { return r.x() * f.y() - r.y() * f.x(); }

/// Squared norm and dot for spins (scalars in 2D).
inline double spinNorm2(double w) { return w * w; }
inline double spinNorm2(const Vec3& w) { return w.squaredNorm(); }
inline double spinNorm(double w) { return std::abs(w); }
inline double spinNorm(const Vec3& w) { return w.norm(); }

/// Number of rotational degrees of freedom per body.
template <int D>
inline constexpr int kRotDofs = D == 2 ? 1 : 3;

/// 2D: area π r² × unit thickness [m³ per m]; 3D: sphere volume (4/3) π r³ [m³].
template <int D>
inline double bodyVolume(double radius) {
    if constexpr (D == 2) {
        return M_PI * radius * radius;
    } else {
        return 4.0 / 3.0 * M_PI * radius * radius * radius;
    }
}
/// Moment of inertia factor: I = factor · m · r² (disk ½, sphere 2/5).
template <int D>
inline constexpr double kInertiaFactor = D == 2 ? 0.5 : 0.4;

}  // namespace rhizo
