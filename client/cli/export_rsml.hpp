#pragma once
/// A growth's root system as RSML 1.0 (the Root System Markup Language; schema in
/// tests/service/e2e/data/rsml.xsd): one <plant> per primary root, every lateral inside its
/// parent <root>, each root's polyline of its nodes and a "diameter" function with one sample
/// per node (domain "polyline"). Units: millimetres, resolution 1 (coordinates are in mm, the
/// simulation's axes: y up in 2D, z up in 3D); numbers in fixed notation (xs:decimal has no
/// exponent). Thread-safety: pure.

#include <string>

#include "rhizo/v1/service.pb.h"

namespace rhizo::cli {

struct RsmlMeta {
    std::string fileKey;       ///< the job id
    std::string lastModified;  ///< xs:dateTime, UTC ("2026-01-01T12:00:00Z")
    std::string user;
    int dimension = 2;
};

std::string rsmlDocument(const v1::GetTrajectoryResponse& roots, const RsmlMeta& meta);

}  // namespace rhizo::cli
