// A sleeper's contacts with other frozen bodies keep their history while they are not listed
// (core/neighbor/kept_contacts.hpp): a grain on a slope, held by friction and rolling resistance,
// sleeps and wakes five times and does not move, its tangential spring given back bit for bit;
// a settled bed that falls asleep and is woken has its contacts' tangential springs where the
// same bed awake has them; the same bits at 1 and 2 threads and from a checkpoint; contacts out
// of reach when a body wakes are forgotten; version-6 checkpoints (no kept contacts) are read.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <utility>
#include <vector>

#include "core/base/envelope.hpp"
#include "core/world/sleep.hpp"
#include "core/world/world.hpp"
#include "tests/core/world/sleep_bed.hpp"

namespace rhizo {
namespace {

using namespace testing::sleep_bed;

// The slope: a grain of radius 1 mm resting on top of a frozen grain of 20 mm (a disk on a disk
// in 2D, a sphere on a sphere in 3D), gravity tilted by θ with tan θ = 0.05 from the line of
// centres: half the rolling limit μ_r·R̄/R ≈ 0.095 and a tenth of the friction limit μ = 0.5,
// so friction and the rolling spring hold it.
constexpr double kGrain = 1e-3;      // [m]
constexpr double kSupport = 20e-3;   // [m]
constexpr double kDensity = 2650.0;  // [kg/m³]
constexpr double kTanSlope = 0.05;   // tan θ [-]
constexpr double kG = 9.81;          // [m/s²]
constexpr double kTau = 1e-4;        // √(m/k_n) of the grain [s]
constexpr ParticleId kGrainId = 1;

template <int D>
double grainMass() {  // [kg] (2D: per metre)
    return kDensity * bodyVolume<D>(kGrain);
}
template <int D>
double normalStiffness() {  // [N/m] (2D: per metre)
    return grainMass<D>() / (kTau * kTau);
}

template <int D>
WorldSpec<D> slopeSpec() {
    WorldSpec<D> spec;
    const double cosT = 1.0 / std::sqrt(1.0 + kTanSlope * kTanSlope);
    constexpr int kUp = D - 1;
    spec.settings.timeStep = 0.15 * kTau;
    spec.settings.gravity = kG * (kTanSlope * cosT * Vec<D>::Unit(0) - cosT * Vec<D>::Unit(kUp));
    spec.settings.contactModel = ContactModel::kRollingResistance;
    spec.materials.density = {kDensity};
    ContactParams c;
    c.normalStiffness = normalStiffness<D>();
    c.shearStiffness = normalStiffness<D>() / 2.5;
    c.friction = 0.5;
    c.rollingFriction = 0.1;
    c.normalDampingRatio = 0.2;
    spec.materials.contact = {c};
    ParticleSpec<D> support;
    support.radius = kSupport;
    support.position = Vec<D>::Zero();
    support.motion = Motion::kFrozen;
    ParticleSpec<D> grain;
    grain.radius = kGrain;
    const double overlap = grainMass<D>() * kG * cosT / normalStiffness<D>();  // at rest [m]
    grain.position = (kSupport + kGrain - overlap) * Vec<D>::Unit(kUp);
    spec.particles = {support, grain};
    return spec;
}

/// The history of the slope's one pair (it must be listed), seen from the support (id 0) as
/// the first body, as the kept store holds it.
template <int D>
ContactHistory<D> slopeContact(const World<D>& world) {
    const auto& pl = world.state().pairs;
    EXPECT_EQ(pl.size(), 1u);
    if (pl.size() != 1) return ContactHistory<D>::zero();
    const bool supportFirst = world.state().particles.id[pl.i[0]] == 0;
    return supportFirst ? pl.history[0] : pl.history[0].swapped();
}

double magnitude(double shear) { return std::fabs(shear); }
double magnitude(const Vec3& shear) { return shear.norm(); }

/// m·|g − (g·n̂)n̂| of the slope's grain, n̂ along the line of centres [N] (2D: per metre).
template <int D>
double alongSurface(const World<D>& world) {
    const auto& ps = world.state().particles;
    const Vec<D> d = ps.position[world.indexOf(kGrainId)] - ps.position[world.indexOf(0)];
    const Vec<D> n = d / d.norm();
    const Vec<D>& g = world.state().settings.gravity;
    return grainMass<D>() * (g - g.dot(n) * n).norm();
}

template <int D>
bool sleeping(const World<D>& world, ParticleId id) {
    const auto& s = world.state().sleep;
    return static_cast<std::size_t>(id) < s.asleep.size() && s.asleep[id] != 0 &&
           world.state().particles.motion[world.indexOf(id)] == Motion::kFrozen;
}

/// |a − b| of two 3D tangential springs [N].
double apart(const Vec3& a, const Vec3& b) { return (a - b).norm(); }

/// A step of a grain at rest leaves its contact's history as it is: bit for bit in 2D; in 3D to
/// round-off, as the spring is projected onto the tangent plane again every step.
template <int D>
void expectUnchanged(const ContactHistory<D>& now, const ContactHistory<D>& was, int cycle) {
    if constexpr (D == 2) {
        EXPECT_EQ(now.shearForce, was.shearForce) << "cycle " << cycle;
        EXPECT_EQ(now.rollingMoment, was.rollingMoment) << "cycle " << cycle;
    } else {
        EXPECT_LE(apart(now.shearForce, was.shearForce), 1e-12 * magnitude(was.shearForce))
            << "cycle " << cycle;
        EXPECT_LE((now.rollingMoment - was.rollingMoment).norm(), 1e-12 * was.rollingMoment.norm())
            << "cycle " << cycle;
    }
}

/// The slope run in D dimensions: settled, then five times asleep and woken, then 2000 steps.
template <int D>
void expectHeldOnSlope() {
    auto created = World<D>::create(slopeSpec<D>());
    ASSERT_TRUE(created) << created.status().toString();
    World<D>& world = *created;
    ASSERT_TRUE(world.setLocalDamping(0.7));  // a quasi-static rest, kept on throughout
    ASSERT_TRUE(world.run(20'000));           // 3000 τ: at rest to round-off
    // At rest the tangential spring carries gravity's component along the contact's tangent
    // plane, m·|g_t| ≈ m·g·sin θ (the grain has crept by its elastic slip, ~1e-8 m).
    const double along = alongSurface(world);  // [N]
    const double sinT = kTanSlope / std::sqrt(1.0 + kTanSlope * kTanSlope);
    ASSERT_NEAR(along, grainMass<D>() * kG * sinT, 1e-3 * along);
    ASSERT_NEAR(magnitude(slopeContact(world).shearForce), along, 1e-9 * along);
    const Vec<D> rest = world.state().particles.position[world.indexOf(kGrainId)];
    const SleepSettings set = sleepOn();
    ASSERT_TRUE(world.setSleep(set));
    for (int cycle = 0; cycle < 5; ++cycle) {
        // Asleep within calmChecks + 1 checks; its one contact leaves the list and is kept.
        ContactHistory<D> before = ContactHistory<D>::zero();
        for (int k = 0; k < (set.calmChecks + 1) * set.checkEvery && !sleeping(world, kGrainId);
             ++k) {
            before = slopeContact(world);
            ASSERT_TRUE(world.step());
        }
        ASSERT_TRUE(sleeping(world, kGrainId)) << "cycle " << cycle;
        const ContactHistory<D> slept = slopeContact(world);  // the step it fell asleep
        ASSERT_TRUE(world.step());                            // the build drops the pair
        EXPECT_EQ(world.state().pairs.size(), 0u);
        const auto& kept = world.state().sleep.kept;
        ASSERT_EQ(kept.size(), 1u);
        EXPECT_EQ(kept.history[0].shearForce, slept.shearForce);
        EXPECT_EQ(kept.history[0].rollingMoment, slept.rollingMoment);
        EXPECT_GT(magnitude(slept.shearForce), 0.0);     // it carries gravity's component
        expectUnchanged(slept, before, cycle);           // at rest: the last step changed nothing
        ASSERT_TRUE(world.run(3 * set.checkEvery / 2));  // asleep, through a check
        ASSERT_TRUE(sleeping(world, kGrainId));
        // Woken (at rest, as it slept): the pair is listed again with the history it left
        // with, and the grain at rest keeps it through the step.
        ASSERT_TRUE(world.setMotion(kGrainId, Motion::kFree, Vec<D>::Zero(), zeroSpin<D>()));
        ASSERT_TRUE(world.step());
        EXPECT_EQ(world.state().sleep.kept.size(), 0u);
        expectUnchanged(slopeContact(world), slept, cycle);
    }
    ASSERT_TRUE(world.setSleep(SleepSettings{}));
    ASSERT_TRUE(world.run(2000));
    // Had its springs restarted from zero at each wake, the grain would slip by about
    // F_t/k_s to load the shear spring again and roll by about as much to load the rolling one,
    // each time: ≈ 2·5·m·g·sin θ/k_s = 1.2e-7 m over five cycles (measured with the kept
    // contacts switched off: 1.28e-7 m in 2D, 1.27e-7 m in 3D; with them: 0 and 7e-21 m). Its
    // net force when it fell asleep is at most sleepForceRatio·Σ|F_c|, which bounds what it can
    // move after each wake (1.2e-8 m).
    const double ks = normalStiffness<D>() / 2.5;
    const double bound = 5.0 * set.sleepForceRatio * grainMass<D>() * kG / ks;  // [m]
    const Vec<D> now = world.state().particles.position[world.indexOf(kGrainId)];
    EXPECT_LE((now - rest).norm(), bound)
        << "spring reload slip would be " << 10.0 * along / ks << " m";
    EXPECT_NEAR(magnitude(slopeContact(world).shearForce), alongSurface(world), 1e-9 * along);
}

TEST(KeptContacts, GrainHeldOnASlopeSleepsAndWakesFiveTimesWithoutMoving2D) {
    expectHeldOnSlope<2>();
}

TEST(KeptContacts, GrainHeldOnASlopeSleepsAndWakesFiveTimesWithoutMoving3D) {
    expectHeldOnSlope<3>();
}

/// The key (lower id, higher id) of pair c, and its history seen from the lower id.
std::map<std::pair<ParticleId, ParticleId>, ContactHistory<2>> touchingPairs(
    const World<2>& world) {
    const auto& ps = world.state().particles;
    const auto& pl = world.state().pairs;
    std::map<std::pair<ParticleId, ParticleId>, ContactHistory<2>> out;
    for (std::size_t c = 0; c < pl.size(); ++c) {
        const ParticleId a = ps.id[pl.i[c]], b = ps.id[pl.j[c]];
        const double touch = ps.radius[pl.i[c]] + ps.radius[pl.j[c]];
        if ((ps.position[pl.j[c]] - ps.position[pl.i[c]]).norm() >= touch) continue;
        out[{std::min(a, b), std::max(a, b)}] = a < b ? pl.history[c] : pl.history[c].swapped();
    }
    return out;
}

/// The largest |v| + R·|ω| of any body [m/s].
double fastest(const World<2>& world) {
    const auto& ps = world.state().particles;
    double v = 0.0;
    for (std::size_t p = 0; p < ps.size(); ++p)
        v = std::fmax(v, ps.velocity[p].norm() + ps.radius[p] * std::fabs(ps.spin[p]));
    return v;
}

TEST(KeptContacts, SettledBedWokenAfterSleepingHasTheTangentialSpringsOfTheBedAwake) {
    World<2> slept = loadBed();
    World<2> awake = loadBed();
    ASSERT_TRUE(slept.setSleep(sleepOn()));
    const int steps = 600;  // every grain asleep by step 500
    double speed = 0.0;     // the fastest body of either run [m/s]
    for (int k = 0; k < steps; ++k) {
        ASSERT_TRUE(slept.step());
        ASSERT_TRUE(awake.step());
        speed = std::fmax(speed, std::fmax(fastest(slept), fastest(awake)));
    }
    ASSERT_EQ(freeGrains(slept), 0u);
    EXPECT_GT(slept.state().sleep.kept.size(), slept.state().particles.size());
    const auto& ps = slept.state().particles;
    std::vector<ParticleId> ids(ps.id.begin(), ps.id.end());
    for (ParticleId id : ids) ASSERT_TRUE(slept.setMotion(id, Motion::kFree, Vec2::Zero(), 0.0));
    ASSERT_TRUE(slept.step());
    ASSERT_TRUE(awake.step());
    EXPECT_EQ(slept.state().sleep.kept.size(), 0u);
    // The runs are the same until a grain falls asleep; after it, a spring in either changes
    // only by the relative motion of its grains, |Δx_t| ≤ 2·speed·t, through k_s (or the
    // Coulomb cap μ·k_n·Δδ): at most k_n·2·speed·t apart. The rolling moment likewise, through
    // k_r = k_s·R̄² ≤ k_n·R_max², by the relative rotation ≤ 2·(speed/R_min)·t.
    const auto& contact = slept.state().materials.contact[0];
    const double t = (steps + 1) * slept.state().timeStep;              // [s]
    const double shearTol = contact.normalStiffness * 2.0 * speed * t;  // [N/m]
    const double rollTol =
        contact.normalStiffness * kRadius * kRadius * 2.0 * speed / (0.8 * kRadius) * t;  // [N·m/m]
    const auto a = touchingPairs(slept);
    const auto b = touchingPairs(awake);
    ASSERT_GT(b.size(), ps.size());
    std::size_t compared = 0, loaded = 0;
    for (const auto& [key, hb] : b) {
        const auto it = a.find(key);
        ASSERT_NE(it, a.end()) << "pair " << key.first << "-" << key.second << " not listed";
        EXPECT_NEAR(it->second.shearForce, hb.shearForce, shearTol)
            << key.first << "-" << key.second;
        EXPECT_NEAR(it->second.rollingMoment, hb.rollingMoment, rollTol);
        ++compared;
        loaded += std::fabs(hb.shearForce) > 100.0 * shearTol;  // a zero spring would fail
    }
    EXPECT_EQ(compared, b.size());
    EXPECT_GT(loaded, b.size() / 2) << "shear tolerance " << shearTol << " N/m";
}

TEST(KeptContacts, SameBitsAtOneAndTwoThreadsAndFromACheckpointThroughSleepAndWake) {
    auto run = [](int threads, bool viaCheckpoint) {
        World<2> world = loadBed(threads);
        EXPECT_TRUE(world.setSleep(sleepOn()));
        EXPECT_TRUE(world.run(650));
        EXPECT_GT(world.state().sleep.kept.size(), 0u);
        if (viaCheckpoint) {  // the kept contacts saved and read back
            auto resumed = World<2>::loadCheckpoint(world.saveCheckpoint(), threads);
            EXPECT_TRUE(resumed) << resumed.status().toString();
            world = std::move(*resumed);
        }
        const ParticleId top = world.state().particles.id[topCentre(world)];
        // A push of 2.5 m·g on the top grain wakes it and its neighbours: their kept contacts come
        // back.
        EXPECT_TRUE(world.setMotion(top, Motion::kFree, Vec2::Zero(), 0.0));
        EXPECT_TRUE(world.setExternalForce(top, Vec2(0.2, 0.0)));
        EXPECT_TRUE(world.run(1500));
        EXPECT_GT(world.state().sleep.wokeUp, 1);
        return world.stateHash();
    };
    const std::uint64_t one = run(1, false);
    EXPECT_EQ(run(2, false), one);
    EXPECT_EQ(run(1, true), one);
    EXPECT_EQ(run(2, true), one);
}

/// The kept pairs naming `id`.
std::size_t keptWith(const World<2>& world, ParticleId id) {
    const auto& kept = world.state().sleep.kept;
    std::size_t n = 0;
    for (std::size_t k = 0; k < kept.size(); ++k) n += kept.a[k] == id || kept.b[k] == id;
    return n;
}

TEST(KeptContacts, ContactsOutOfReachWhenABodyWakesAreForgotten) {
    World<2> world = loadBed();
    ASSERT_TRUE(world.setSleep(sleepOn()));
    ASSERT_TRUE(world.run(600));
    ASSERT_EQ(freeGrains(world), 0u);
    const ParticleId s = world.state().particles.id[topCentre(world)];
    const std::size_t before = world.state().sleep.kept.size();
    const std::size_t own = keptWith(world, s);
    ASSERT_GE(own, 2u);
    // Shrunk to half while asleep (a build follows: the pairs stay kept, both bodies frozen),
    // then woken: its contacts are now gaps of ~R/2, beyond the skin, and no longer contacts.
    ASSERT_TRUE(world.setRadius(s, 0.5 * world.state().particles.radius[world.indexOf(s)]));
    ASSERT_TRUE(world.step());
    EXPECT_EQ(keptWith(world, s), own);
    ASSERT_TRUE(world.setMotion(s, Motion::kFree, Vec2::Zero(), 0.0));
    ASSERT_TRUE(world.step());
    EXPECT_EQ(keptWith(world, s), 0u);
    EXPECT_EQ(world.state().sleep.kept.size(), before - own);  // the others' stay
    const auto& pl = world.state().pairs;
    const std::int32_t k = world.indexOf(s);
    for (std::size_t c = 0; c < pl.size(); ++c) {
        if (pl.i[c] == k || pl.j[c] == k) {
            EXPECT_EQ(pl.history[c].shearForce, 0.0);
        }
    }
}

TEST(KeptContacts, VersionSixCheckpointIsReadWithNothingKept) {
    World<2> bed = loadBed();
    ASSERT_TRUE(bed.setSleep(sleepOn()));
    ASSERT_TRUE(bed.run(600));
    const std::size_t n = bed.state().sleep.kept.size();
    ASSERT_GT(n, 0u);
    // The round trip keeps them.
    const std::vector<std::byte> current = bed.saveCheckpoint();
    auto same = World<2>::loadCheckpoint(current);
    ASSERT_TRUE(same) << same.status().toString();
    EXPECT_EQ(same->stateHash(), bed.stateHash());
    ASSERT_EQ(same->state().sleep.kept.size(), n);
    EXPECT_EQ(std::memcmp(same->state().sleep.kept.history.data(),
                          bed.state().sleep.kept.history.data(), n * sizeof(ContactHistory<2>)),
              0);
    // Version 6 is version 7 without the three kept columns at the end of the sleep section
    // (state_fields.hpp; the payload ends with them, then the RNG's four words).
    std::vector<std::byte> payload(current.begin() + 24, current.end() - 8);
    const std::size_t columns =
        3 * sizeof(std::uint64_t) + n * (2 * sizeof(ParticleId) + sizeof(ContactHistory<2>));
    const std::size_t end = payload.size() - 4 * sizeof(std::uint64_t);
    payload.erase(payload.begin() + static_cast<std::ptrdiff_t>(end - columns),
                  payload.begin() + static_cast<std::ptrdiff_t>(end));
    const EnvelopeFormat v6{{'R', 'H', 'Z', 'O', 'C', 'K', 'P', 'T'}, 6, "checkpoint"};
    auto six = World<2>::loadCheckpoint(sealEnvelope(v6, 2, payload));
    ASSERT_TRUE(six) << six.status().toString();
    EXPECT_EQ(six->state().sleep.kept.size(), 0u);
    EXPECT_EQ(six->state().sleep.fellAsleep, bed.state().sleep.fellAsleep);
    EXPECT_EQ(sleeperCount(six->state()), sleeperCount(bed.state()));
    const auto& ps = six->state().particles;
    ASSERT_EQ(ps.size(), bed.state().particles.size());
    EXPECT_EQ(std::memcmp(ps.position.data(), bed.state().particles.position.data(),
                          ps.size() * sizeof(Vec2)),
              0);
    auto again = World<2>::loadCheckpoint(six->saveCheckpoint());
    ASSERT_TRUE(again) << again.status().toString();
    EXPECT_EQ(again->stateHash(), six->stateHash());
    // A kept pair naming an id that does not exist is refused by name.
    std::vector<std::byte> body(current.begin() + 24, current.end() - 8);
    const std::size_t keptA = body.size() - 4 * sizeof(std::uint64_t) - columns +
                              sizeof(std::uint64_t);  // the first id of column a
    const ParticleId missing = 1'000'000;
    std::memcpy(body.data() + keptA, &missing, sizeof missing);
    const EnvelopeFormat v7{{'R', 'H', 'Z', 'O', 'C', 'K', 'P', 'T'}, 7, "checkpoint"};
    auto refused = World<2>::loadCheckpoint(sealEnvelope(v7, 2, body));
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.status().code(), StatusCode::kDataLoss);
    EXPECT_NE(refused.status().message().find("kept contact 0"), std::string::npos)
        << refused.status().toString();
}

}  // namespace
}  // namespace rhizo
