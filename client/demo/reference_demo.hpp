#pragma once
// The reference pullout scene (core/scenes/reference/reference_scene.hpp) as rhizo-demo runs it: the
// study's whole box (0.6 m × 0.4 m, ≈ 60,000 disks of 1.5–2.5 mm at porosity 0.20), a 10 mm root
// of σ̄_c = 10 MPa grown 40 mm down from the surface and pulled out vertically, with the soil
// beyond `margin` of the root dormant (the domain-size check of that margin:
// tests/bench/README.md). Prints each stage and returns the process exit code.

#include <string>

#include "core/scenes/reference/reference_scene.hpp"

namespace rhizo::demo {

struct ReferenceDemoOptions {
    int threads = 1;
    /// Read the prepared specimen from here when the file exists, else prepare it (several
    /// minutes) and write it here; empty: prepare it and keep nothing.
    std::string specimenFile;
    /// Dormant soil beyond this distance from the root [m]; 0 = none.
    double margin = kReferenceDormantMargin;
    double rootLength = 0.04;       ///< the length the root is grown to [m], > 0
    double growthPressure = 0.8e6;  ///< p_g [Pa], > 0 (ReferenceSceneOptions::growthPressure)
};

int runReferenceDemo(const ReferenceDemoOptions& options);

}  // namespace rhizo::demo
