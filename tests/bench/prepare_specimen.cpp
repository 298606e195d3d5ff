// rhizo-prepare-specimen: prepares a soil specimen with core/scenes/specimen and prints what it
// achieved and how long it took. Usage:
//   rhizo-prepare-specimen [small|reference|small3d] [threads] [seed] [porosity]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/scenes/specimen/specimen.hpp"

namespace {

template <int D>
int prepareAndReport(rhizo::SpecimenSpec<D> spec, const std::string& name) {
    auto result = rhizo::prepareSpecimen(spec);
    if (!result) {
        std::printf("%s: %s\n", name.c_str(), result.status().toString().c_str());
        return 1;
    }
    const auto& r = result.value();
    const double particleSteps = static_cast<double>(r.particles) * static_cast<double>(r.steps);
    std::printf(
        "%s (%dD, %d threads, seed %llu): %lld particles, target porosity %.4f, achieved %.4f, "
        "coordination %.3f, mean stress %.1f Pa, unbalanced ratio %.2e, max overlap/R %.2e, "
        "preparation friction %.3f, %lld steps, wall time %.1f s, %.2f M particle-steps/s, "
        "state hash %016llx\n",
        name.c_str(), D, spec.threads, static_cast<unsigned long long>(spec.seed),
        static_cast<long long>(r.particles), spec.porosity, r.porosity, r.coordination,
        r.meanStress, r.unbalancedRatio, r.maxOverlapRatio, r.preparationFriction,
        static_cast<long long>(r.steps), r.wallTime, particleSteps / r.wallTime * 1e-6,
        static_cast<unsigned long long>(r.world.stateHash()));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string which = argc > 1 ? argv[1] : "small";
    const int threads = argc > 2 ? std::atoi(argv[2]) : 2;
    const unsigned long long seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
    const double porosity = argc > 4 ? std::atof(argv[4]) : 0.0;
    if (which == "small3d") {
        auto spec = rhizo::smallSpecimenSpec3();
        spec.threads = threads;
        spec.seed = seed;
        if (porosity > 0.0) spec.porosity = porosity;
        return prepareAndReport(spec, which);
    }
    auto spec = which == "reference" ? rhizo::referenceSpecimenSpec() : rhizo::smallSpecimenSpec();
    if (which == "deposit") spec.method = rhizo::PreparationMethod::kLayeredDeposition;
    spec.threads = threads;
    spec.seed = seed;
    if (porosity > 0.0) spec.porosity = porosity;
    return prepareAndReport(spec, which);
}
