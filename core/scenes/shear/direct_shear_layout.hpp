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
#include "core/walls/wall.hpp"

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

/// The platen during shear: the servo of the consolidation with a dead load's integral added,
/// so that it behaves as a loading cap of mass M under the weight σ_n·A (the lab's hanger) whose
/// motion the servo's proportional law damps. After every step, with F the compressive force
/// on the platen and Σk_n its contacts' stiffness (that step),
///   v_I ← v_I + Δt·(F − σ_n·A)/M        (the dead load's velocity, up positive)
///   F_t = σ_n·A − v_I·Σk_n·Δt/relaxation (≥ 0): the servo's target for the next step,
/// so that the servo's speed relaxation·(F − F_t)/(Σk_n·Δt) is its proportional term plus v_I.
/// v_I grows until the mean of F is σ_n·A: over a sample of duration T the mean force misses
/// σ_n·A by at most M·Δv_I/T, whatever the soil does. The proportional servo alone lags every
/// collapse of the top grains: a 10-grain box (94 disks) sheared at 0.02 m/s missed σ_n by up
/// to 67 % in a sample (29 % with its speed cap raised 50×, 4 % sheared 4× slower); its integral
/// action every 100 steps (PlatenIntegral) is 7× weaker than a soil-mass platen and capped.
/// Damping ratio of the pair: ζ = ω·Δt/(2·relaxation), ω = √(Σk_n/M). Plain data.
class PlatenLoad {
  public:
    PlatenLoad() = default;
    template <int D>
    PlatenLoad(const ShearBox<D>& box, const DirectShearSpec<D>& spec, double mass)
        : platen_(box.platen), load_(spec.normalStress * box.area), mass_(mass) {
        servo_.enabled = true;
        servo_.area = box.area;
        servo_.relaxation = spec.servoRelaxation;
        servo_.maxSpeed = shearServoMaxSpeed(spec);
        servo_.targetForce = load_;
    }
    /// The servo's speed cap during shear [m/s]: spec.servoMaxSpeed, or 20 × the shear velocity
    /// (it must not bind: the dead load, not the cap, decides how fast the platen follows).
    template <int D>
    static double shearServoMaxSpeed(const DirectShearSpec<D>& spec) {
        return spec.servoMaxSpeed > 0.0 ? spec.servoMaxSpeed : 20.0 * spec.shearVelocity;
    }
    /// After a step: the dead load's velocity from the step's force, and the servo's new target.
    template <int D>
    Status update(World<D>& world) {
        const WorldState<D>& w = world.state();
        const double pressing = -w.walls.force[platen_].dot(w.walls.spec[platen_].normal);
        const double k = w.walls.contactStiffness[platen_];  // [N/m] (2D: N/m per m)
        velocity_ += w.timeStep * (pressing - load_) / mass_;
        servo_.targetStress = 0.0;  // the target is a force
        servo_.targetForce = std::max(0.0, load_ - velocity_ * k * w.timeStep / servo_.relaxation);
        return world.setWallServo(platen_, servo_);
    }
    double mass() const noexcept { return mass_; }
    const ServoSettings& servo() const noexcept { return servo_; }

  private:
    std::size_t platen_ = 0;
    double load_ = 0.0;      ///< σ_n·A [N] (2D: N/m)
    double mass_ = 1.0;      ///< M [kg] (2D: kg/m)
    double velocity_ = 0.0;  ///< v_I [m/s], up positive
    ServoSettings servo_;
};

static_assert(std::is_trivially_copyable_v<PlatenLoad>);

/// The dead load's mass M [kg] (2D: kg/m): spec.platenMass, or when 0 the mass of the free
/// bodies above the split height, raised if needed so that the platen on its contacts (Σk_n at
/// the start) oscillates at ω·Δt ≤ 0.25.
template <int D>
double platenMass(const WorldState<D>& w, std::size_t platen, double split,
                  const DirectShearSpec<D>& spec);

}  // namespace rhizo
