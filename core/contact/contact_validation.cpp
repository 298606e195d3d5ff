#include "core/contact/contact_validation.hpp"

#include <cmath>
#include <limits>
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
    /// The value within the bound's interval: "must be finite and >= 0" for [0, ∞), "must be
    /// in [0, 1]" for a finite one.
    Checker& within(const ContactFieldBound& b, double v) {
        const bool lo = b.minOpen ? v > b.min : v >= b.min;
        const bool hi = b.maxOpen ? v < b.max : v <= b.max;
        std::string rule;
        if (std::isinf(b.max)) {
            rule = std::string("must be finite and ") + (b.minOpen ? "> " : ">= ") + fmt(b.min);
        } else {
            rule = std::string("must be in ") + (b.minOpen ? "(" : "[") + fmt(b.min) + ", " +
                   fmt(b.max) + (b.maxOpen ? ")" : "]");
        }
        return require(b.field, v, b.unit, lo && hi, rule.c_str());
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

std::vector<ContactFieldBound> contactFieldBounds(const ContactFieldNames& n, bool inert) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    using P = ContactParams;
    // E* alone must be > 0 when the caller has no k_n to carry the stiffness instead.
    const bool modulusCarries = !inert && n.normalStiffness == nullptr;
    // A damping ratio β: ≥ 0, since a negative one feeds energy into every contact; ≤ 1, since
    // β = 1 is critical damping, where a normal impact stops rebounding (e_n = 0; physics.md V1:
    // e_n = exp(−πβ/√(1−β²)) for β < 1). β > 1 gives no restitution that β = 1 does not, and
    // only shrinks the stable time step by (√(1+β²) − β) → 1/(2β). So [0, 1], not [0, 1) (which
    // would exclude the perfectly inelastic limit e_n = 0) and not [0, ∞).
    const ContactFieldBound all[] = {
        {n.effectiveModulus, &P::effectiveModulus, 0.0, kInf, modulusCarries, true, "Pa"},
        {n.normalStiffness, &P::normalStiffness, 0.0, kInf, false, true, "N/m"},
        {n.shearStiffness, &P::shearStiffness, 0.0, kInf, false, true, "N/m"},
        {n.stiffnessRatio, &P::stiffnessRatio, 0.0, kInf, true, true, ""},
        {n.friction, &P::friction, 0.0, kInf, false, true, ""},
        {n.rollingFriction, &P::rollingFriction, 0.0, kInf, false, true, ""},
        {n.normalDampingRatio, &P::normalDampingRatio, 0.0, 1.0, false, false, ""},
        {n.shearDampingRatio, &P::shearDampingRatio, 0.0, 1.0, false, false, ""},
        {n.normalDampingCoeff, &P::normalDampingCoeff, 0.0, kInf, false, true, "N*s/m"},
        {n.shearDampingCoeff, &P::shearDampingCoeff, 0.0, kInf, false, true, "N*s/m"},
    };
    std::vector<ContactFieldBound> out;
    for (const ContactFieldBound& b : all) {
        if (b.field != nullptr) out.push_back(b);
    }
    return out;
}

Status validateContactParams(const ContactParams& c, std::string_view field,
                             const ContactFieldNames& n) {
    Checker check(field);
    const auto isSpring = [](double ContactParams::*m) {
        return m == &ContactParams::effectiveModulus || m == &ContactParams::normalStiffness ||
               m == &ContactParams::shearStiffness;
    };
    // The springs' own bounds first, then "E* or k_n > 0", then the rest.
    bool stiffnessChecked = false;
    const auto checkStiffness = [&] {
        stiffnessChecked = true;
        if (!check.status().isOk() || c.inert || n.normalStiffness == nullptr) return;
        if (c.effectiveModulus <= 0.0 && c.normalStiffness <= 0.0) {
            check.fail(std::string(n.effectiveModulus) + " = " + fmt(c.effectiveModulus) +
                       " Pa and ." + n.normalStiffness + " = " + fmt(c.normalStiffness) +
                       " N/m: one of them must be > 0 (a contact needs a stiffness)");
        }
    };
    for (const ContactFieldBound& b : contactFieldBounds(n, c.inert)) {
        if (!stiffnessChecked && !isSpring(b.member)) checkStiffness();
        check.within(b, c.*b.member);
    }
    if (!stiffnessChecked) checkStiffness();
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
