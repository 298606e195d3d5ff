#pragma once
/// Reader for the peer benchmark's scene files (/work/shared/peers/scenes): a LAMMPS `read_data`
/// file of `atom_style sphere` (Atoms lines `id type diameter density x y z`, optional
/// Velocities lines `id vx vy vz wx wy wz`) and the JSON beside it (`dim`, `lo`, `hi`).
/// Only what the benchmark scenes use is supported; anything else is an error naming the line.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/base/status.hpp"

namespace rhizo::bench {

/// One atom of a data file, in SI units.
struct DataAtom {
    std::int64_t id = 0;
    double diameter = 0.0;                    ///< [m]
    double density = 0.0;                     ///< [kg/m³]
    std::array<double, 3> position{};         ///< [m]
    std::array<double, 3> velocity{};         ///< [m/s]; 0 when the file has no Velocities
    std::array<double, 3> angularVelocity{};  ///< [rad/s]; 0 when the file has no Velocities
};

/// A scene: the atoms in file order, the data file's box and the JSON's dimension.
struct LammpsScene {
    int dimension = 3;               ///< 2 or 3, from the JSON
    std::array<double, 3> boxLo{};   ///< data file xlo ylo zlo [m] (what LAMMPS walls use)
    std::array<double, 3> boxHi{};   ///< data file xhi yhi zhi [m]
    std::array<double, 3> metaLo{};  ///< JSON `lo` [m] (what analyze.py uses)
    std::array<double, 3> metaHi{};  ///< JSON `hi` [m]
    bool hasVelocities = false;
    std::vector<DataAtom> atoms;
};

/// Reads `dataPath` and the JSON next to it (same path with `.data` replaced by `.json`).
Result<LammpsScene> readLammpsScene(const std::string& dataPath);

}  // namespace rhizo::bench
