#include "tests/bench/lammps_data.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unordered_map>

namespace rhizo::bench {

namespace {

std::string trim(const std::string& s) {
    const auto comment = s.find('#');
    std::string t = comment == std::string::npos ? s : s.substr(0, comment);
    const auto b = t.find_first_not_of(" \t\r");
    if (b == std::string::npos) return {};
    const auto e = t.find_last_not_of(" \t\r");
    return t.substr(b, e - b + 1);
}

std::vector<std::string> words(const std::string& s) {
    std::istringstream in(s);
    std::vector<std::string> out;
    std::string w;
    while (in >> w) out.push_back(w);
    return out;
}

bool toDouble(const std::string& s, double& out) {
    char* end = nullptr;
    out = std::strtod(s.c_str(), &end);
    return end != s.c_str() && *end == '\0';
}

bool toInt(const std::string& s, std::int64_t& out) {
    char* end = nullptr;
    out = std::strtoll(s.c_str(), &end, 10);
    return end != s.c_str() && *end == '\0';
}

Status lineError(const std::string& path, std::size_t line, const std::string& what) {
    return invalidArgument(path + ":" + std::to_string(line) + ": " + what);
}

/// Text after `"key":` in a flat JSON object, or npos.
std::size_t jsonValue(const std::string& json, const std::string& key) {
    const auto k = json.find("\"" + key + "\"");
    if (k == std::string::npos) return std::string::npos;
    const auto colon = json.find(':', k);
    return colon == std::string::npos ? std::string::npos : colon + 1;
}

bool jsonArray3(const std::string& json, const std::string& key, std::array<double, 3>& out) {
    auto at = jsonValue(json, key);
    if (at == std::string::npos) return false;
    at = json.find('[', at);
    const auto close = json.find(']', at);
    if (at == std::string::npos || close == std::string::npos) return false;
    std::string body = json.substr(at + 1, close - at - 1);
    std::replace(body.begin(), body.end(), ',', ' ');
    const auto w = words(body);
    if (w.size() != 3) return false;
    for (int k = 0; k < 3; ++k) {
        if (!toDouble(w[k], out[k])) return false;
    }
    return true;
}

Status readMeta(const std::string& path, LammpsScene& scene) {
    std::ifstream in(path);
    if (!in) return invalidArgument("cannot open scene metadata " + path);
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string json = buf.str();
    const auto at = jsonValue(json, "dim");
    if (at == std::string::npos) return invalidArgument(path + ": no \"dim\"");
    const int dim = std::atoi(json.c_str() + at);
    if (dim != 2 && dim != 3) {
        return invalidArgument(path + ": \"dim\" = " + std::to_string(dim) + ", must be 2 or 3");
    }
    scene.dimension = dim;
    if (!jsonArray3(json, "lo", scene.metaLo) || !jsonArray3(json, "hi", scene.metaHi)) {
        return invalidArgument(path + ": \"lo\" and \"hi\" must be arrays of 3 numbers");
    }
    return Status::ok();
}

}  // namespace

Result<LammpsScene> readLammpsScene(const std::string& dataPath) {
    LammpsScene scene;
    const std::string suffix = ".data";
    if (dataPath.size() <= suffix.size() ||
        dataPath.compare(dataPath.size() - suffix.size(), suffix.size(), suffix) != 0) {
        return invalidArgument("scene file " + dataPath + " must end in .data");
    }
    RHIZO_RETURN_IF_ERROR(
        readMeta(dataPath.substr(0, dataPath.size() - suffix.size()) + ".json", scene));

    std::ifstream in(dataPath);
    if (!in) return invalidArgument("cannot open scene " + dataPath);
    std::string raw;
    std::size_t lineNo = 1;
    std::getline(in, raw);  // the first line is a title
    std::int64_t atomCount = -1;
    bool box[3] = {false, false, false};
    enum class Section { kHeader, kAtoms, kVelocities, kSkip } section = Section::kHeader;
    std::unordered_map<std::int64_t, std::size_t> byId;
    std::size_t velocities = 0;
    while (std::getline(in, raw)) {
        ++lineNo;
        const std::string line = trim(raw);
        if (line.empty()) continue;
        const auto w = words(line);
        if (std::isalpha(static_cast<unsigned char>(line[0]))) {
            if (w[0] == "Atoms") {
                if (atomCount < 0)
                    return lineError(dataPath, lineNo, "Atoms before the atom count");
                section = Section::kAtoms;
            } else if (w[0] == "Velocities") {
                section = Section::kVelocities;
            } else if (w[0] == "Masses" || w[0] == "Pair" || w[0] == "PairIJ") {
                section = Section::kSkip;
            } else {
                return lineError(dataPath, lineNo, "unsupported section '" + w[0] + "'");
            }
            continue;
        }
        if (section == Section::kHeader) {
            if (w.size() == 2 && w[1] == "atoms") {
                if (!toInt(w[0], atomCount) || atomCount <= 0) {
                    return lineError(dataPath, lineNo, "bad atom count '" + w[0] + "'");
                }
            } else if (w.size() == 4 && w[3].size() == 3 && w[3][1] == 'h' && w[3][2] == 'i' &&
                       w[3][0] >= 'x' && w[3][0] <= 'z') {
                const int axis = w[3][0] - 'x';
                if (!toDouble(w[0], scene.boxLo[axis]) || !toDouble(w[1], scene.boxHi[axis])) {
                    return lineError(dataPath, lineNo, "bad box bounds");
                }
                box[axis] = true;
            } else if (w.size() == 3 && w[1] == "atom" && w[2] == "types") {
                // one type is all the scenes use; the type column is ignored
            } else {
                return lineError(dataPath, lineNo, "unsupported header line '" + line + "'");
            }
            continue;
        }
        if (section == Section::kSkip) continue;
        if (section == Section::kAtoms) {
            if (w.size() < 7) {
                return lineError(dataPath, lineNo,
                                 "Atoms line needs 'id type diameter density x y z'");
            }
            DataAtom a;
            bool ok = toInt(w[0], a.id) && toDouble(w[2], a.diameter) && toDouble(w[3], a.density);
            for (int k = 0; k < 3; ++k) ok = ok && toDouble(w[4 + k], a.position[k]);
            if (!ok || a.diameter <= 0.0 || a.density <= 0.0) {
                return lineError(dataPath, lineNo, "bad Atoms line '" + line + "'");
            }
            if (!byId.emplace(a.id, scene.atoms.size()).second) {
                return lineError(dataPath, lineNo, "duplicate atom id " + std::to_string(a.id));
            }
            scene.atoms.push_back(a);
        } else {
            if (w.size() < 7) {
                return lineError(dataPath, lineNo, "Velocities line needs 'id vx vy vz wx wy wz'");
            }
            std::int64_t id = 0;
            if (!toInt(w[0], id) || byId.count(id) == 0) {
                return lineError(dataPath, lineNo, "Velocities for unknown atom '" + w[0] + "'");
            }
            DataAtom& a = scene.atoms[byId[id]];
            bool ok = true;
            for (int k = 0; k < 3; ++k) {
                ok = ok && toDouble(w[1 + k], a.velocity[k]) &&
                     toDouble(w[4 + k], a.angularVelocity[k]);
            }
            if (!ok) return lineError(dataPath, lineNo, "bad Velocities line '" + line + "'");
            ++velocities;
        }
    }
    if (!box[0] || !box[1] || !box[2]) return invalidArgument(dataPath + ": box bounds missing");
    if (static_cast<std::int64_t>(scene.atoms.size()) != atomCount) {
        return invalidArgument(dataPath + ": header says " + std::to_string(atomCount) +
                               " atoms, file has " + std::to_string(scene.atoms.size()));
    }
    if (velocities != 0 && velocities != scene.atoms.size()) {
        return invalidArgument(dataPath + ": Velocities for " + std::to_string(velocities) +
                               " of " + std::to_string(scene.atoms.size()) + " atoms");
    }
    scene.hasVelocities = velocities != 0;
    return scene;
}

}  // namespace rhizo::bench
