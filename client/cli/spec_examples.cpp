#include "client/cli/spec_examples.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace rhizo::cli {

namespace {

/// A 25 mm square 2D box of the default sand at porosity 0.22 (about 150 grains, ~1.5 s).
const std::string kSpecimen = R"({"dimension": 2, "box_m": [0.025, 0.025], "porosity": 0.22,
    "seed": 3})";

/// One 3 mm root grown 6 mm down into that specimen, fast (~4 s).
const std::string kGrowth = R"({"specimen": {"spec": )" + kSpecimen + R"(},
    "roots": [{"diameter_m": 0.003, "total_length_m": 0.006, "elongation_rate_m_per_s": 0.1,
               "expansion": {"max_strain_per_step": 2e-5}}]})";

/// `compact` indented two spaces a level, keys in the order written.
std::string pretty(const std::string& compact) {
    return nlohmann::ordered_json::parse(compact).dump(2) + "\n";
}

std::vector<SpecExample> kinds() {
    return {
        {"specimen", "a 2D granular specimen prepared to a target porosity",
         pretty(R"({"specimen": )" + kSpecimen + "}")},
        {"growth", "one root grown into an embedded specimen (which becomes a job of its own)",
         pretty(R"({"growth": )" + kGrowth + "}")},
        {"pullout", "the grown root pulled 3 mm at 5 cm/s: quick, so it warns not_quasi_static",
         pretty(R"({"pullout": {"growth": {"spec": )" + kGrowth +
                R"(}, "pull_velocity_m_per_s": 0.05, "max_displacement_m": 0.003}})")},
        {"shear", "direct shear of the unrooted specimen under 5 kPa",
         pretty(R"({"shear": {"specimen": )" + kSpecimen +
                R"(, "normal_stress_pa": 5000, "max_displacement_m": 0.002}})")},
        {"sweep", "the specimen at two porosities x three seeds (rhizo table --mean-over seed)",
         pretty(R"({"sweep": {"base": {"specimen": )" + kSpecimen +
                R"(}, "axes": [{"field": "specimen.porosity", "values": [0.22, 0.24]},
                               {"field": "specimen.seed", "values": [1, 2, 3]}]}})")},
    };
}

std::string readText(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

std::string studiesDir() {
    if (const char* dir = std::getenv("RHIZO_STUDIES_DIR"); dir != nullptr && *dir != '\0')
        return dir;
#ifdef RHIZO_SOURCE_DIR
    return std::string(RHIZO_SOURCE_DIR) + "/tests/studies";
#else
    return "";
#endif
}

std::vector<SpecExample> specExamples() {
    std::vector<SpecExample> all = kinds();
    const std::filesystem::path dir = studiesDir();
    std::error_code ec;
    if (dir.empty() || !std::filesystem::is_directory(dir, ec)) return all;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
        if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files)
        all.push_back({f.stem().string(), "study (" + f.string() + ")", readText(f)});
    return all;
}

}  // namespace rhizo::cli
