#pragma once
/// The one set of bounds of ContactParams, used by World validation, the scenes' specs and the
/// server's converter (which names the fields as its proto does), and the rules of each law on
/// top of them. Messages name the field path, its value and the rule:
/// "materials.contact[0][0].friction = -0.1: must be finite and >= 0".

#include <string_view>
#include <vector>

#include "core/base/status.hpp"
#include "core/contact/contact_law.hpp"

namespace rhizo {

/// Names of the ContactParams fields in messages: the core's by default. A caller that reads them
/// from another schema (the server's proto) passes its own, nullptr for a field it does not have.
struct ContactFieldNames {
    const char* effectiveModulus = "effectiveModulus";
    const char* stiffnessRatio = "stiffnessRatio";
    const char* normalStiffness = "normalStiffness";
    const char* shearStiffness = "shearStiffness";
    const char* friction = "friction";
    const char* rollingFriction = "rollingFriction";
    const char* normalDampingRatio = "normalDampingRatio";
    const char* shearDampingRatio = "shearDampingRatio";
    const char* normalDampingCoeff = "normalDampingCoeff";
    const char* shearDampingCoeff = "shearDampingCoeff";
};

/// One bound of validateContactParams as data: the field (under the caller's names), the
/// interval it must lie in (max may be +∞) and its unit ("" = dimensionless). Every bound but
/// one is a field's own; the exception is "E* or k_n > 0", which the table states as E* > 0
/// when the caller has no k_n (a proto without explicit springs) and the pair is not inert.
struct ContactFieldBound {
    const char* field = "";
    double ContactParams::*member = nullptr;
    double min = 0.0, max = 0.0;
    bool minOpen = false, maxOpen = false;
    const char* unit = "";
};

/// The bounds validateContactParams checks, one per field `names` names, in its order; the
/// numbers live here alone (the server's field table reads them from this).
std::vector<ContactFieldBound> contactFieldBounds(const ContactFieldNames& names = {},
                                                  bool inert = false);

/// Bounds every law shares: E*, k_n, k_s, c_n, c_s ≥ 0 with E* or k_n > 0 (unless inert);
/// κ* > 0; μ, μ_r ≥ 0; β_n, β_s in [0, 1]; all finite. `field` prefixes each name
/// ("materials.contact[0][1]", "specimen.soil").
Status validateContactParams(const ContactParams& c, std::string_view field,
                             const ContactFieldNames& names = {});

/// `model` names a law that exists and is defined in D dimensions; the message names `field`.
template <int D>
Status validateContactModel(ContactModel model, std::string_view field);

/// The rules of `model`'s law on c beyond validateContactParams (e.g. Hertz–Mindlin: E* > 0 and
/// no explicit springs). Requires a valid model.
template <int D>
Status validateLawParams(const ContactParams& c, std::string_view field, ContactModel model);

}  // namespace rhizo
