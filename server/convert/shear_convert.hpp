#pragma once
/// rhizo.v1.ShearSpec → core DirectShearSpec<D>, the one conversion of a direct-shear spec.
/// `checkShearFields` checks the fields of a resolved spec (every unset field filled with the
/// core's default, the split height with half the box height: trial_convert's resolveShear)
/// with their proto path, unit and range against the specimen's box and the server's step
/// limit ("shear.split_height_m = 1 m: must be in (0, 0.02) m"); `shearToCore<D>` checks them,
/// then converts. What depends on the specimen's grains (the frame spacing from the bottom and
/// the top) the core checks when it builds the box (validateDirectShearSpec).
/// Thread-safety: pure functions.

#include <string>
#include <vector>

#include "core/scenes/shear/direct_shear.hpp"
#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

/// `box` [m] per axis of the specimen the shear descends from.
Status checkShearFields(const v1::ShearSpec& spec, const std::vector<double>& box,
                        const std::string& path, const Limits& limits);

/// The validated core spec of a resolved shear spec for a specimen of `box` [m] (its size is
/// D), its World built with `threads`, or the first bad field naming its path under `path`.
template <int D>
Result<DirectShearSpec<D>> shearToCore(const v1::ShearSpec& spec, const std::vector<double>& box,
                                       const std::string& path, const Limits& limits, int threads);

extern template Result<DirectShearSpec<2>> shearToCore<2>(const v1::ShearSpec&,
                                                          const std::vector<double>&,
                                                          const std::string&, const Limits&, int);
extern template Result<DirectShearSpec<3>> shearToCore<3>(const v1::ShearSpec&,
                                                          const std::vector<double>&,
                                                          const std::string&, const Limits&, int);

}  // namespace rhizo::server
