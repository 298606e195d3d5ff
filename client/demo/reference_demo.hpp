#pragma once
// The reference pullout scene (core/scenes/reference/reference_scene.hpp) as rhizo-demo runs it:
// the study's whole box (0.6 m × 0.4 m, ≈ 60,000 disks of 1.5–2.5 mm at porosity 0.20), a 10 mm
// root of σ̄_c = 10 MPa grown 40 mm down from the surface and pulled out vertically, with the soil
// beyond `margin` of the root dormant (the domain-size check of that margin:
// tests/bench/README.md). Prints each stage and returns the process exit code.

#include <cstdint>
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
    double elongationRate = 0.02;   ///< [m/s], > 0 (ReferenceSceneOptions::elongationRate)
    double pullVelocity = 0.005;    ///< [m/s], > 0
    double pullDistance = 0.01;     ///< the clamp's travel [m], > 0
    /// The lid during growth and pull (ReferenceSceneOptions::surcharge) [Pa], ≥ 0: 0 = the
    /// study's free surface, > 0 a servo holding that overburden.
    double surcharge = 0.0;
    std::uint64_t seed = 1;  ///< of the specimen (a --specimen file holds its own)
    /// The grown state (world and grower, `<grownFile>` and `<grownFile>.grower`): read from
    /// here when the files exist, and the growth skipped (a second pull of the same root), else
    /// written here after the growth; empty: kept nowhere.
    std::string grownFile;
    /// Sleeping grains (core/world/sleep.hpp) in growth and pull when > 0: no grain within this
    /// of the root's box sleeps [m]; 0 = the world's own setting (off in a prepared specimen).
    double sleepMargin = 0.0;
    /// Simulated time the grown state rests, under the pull's boundaries, before the pull [s],
    /// ≥ 0: lets the soil the growth left in motion settle (0 = pull at once).
    double restBeforePull = 0.0;
    /// The pull's replica (core/scenes/replica.hpp): r > 0 disturbs every free grain's velocity
    /// by ≤ 1e-6 m/s before the pull, seeded by r, to measure the chaos floor; 0 = as grown.
    std::uint64_t replica = 0;
    /// The contact dashpots' damping ratio β_n = β_s of every pair of materials during the pull
    /// [-], in [0, 1]; < 0 = the scene's (0.15). The study's contacts have "no extra damping"
    /// (PFC's rolling-resistance model has no dashpot by default), and a viscous dashpot makes
    /// the peak depend on the pull's rate: β = 0 tells how much of the rate effect it is.
    double pullDamping = -1.0;
    std::string seriesFile;  ///< the pull's force–displacement series as CSV; empty: none
    /// Print a line every this much growth [m] and pull travel [m]; 0 = stage results only.
    double progressEvery = 0.0;
};

int runReferenceDemo(const ReferenceDemoOptions& options);

}  // namespace rhizo::demo
