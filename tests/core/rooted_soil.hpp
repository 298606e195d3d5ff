#pragma once
/// Test scenes for pullout and direct shear: a tiny 2D soil specimen (a few hundred disks of
/// 1.5–2.5 mm, prepared once per test binary) and a straight bonded chain of root nodes
/// embedded in it (in 2D or 3D). The chain is built directly (addParticle-style in a rebuilt
/// WorldSpec plus force-free bonds), not grown with GrowthRun, for speed: the grains the chain
/// would overlap are left out and the soil is let to close in around it under a servo lid.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/scenes/specimen/specimen.hpp"
#include "core/world/world.hpp"

namespace rhizo::test {

/// A straight vertical chain (along axis D−1), node 0 on top.
struct ChainSpec {
    double x = 0.02;          ///< [m] along axis 0
    double x1 = 0.0;          ///< [m] along axis 1 (3D only)
    double topY = 0.038;      ///< centre of node 0 along the vertical axis D−1 [m]
    double diameter = 0.005;  ///< [m]
    double spacing = 0.003;   ///< node spacing [m] (0.6 d)
    int nodes = 8;
    double density = 1000.0;                                ///< [kg/m³]
    BondParams bond{20e6, 2.5, 10e6, 10e6, 0.0, 1.0, 1.0};  ///< Ē* 20 MPa, σ̄_c = c̄ = 10 MPa
    double soilFriction = 0.4;                              ///< root–soil μ [-]
    double soilRollingFriction = 0.1;
};

/// The tiny specimen: 40 mm × 40 mm box, ≈ 400 disks, the high walls servos at `lidStress`
/// (the lid is an overburden). The soil modulus is lowered to E* = 10 MPa (overlaps stay
/// ≈ p/E* = 1e-3 of a radius at 10 kPa) so that the critical step is √10 × longer: the tests
/// are about the scene logic and the force balance, not about the stiffness.
inline SpecimenSpec<2> tinySoilSpec(double lidStress) {
    SpecimenSpec<2> spec = smallSpecimenSpec();
    spec.box = Vec2(0.04, 0.04);
    spec.seed = 11;
    spec.confiningStress = lidStress;
    spec.soil.effectiveModulus = 10e6;
    spec.wall.effectiveModulus = 10e6;
    return spec;
}

/// The tiny specimen at 10 kPa, prepared once per test binary, as checkpoint bytes. If its
/// preparation fails, every test that asks for it fails with the cause (not only the first:
/// the others would otherwise go on with empty bytes).
inline const std::vector<std::byte>& tinySoilCheckpoint() {
    struct Prepared {
        std::vector<std::byte> bytes;
        std::string error;  ///< the preparation's status when it failed, else empty
    };
    static const Prepared prepared = [] {
        auto soil = prepareSpecimen(tinySoilSpec(10e3));
        if (!soil) return Prepared{{}, soil.status().toString()};
        return Prepared{soil->world.saveCheckpoint(), {}};
    }();
    if (!prepared.error.empty()) {
        ADD_FAILURE() << "preparing the tiny soil specimen failed: " << prepared.error;
    }
    return prepared.bytes;
}

/// Copies the soil of `soil` into a new world with one root material (id = old count) whose
/// contacts with the soil use the chain's friction, whose contacts with the walls and with
/// itself are inert (a root leaves through the lid; dense chains overlap beyond neighbours), and
/// the chain's nodes and bonds. Returns the node ids.
template <int D>
Result<World<D>> embedChain(const World<D>& soil, const ChainSpec& c,
                            std::vector<ParticleId>& nodes, int threads = 1) {
    const WorldState<D>& s = soil.state();
    WorldSpec<D> ws;
    ws.settings = s.settings;
    ws.settings.timeStep = s.timeStep;
    const std::size_t n = s.materials.count();
    ws.materials.density = s.materials.density;
    ws.materials.density.push_back(c.density);
    ws.materials.bond = s.materials.bond;
    ws.materials.bond.push_back(c.bond);
    ContactParams rootSoil = s.materials.pair(0, 0);
    rootSoil.friction = c.soilFriction;
    rootSoil.rollingFriction = c.soilRollingFriction;
    ws.materials.contact.resize((n + 1) * (n + 1));
    for (std::size_t a = 0; a <= n; ++a) {
        for (std::size_t b = 0; b <= n; ++b) {
            ContactParams p;
            if (a < n && b < n) {
                p = s.materials.pair(static_cast<MaterialId>(a), static_cast<MaterialId>(b));
            } else if (a == n && b == n) {
                p = inertContact();  // nodes of one chain (next-but-one nodes may overlap)
            } else {
                p = (a == 0 || b == 0) ? rootSoil : inertContact();
            }
            ws.materials.contact[a * (n + 1) + b] = p;
        }
    }
    ws.walls = s.walls.spec;
    std::vector<Vec<D>> centres;
    for (int k = 0; k < c.nodes; ++k) {
        Vec<D> x = Vec<D>::Zero();
        x[0] = c.x;
        if constexpr (D == 3) x[1] = c.x1;
        x[D - 1] = c.topY - k * c.spacing;
        centres.push_back(x);
    }
    const auto& ps = s.particles;
    for (std::size_t k = 0; k < ps.size(); ++k) {
        bool clear = true;
        for (const Vec<D>& x : centres) {
            clear = clear && (ps.position[k] - x).norm() > ps.radius[k] + 0.5 * c.diameter;
        }
        if (!clear) continue;
        ParticleSpec<D> p;
        p.position = ps.position[k];
        p.velocity = ps.velocity[k];
        p.radius = ps.radius[k];
        p.material = ps.material[k];
        ws.particles.push_back(p);
    }
    nodes.clear();
    for (const Vec<D>& x : centres) {
        ParticleSpec<D> p;
        p.position = x;
        p.radius = 0.5 * c.diameter;
        p.material = static_cast<MaterialId>(n);
        nodes.push_back(static_cast<ParticleId>(ws.particles.size()));
        ws.particles.push_back(p);
    }
    for (int k = 0; k + 1 < c.nodes; ++k) {
        ws.bonds.push_back(
            {nodes[k], nodes[k + 1], static_cast<std::uint8_t>(ws.materials.bond.size() - 1)});
    }
    return World<D>::create(ws, threads);
}

/// Lets the soil close in around the chain with every node held (so the bonds stay force-free,
/// however weak), local damping α for `steps`; then the nodes below the top one are released
/// (the top node stays held, like a grown root's anchored base) and the chain finds its
/// equilibrium in another steps/5 damped steps; damping is off at the end.
template <int D>
Status settleAroundChain(World<D>& world, const std::vector<ParticleId>& nodes, std::int64_t steps,
                         double alpha = 0.5) {
    for (ParticleId id : nodes) {
        RHIZO_RETURN_IF_ERROR(
            world.setMotion(id, Motion::kPrescribed, Vec<D>::Zero(), zeroSpin<D>()));
    }
    RHIZO_RETURN_IF_ERROR(world.setLocalDamping(alpha));
    RHIZO_RETURN_IF_ERROR(world.run(steps));
    for (std::size_t k = 1; k < nodes.size(); ++k) {
        RHIZO_RETURN_IF_ERROR(
            world.setMotion(nodes[k], Motion::kFree, Vec<D>::Zero(), zeroSpin<D>()));
    }
    RHIZO_RETURN_IF_ERROR(world.run(steps / 5));
    return world.setLocalDamping(0.0);
}

}  // namespace rhizo::test
