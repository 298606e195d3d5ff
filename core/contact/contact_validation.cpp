#include "core/contact/contact_validation.hpp"

#include <cmath>
#include <string>

#include "core/base/format.hpp"

namespace rhizo {

namespace {

/// Checks one field against `ok`; a field the caller does not name (nullptr) is not checked.
class Checker {
  public:
    Checker(std::string_view field) : prefix_(field) {}

    Checker& require(const char* name, double v, const char* unit, bool ok, const char* rule) {
        if (status_.isOk() && name != nullptr && !(std::isfinite(v) && ok)) {
            status_ = invalidArgument(prefix_ + "." + name + " = " + fmt(v) + (unit[0] ? " " : "") +
                                      unit + ": " + rule);
        }
        return *this;
    }
    Checker& nonNegative(const char* name, double v, const char* unit = "") {
        return require(name, v, unit, v >= 0.0, "must be finite and >= 0");
    }
    Checker& positive(const char* name, double v, const char* unit = "") {
        return require(name, v, unit, v > 0.0, "must be finite and > 0");
    }
    /// A damping ratio β: ≥ 0, since a negative one feeds energy into every contact; ≤ 1, since
    /// β = 1 is critical damping, where a normal impact stops rebounding (e_n = 0; physics.md V1:
    /// e_n = exp(−πβ/√(1−β²)) for β < 1). β > 1 gives no restitution that β = 1 does not, and
    /// only shrinks the stable time step by (√(1+β²) − β) → 1/(2β). So [0, 1], not [0, 1) (which
    /// would exclude the perfectly inelastic limit e_n = 0) and not [0, ∞).
    Checker& dampingRatio(const char* name, double v) {
        return require(name, v, "", v >= 0.0 && v <= 1.0, "must be in [0, 1]");
    }
    Checker& fail(std::string message) {
        if (status_.isOk()) status_ = invalidArgument(prefix_ + "." + message);
        return *this;
    }
    const Status& status() const { return status_; }

  private:
    std::string prefix_;
    Status status_;
};

}  // namespace

Status validateContactParams(const ContactParams& c, std::string_view field,
                             const ContactFieldNames& n) {
    Checker check(field);
    check.nonNegative(n.effectiveModulus, c.effectiveModulus, "Pa")
        .nonNegative(n.normalStiffness, c.normalStiffness, "N/m")
        .nonNegative(n.shearStiffness, c.shearStiffness, "N/m");
    if (!check.status().isOk()) return check.status();
    if (!c.inert && c.effectiveModulus <= 0.0 && c.normalStiffness <= 0.0) {
        if (n.normalStiffness == nullptr) {
            check.positive(n.effectiveModulus, c.effectiveModulus, "Pa");
        } else {
            check.fail(std::string(n.effectiveModulus) + " = " + fmt(c.effectiveModulus) +
                       " Pa and ." + n.normalStiffness + " = " + fmt(c.normalStiffness) +
                       " N/m: one of them must be > 0 (a contact needs a stiffness)");
        }
    }
    check.positive(n.stiffnessRatio, c.stiffnessRatio)
        .nonNegative(n.friction, c.friction)
        .nonNegative(n.rollingFriction, c.rollingFriction)
        .dampingRatio(n.normalDampingRatio, c.normalDampingRatio)
        .dampingRatio(n.shearDampingRatio, c.shearDampingRatio)
        .nonNegative(n.normalDampingCoeff, c.normalDampingCoeff, "N*s/m")
        .nonNegative(n.shearDampingCoeff, c.shearDampingCoeff, "N*s/m");
    return check.status();
}

template <int D>
Status validateContactModel(ContactModel model, std::string_view field) {
    const double value = static_cast<double>(model);
    if (!isContactModel(model)) {
        std::string names;
        for (std::size_t k = 0; k < kContactModelNames.size(); ++k) {
            names += (k == 0 ? "" : k + 1 == kContactModelNames.size() ? " or " : ", ");
            names += std::string(kContactModelNames[k]) + " (" + std::to_string(k) + ")";
        }
        return invalidArgument(std::string(field) + " = " + fmt(value) + ": must be " + names);
    }
    const bool defined =
        withLaw<D>(model, []<class Law>(std::type_identity<Law>) { return D == 3 || Law::kIn2D; });
    if (!defined) {
        return invalidArgument(std::string(field) + ": " +
                               kContactModelNames[static_cast<std::size_t>(model)] +
                               " is not defined for plane disks (2D has no Hertz-type power law "
                               "for a line contact); use it in 3D, or a linear law in 2D");
    }
    return Status::ok();
}

template <int D>
Status validateLawParams(const ContactParams& c, std::string_view field, ContactModel model) {
    return withLaw<D>(
        model, [&]<class Law>(std::type_identity<Law>) { return Law::checkParams(c, field); });
}

template Status validateContactModel<2>(ContactModel, std::string_view);
template Status validateContactModel<3>(ContactModel, std::string_view);
template Status validateLawParams<2>(const ContactParams&, std::string_view, ContactModel);
template Status validateLawParams<3>(const ContactParams&, std::string_view, ContactModel);

}  // namespace rhizo
