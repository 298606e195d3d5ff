/// Checkpoints: the complete state of a World in a versioned binary format with a checksum.
///
/// Layout (little-endian, this build's double layout): the envelope of core/base/envelope.hpp
/// with magic "RHZOCKPT" around the fields of state_fields.hpp in order. Loading checks magic,
/// version, dimension, size and checksum before reading a field, reads with bounds checks, then
/// checks the cross-references (indices, sizes) before building the World: a bad buffer is refused
/// with kDataLoss and nothing is half-loaded.

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/base/envelope.hpp"
#include "core/base/format.hpp"
#include "core/base/hasher.hpp"
#include "core/neighbor/neighbor_list.hpp"
#include "core/world/state_fields.hpp"
#include "core/world/world.hpp"
#include "core/world/world_validation.hpp"

namespace rhizo {

namespace {

// Version 2: settings.adaptiveTimeStep. Version 4: insertedSinceBuild, and the force slots
// pairs.forceOnJ and wallPairs.forceOnWall (read by scenes between steps). Version 5: the sleep
// section (a presence byte, then settings.sleep and the sleeping grains' state when present;
// core/world/sleep.hpp). Version 6: watchdog.springScale (the watchdog's check 4). Version 7:
// the sleepers' kept contacts at the end of the sleep section (core/neighbor/kept_contacts.hpp).
constexpr std::uint32_t kVersion = 7;
constexpr EnvelopeFormat kFormat{{'R', 'H', 'Z', 'O', 'C', 'K', 'P', 'T'}, kVersion, "checkpoint"};
// Versions 4 to 6 are still read, so the checkpoints a results database holds stay readable:
// version 6 is version 7 without the kept contacts (none is kept: the sleepers' contacts with
// frozen bodies restart from zero when they wake, as they did then); version 5 is version 6
// without watchdog.springScale (it is then taken as energyScale, so check 4 on an old run is no
// more sensitive than the energy check); version 4 is version 5 without sections (a world that
// never slept).
constexpr std::uint32_t kOldestVersion = 4;

struct Writer {
    std::vector<std::byte> out;
    void raw(const void* p, std::size_t n) {
        const auto* b = static_cast<const std::byte*>(p);
        out.insert(out.end(), b, b + n);
    }
    template <class T>
    void scalar(const T& v) {
        raw(&v, sizeof v);
    }
    void count(std::size_t& n) { scalar(static_cast<std::uint64_t>(n)); }
    template <class C>
    void column(const C& c) {
        scalar(static_cast<std::uint64_t>(c.size()));
        raw(c.data(), c.size() * sizeof(typename C::value_type));
    }
    template <class F>
    void section(bool present, const F& f) {
        scalar(present);
        if (present) f();
    }
    template <class T>
    void scalarSince(std::uint32_t /*version*/, T& x) {
        scalar(x);
    }
    template <class C>
    void columnSince(std::uint32_t /*version*/, const C& c) {
        column(c);
    }
};

struct Reader {
    std::span<const std::byte> in;
    std::size_t at = 0;
    bool failed = false;
    bool take(void* p, std::size_t n) {
        if (failed || n > in.size() - at) {
            failed = true;
            return false;
        }
        std::memcpy(p, in.data() + at, n);
        at += n;
        return true;
    }
    template <class T>
    void scalar(T& v) {
        take(&v, sizeof v);
    }
    /// A bool is read as a byte that must be 0 or 1 (any other pattern is not a bool).
    void scalar(bool& v) {
        std::uint8_t byte = 0;
        take(&byte, 1);
        if (byte > 1) failed = true;
        v = byte == 1;
    }
    void count(std::size_t& n) {
        std::uint64_t k = 0;
        scalar(k);
        // A vector of structs needs at least one byte per element: caps absurd counts.
        if (failed || k > in.size() - at) {
            failed = true;
            k = 0;
        }
        n = static_cast<std::size_t>(k);
    }
    template <class C>
    void column(C& c) {
        std::uint64_t k = 0;
        scalar(k);
        const std::size_t elem = sizeof(typename C::value_type);
        if (failed || k > (in.size() - at) / elem) {
            failed = true;
            return;
        }
        c.resize(static_cast<std::size_t>(k));
        take(c.data(), c.size() * elem);
    }
    std::uint32_t version = kVersion;  ///< the stored payload's format version
    /// The presence byte decides (the state being read has nothing to go by); a version-4
    /// payload has no sections, so none is present.
    template <class F>
    void section(bool /*present*/, const F& f) {
        if (version < 5) return;
        bool stored = false;
        scalar(stored);
        if (stored && !failed) f();
    }
    /// A field added in `since`: absent from older payloads (left as it is).
    template <class T>
    void scalarSince(std::uint32_t since, T& x) {
        if (version >= since) scalar(x);
    }
    template <class C>
    void columnSince(std::uint32_t since, C& c) {
        if (version >= since) column(c);
    }
};

struct HashVisitor {
    Hasher h;
    template <class T>
    void scalar(const T& v) {
        h.value(v);
    }
    void count(std::size_t& n) { h.value(static_cast<std::uint64_t>(n)); }
    template <class C>
    void column(const C& c) {
        h.value(static_cast<std::uint64_t>(c.size()));
        h.bytes(c.data(), c.size() * sizeof(typename C::value_type));
    }
    /// An absent section adds nothing: the hash of a world without it is unchanged.
    template <class F>
    void section(bool present, const F& f) {
        if (!present) return;
        h.value(std::uint8_t{1});
        f();
    }
    template <class T>
    void scalarSince(std::uint32_t /*version*/, T& x) {
        scalar(x);
    }
    template <class C>
    void columnSince(std::uint32_t /*version*/, const C& c) {
        column(c);
    }
};

/// The settings, materials and walls as creation would validate them (a buffer with a valid
/// checksum may still have been written by a foreign or broken program).
template <int D>
Status checkValues(const WorldState<D>& w) {
    Status s = validateSettings(w.settings);
    if (s) s = validateMaterials<D>(w.materials, w.settings.contactModel);
    for (std::size_t k = 0; s && k < w.walls.size(); ++k) {
        s = validateWall(w.walls.spec[k], "walls[" + std::to_string(k) + "]", w.materials.count());
    }
    if (s && !(std::isfinite(w.timeStep) && w.timeStep > 0.0)) {
        s = invalidArgument("timeStep = " + fmt(w.timeStep) + " s: must be finite and > 0");
    }
    if (!s) return dataLoss("checkpoint holds an invalid value: " + s.message());
    return Status::ok();
}

template <int D>
bool isFinite(const ContactHistory<D>& h) noexcept {
    if (!std::isfinite(h.referenceOverlap)) return false;
    if constexpr (D == 2) {
        return std::isfinite(h.shearForce) && std::isfinite(h.rollingMoment);
    } else {
        return h.shearForce.allFinite() && h.rollingMoment.allFinite();
    }
}

/// The kept contacts: one length, pairs of existing ids in strictly ascending order (a < b),
/// finite histories.
template <int D>
Status checkKept(const WorldState<D>& w) {
    const auto& k = w.sleep.kept;
    if (k.b.size() != k.size() || k.history.size() != k.size()) {
        return dataLoss("checkpoint kept-contact arrays differ in length");
    }
    const auto& ids = w.particles.indexOfId;
    auto exists = [&](ParticleId id) {
        return id >= 0 && static_cast<std::size_t>(id) < ids.size() && ids[id] >= 0;
    };
    for (std::size_t c = 0; c < k.size(); ++c) {
        if (!exists(k.a[c]) || !exists(k.b[c]) || k.a[c] >= k.b[c] || !isFinite(k.history[c]) ||
            (c > 0 && std::make_pair(k.a[c - 1], k.b[c - 1]) >= std::make_pair(k.a[c], k.b[c]))) {
            return dataLoss("checkpoint kept contact " + std::to_string(c) +
                            " names a missing id, is out of order or is not finite");
        }
    }
    return Status::ok();
}

/// The sleeping grains' columns: one length, at most the id count, flags 0 or 1, finite loads (a
/// sleeper freed by setMotion since the last check keeps its flag until the next one clears it).
template <int D>
Status checkSleep(const WorldState<D>& w) {
    const auto& s = w.sleep;
    const std::size_t n = s.calm.size();
    if (s.asleep.size() != n || s.liveAtCheck.size() != n || s.load.size() != n ||
        s.loadScale.size() != n || n > w.particles.indexOfId.size()) {
        return dataLoss("checkpoint sleep arrays differ in length or exceed the id table");
    }
    for (std::size_t id = 0; id < n; ++id) {
        if (s.asleep[id] > 1 || s.liveAtCheck[id] > 1 || s.calm[id] < 0 ||
            !s.load[id].allFinite() || !std::isfinite(s.loadScale[id])) {
            return dataLoss("checkpoint sleep state of id " + std::to_string(id) + " is invalid");
        }
    }
    return checkKept(w);
}

template <int D>
Status checkConsistency(const WorldState<D>& w) {
    RHIZO_RETURN_IF_ERROR(checkValues(w));
    const auto& ps = w.particles;
    const std::size_t n = ps.size();
    auto sized = [n](std::size_t k) { return k == n; };
    if (!(sized(ps.velocity.size()) && sized(ps.spin.size()) && sized(ps.force.size()) &&
          sized(ps.torque.size()) && sized(ps.radius.size()) && sized(ps.mass.size()) &&
          sized(ps.invMass.size()) && sized(ps.invInertia.size()) && sized(ps.inertia.size()) &&
          sized(ps.material.size()) && sized(ps.motion.size()) &&
          sized(ps.prescribedVelocity.size()) && sized(ps.prescribedSpin.size()) &&
          sized(ps.id.size()) && sized(ps.referencePosition.size()) &&
          sized(ps.referenceRadius.size()) && sized(ps.externalForce.size()) &&
          sized(w.massFromDensity.size()))) {
        return dataLoss("checkpoint particle arrays differ in length");
    }
    const std::size_t nm = w.materials.count();
    if (nm == 0 || w.materials.contact.size() != nm * nm)
        return dataLoss("checkpoint material table is inconsistent");
    for (std::size_t p = 0; p < n; ++p) {
        if (ps.material[p] >= nm || ps.id[p] < 0 ||
            static_cast<std::size_t>(ps.id[p]) >= ps.indexOfId.size() ||
            ps.indexOfId[ps.id[p]] != static_cast<std::int32_t>(p) ||
            (ps.motion[p] != Motion::kFree && ps.motion[p] != Motion::kPrescribed &&
             ps.motion[p] != Motion::kFrozen)) {
            return dataLoss("checkpoint particle " + std::to_string(p) +
                            " has a bad material, id or motion");
        }
    }
    for (std::size_t p = 0; p < n; ++p) {
        if (!(std::isfinite(ps.radius[p]) && ps.radius[p] > 0.0 && std::isfinite(ps.mass[p]) &&
              ps.mass[p] > 0.0 && std::isfinite(ps.inertia[p]) && ps.inertia[p] > 0.0 &&
              std::isfinite(ps.invMass[p]) && ps.invMass[p] >= 0.0 &&
              std::isfinite(ps.invInertia[p]) && ps.invInertia[p] >= 0.0 &&
              ps.position[p].allFinite() && ps.velocity[p].allFinite() &&
              ps.referencePosition[p].allFinite() && std::isfinite(ps.referenceRadius[p]))) {
            return dataLoss("checkpoint particle " + std::to_string(p) +
                            " has a non-finite or non-positive radius, mass or position");
        }
    }
    // Every stable id maps to its particle or to −1 (none): nothing points outside the store.
    for (std::size_t id = 0; id < ps.indexOfId.size(); ++id) {
        const std::int32_t k = ps.indexOfId[id];
        if (k < -1 || k >= static_cast<std::int32_t>(n) ||
            (k >= 0 && ps.id[k] != static_cast<ParticleId>(id))) {
            return dataLoss("checkpoint id table entry " + std::to_string(id) + " is out of range");
        }
    }
    for (ParticleId id : w.insertedSinceBuild) {
        if (id < 0 || static_cast<std::size_t>(id) >= w.particles.indexOfId.size() ||
            w.particles.indexOfId[id] < 0) {
            return dataLoss("checkpoint lists an inserted body id " + std::to_string(id) +
                            " that does not exist");
        }
    }
    RHIZO_RETURN_IF_ERROR(checkSleep(w));
    const auto& pl = w.pairs;
    if (pl.j.size() != pl.i.size() || pl.history.size() != pl.i.size() ||
        pl.bond.size() != pl.i.size() || pl.forceOnJ.size() != pl.i.size()) {
        return dataLoss("checkpoint pair arrays differ in length");
    }
    for (std::size_t c = 0; c < pl.size(); ++c) {
        if (pl.i[c] < 0 || pl.j[c] <= pl.i[c] || static_cast<std::size_t>(pl.j[c]) >= n ||
            (c > 0 &&
             std::make_pair(pl.i[c - 1], pl.j[c - 1]) >= std::make_pair(pl.i[c], pl.j[c])) ||
            pl.bond[c] >= static_cast<std::int32_t>(w.bonds.size())) {
            return dataLoss("checkpoint pair " + std::to_string(c) +
                            " is out of range or out of order");
        }
    }
    const std::size_t nw = w.walls.size();
    if (w.walls.force.size() != nw || w.walls.contactStiffness.size() != nw ||
        w.walls.displacementSinceBuild.size() != nw) {
        return dataLoss("checkpoint wall arrays differ in length");
    }
    const auto& wp = w.wallPairs;
    if (wp.wall.size() != wp.particle.size() || wp.history.size() != wp.particle.size() ||
        wp.forceOnWall.size() != wp.particle.size()) {
        return dataLoss("checkpoint wall-pair arrays differ in length");
    }
    for (std::size_t c = 0; c < wp.size(); ++c) {
        if (wp.particle[c] < 0 || static_cast<std::size_t>(wp.particle[c]) >= n || wp.wall[c] < 0 ||
            static_cast<std::size_t>(wp.wall[c]) >= nw) {
            return dataLoss("checkpoint wall pair " + std::to_string(c) + " is out of range");
        }
    }
    const auto& bs = w.bonds;
    const std::size_t nb = bs.a.size();
    if (bs.b.size() != nb || bs.param.size() != nb || bs.broken.size() != nb ||
        bs.history.size() != nb || bs.pair.size() != nb) {
        return dataLoss("checkpoint bond arrays differ in length");
    }
    for (std::size_t b = 0; b < nb; ++b) {
        auto bad = [&](ParticleId id) {
            return id < 0 || static_cast<std::size_t>(id) >= ps.indexOfId.size() ||
                   ps.indexOfId[id] < 0;
        };
        if (bad(bs.a[b]) || bad(bs.b[b]) || bs.param[b] >= w.materials.bond.size() ||
            bs.pair[b] >= static_cast<std::int32_t>(pl.size()) ||
            (!bs.broken[b] && bs.pair[b] < 0)) {
            return dataLoss("checkpoint bond " + std::to_string(b) + " is out of range");
        }
    }
    return Status::ok();
}

/// Rebuilds what the checkpoint does not hold from what it does: the gather tables (by the
/// neighbour pass's own builders), the zeroed force slots, and the active set.
template <int D>
void rebuildDerived(WorldState<D>& w) {
    auto& pl = w.pairs;
    const std::size_t n = w.particles.size();
    pl.torqueOnI.assign(pl.size(), zeroSpin<D>());
    pl.torqueOnJ.assign(pl.size(), zeroSpin<D>());
    buildGatherTables(pl, n);
    auto& wp = w.wallPairs;
    wp.torqueOnParticle.assign(wp.size(), zeroSpin<D>());
    wp.normalStiffness.assign(wp.size(), 0.0);
    buildWallGatherTable(wp, n);
    auto& bs = w.bonds;
    bs.breakNow.assign(bs.size(), BreakMode::kNone);
    bs.maxNormalStress.assign(bs.size(), 0.0);
    bs.maxShearStress.assign(bs.size(), 0.0);
    refreshActiveSet(w);
}

/// The format version in an envelope's header (0 when the bytes are too short to hold one);
/// openEnvelope then checks it with everything else.
std::uint32_t storedVersion(std::span<const std::byte> bytes) {
    std::uint32_t version = 0;
    if (bytes.size() >= 12) std::memcpy(&version, bytes.data() + 8, sizeof version);
    return version;
}

}  // namespace

template <int D>
std::vector<std::byte> World<D>::saveCheckpoint() const {
    Writer payload;
    visitState(payload, state_);
    return sealEnvelope(kFormat, D, payload.out);
}

template <int D>
Result<World<D>> World<D>::loadCheckpoint(std::span<const std::byte> bytes, int threads) {
    const std::uint32_t stored = storedVersion(bytes);
    EnvelopeFormat format = kFormat;
    if (stored >= kOldestVersion && stored < kVersion) format.version = stored;
    auto opened = openEnvelope(format, D, bytes);
    if (!opened) return opened.status();
    const std::span<const std::byte> payload = *opened;
    WorldState<D> state;
    Reader reader{payload};
    reader.version = format.version;
    visitState(reader, state);
    if (reader.failed || reader.at != payload.size()) {
        return dataLoss("checkpoint payload does not match the format (truncated field)");
    }
    if (format.version < 6) state.watchdog.springScale = state.watchdog.energyScale;
    RHIZO_RETURN_IF_ERROR(checkConsistency(state));
    rebuildDerived(state);
    return World(std::move(state), threads);
}

template <int D>
std::uint64_t World<D>::stateHash() const {
    HashVisitor v;
    visitState(v, state_);
    return v.h.digest();
}

template std::vector<std::byte> World<2>::saveCheckpoint() const;
template std::vector<std::byte> World<3>::saveCheckpoint() const;
template Result<World<2>> World<2>::loadCheckpoint(std::span<const std::byte>, int);
template Result<World<3>> World<3>::loadCheckpoint(std::span<const std::byte>, int);
template std::uint64_t World<2>::stateHash() const;
template std::uint64_t World<3>::stateHash() const;

}  // namespace rhizo
