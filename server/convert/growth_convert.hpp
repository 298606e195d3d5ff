#pragma once
/// rhizo.v1.GrowthSpec → core GrowthSpec<D>, the one conversion of a growth spec. `resolveGrowth`
/// fills unset fields with the core's defaults (an empty seed_m is left empty: the core places the
/// root in a pore near the top centre) and checks the result as `growthToCore` does: every field with its
/// proto path and unit, the roots against the specimen's box, the limits, then the core's
/// validation. The specimen input itself is resolved by the caller.
/// Thread-safety: pure functions.

#include <string>
#include <vector>

#include "core/scenes/fidelity/stage_fidelity.hpp"
#include "core/scenes/growth/root_spec.hpp"
#include "core/scenes/stage_boundary.hpp"
#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

/// A growth's validated core spec and what the runner resolves in the world it starts in (a root
/// without seed_m has no seed: GrowthRun::start places it).
template <int D>
struct CoreGrowth {
    GrowthSpec<D> spec;
    bool surchargeFromLid = false;  ///< surcharge_pa and lid unset: the stress the lid carries
    /// The lid and side walls the growth sets before it starts (GrowthSpec.lid, .side; the
    /// servos' areas the specimen box's faces); unset ones are left as the specimen has them.
    StageBoundary boundary;
    std::int64_t checkpointEverySteps = 0;  ///< the job's checkpoint interval, 0: the server's
    StageFidelity fidelity;                 ///< the growth's knobs (fidelity_convert.hpp)
};

/// Fills unset fields (see the file comment), then checks the spec as `growthToCore` does;
/// `box` [m] per axis of the specimen the roots grow in (its size gives D).
Status resolveGrowth(v1::GrowthSpec& spec, const std::vector<double>& box, const std::string& path,
                     const Limits& limits);

/// The validated core spec of a resolved growth spec: every field with its proto path and unit,
/// the roots against the specimen's `box` [m] (D axes), the server's limits, then the core's
/// validateGrowthSpec; the first failure as a Status naming the field under `path`.
template <int D>
Result<CoreGrowth<D>> growthToCore(const v1::GrowthSpec& spec, const std::vector<double>& box,
                                   const std::string& path, const Limits& limits);

extern template Result<CoreGrowth<2>> growthToCore<2>(const v1::GrowthSpec&,
                                                      const std::vector<double>&,
                                                      const std::string&, const Limits&);
extern template Result<CoreGrowth<3>> growthToCore<3>(const v1::GrowthSpec&,
                                                      const std::vector<double>&,
                                                      const std::string&, const Limits&);

}  // namespace rhizo::server
