#pragma once
/// Internals of the direct shear scene (core/scenes): how a specimen's walls map onto the split
/// box, consolidation under the platen, and the platen's stress.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <type_traits>
#include <vector>

#include "core/observe/soil_metrics.hpp"
#include "core/scenes/shear/direct_shear.hpp"

namespace rhizo {

template <int D>
struct ShearLayout {
    AxisBox<D> box;                   ///< the specimen's wall box [m]
    std::int32_t bottom = -1;         ///< wall with normal +axis D−1
    std::int32_t top = -1;            ///< wall with normal −axis D−1 (becomes the platen)
    std::vector<std::int32_t> sides;  ///< walls normal to axis 0 (replaced by frames)
    double frameRadius = 0.0;         ///< r_f [m]
    double area = 0.0;                ///< nominal horizontal area [m²] (2D: m per m)
};

template <int D>
ShearLayout<D> shearLayout(const WorldState<D>& w, const DirectShearSpec<D>& spec);

/// Platen servo on at σ_n, local damping on, run until the platen stress holds; then local
/// damping `finalDamping`.
template <int D>
Status consolidate(ShearBox<D>& box, const DirectShearSpec<D>& spec, double finalDamping,
                   const std::function<bool()>& stop = {});

/// σ on the platen [Pa], compression positive, from the last step.
template <int D>
double platenStress(const ShearBox<D>& box);

/// The platen servo is a proportional controller: following a dilating specimen needs a
/// standing force error proportional to the dilation rate. The scene adds integral action by
/// shifting the servo's target every `kEvery` steps by a fraction of the mean error since the
/// last shift, so that the mean normal stress converges to σ_n while the servo keeps its gain.
/// Plain data (trivially copyable): a shear checkpoint stores it as bytes.
class PlatenIntegral {
  public:
    PlatenIntegral() = default;
    template <int D>
    PlatenIntegral(const ShearBox<D>& box, const DirectShearSpec<D>& spec)
        : target_(spec.normalStress), platen_(box.platen) {
        servo_.enabled = true;
        servo_.targetStress = spec.normalStress;
        servo_.area = box.area;
        servo_.relaxation = spec.servoRelaxation;
        servo_.maxSpeed = spec.servoMaxSpeed > 0.0 ? spec.servoMaxSpeed : spec.shearVelocity;
    }
    template <int D>
    Status update(World<D>& world, double stress) {
        sum_ += stress;
        if (++count_ < kEvery) return Status::ok();
        const double error = target_ - sum_ / kEvery;
        sum_ = 0.0;
        count_ = 0;
        if (!(target_ > 0.0)) return Status::ok();
        shift_ = std::clamp(shift_ + kGain * error, -0.5 * target_, 0.5 * target_);
        servo_.targetStress = target_ + shift_;
        return world.setWallServo(platen_, servo_);
    }

  private:
    static constexpr int kEvery = 100;    ///< [steps]
    static constexpr double kGain = 0.5;  ///< fraction of the mean error added per shift [-]
    double target_ = 0.0;
    std::size_t platen_ = 0;
    ServoSettings servo_;
    double shift_ = 0.0, sum_ = 0.0;
    int count_ = 0;
};

static_assert(std::is_trivially_copyable_v<PlatenIntegral>);

}  // namespace rhizo
