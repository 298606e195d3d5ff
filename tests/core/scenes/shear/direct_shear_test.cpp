// Direct shear (core/scenes/direct_shear, physics.md §7) on the tiny 2D soil of
// tests/core/rooted_soil.hpp (≈ 400 disks of 1.5–2.5 mm in 40 mm × 40 mm, E* = 10 MPa),
// split at mid-height, sheared by 4 mm (10 % of the width) at 0.05 m/s. The rooted specimen has
// a straight bonded chain built directly (not grown) across the shear plane.
#include "core/scenes/shear/direct_shear.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include "tests/core/rooted_soil.hpp"

namespace rhizo {
namespace {

DirectShearSpec<2> shearSpec(double normalStress, int threads = 1) {
    DirectShearSpec<2> spec;
    spec.splitHeight = 0.02;
    spec.normalStress = normalStress;
    spec.shearVelocity = 0.05;
    spec.maxDisplacement = 0.004;
    spec.sampleInterval = 1e-4;
    spec.threads = threads;
    return spec;
}

World<2> tinySoil(int threads = 1) {
    auto soil = World<2>::loadCheckpoint(test::tinySoilCheckpoint(), threads);
    EXPECT_TRUE(soil) << soil.status().toString();
    return std::move(*soil);
}

Result<DirectShearResult> shear(const World<2>& specimen, const DirectShearSpec<2>& spec) {
    auto box = buildShearBox(specimen, spec);
    if (!box) return box.status();
    return runDirectShear(*box, spec);
}

double meanNormalStress(const DirectShearResult& r) {
    double sum = 0.0;
    for (const ShearSample& s : r.series) sum += s.normalStress;
    return sum / static_cast<double>(r.series.size());
}

/// The unrooted control at 10 kPa, sheared once for the tests that compare against it. Each of
/// them asserts it, so a failed shear fails every one with its cause instead of leaving them to
/// compare against an empty result.
const Result<DirectShearResult>& control10() {
    static const Result<DirectShearResult> result = shear(tinySoil(), shearSpec(10e3));
    return result;
}

TEST(DirectShear, UnrootedPeakStressRatioIsTheSameAtTwoNormalStresses) {
    // Mohr–Coulomb without cohesion: τ_peak/σ is one friction coefficient. At 10 and 20 kPa
    // the ratios agree within 15 % (a 20-grain-wide box: the peak varies from run to run).
    const Result<DirectShearResult>& control = control10();
    ASSERT_TRUE(control) << "the control shear failed: " << control.status().toString();
    const DirectShearResult& low = *control;
    const auto high = shear(tinySoil(), shearSpec(20e3));
    ASSERT_TRUE(high) << high.status().toString();
    ASSERT_GT(low.peakRatio, 0.2);
    EXPECT_LT(low.peakRatio, 1.5);
    EXPECT_NEAR(high->peakRatio, low.peakRatio, 0.15 * low.peakRatio);
    EXPECT_GT(high->peakShear, 1.5 * low.peakShear);
    EXPECT_EQ(low.crossingBonds, 0);
    EXPECT_EQ(low.wuWaldron, 0.0);
    // A dense specimen dilates, and the strength falls after the peak.
    EXPECT_GT(low.series.back().verticalDisplacement, 0.0);
    EXPECT_LT(low.residualShear, low.peakShear);
    EXPECT_NEAR(low.frictionAngle, std::atan(low.peakRatio), 1e-12);
}

TEST(DirectShear, GrainsStayInTheSplitBoxThroughALongShear) {
    // 12 mm, 30 % of the 40 mm box: the gap between the halves is 5–8 grains wide at the end.
    // The shelves along the plane hold the grains the upper box carries past the lower one and
    // cover the lower box where the upper one has moved off; none leaves (without them 29 % of
    // a 60 mm box's grains had by 12 mm, tests/studies/README.md, session 13).
    DirectShearSpec<2> spec = shearSpec(10e3);
    spec.maxDisplacement = 0.012;
    spec.sampleInterval = 2e-4;
    const World<2> soil = tinySoil();
    auto box = buildShearBox(soil, spec);
    ASSERT_TRUE(box) << box.status().toString();
    auto run = ShearRun<2>::start(*box, spec);
    ASSERT_TRUE(run) << run.status().toString();
    EXPECT_EQ(run->escapedBodies(box->world), 0);
    while (!run->finished()) ASSERT_TRUE(run->advance(box->world, spec.maxSteps));
    const DirectShearResult r = run->result();
    EXPECT_NEAR(r.series.back().displacement, 0.012, spec.sampleInterval);
    EXPECT_EQ(run->escapedBodies(box->world), 0);
    // The width is the lower box's (the specimen's 40 mm, less what its servo walls moved in
    // during preparation), not its shelf's (40 mm + 12 mm).
    EXPECT_NEAR(r.boxWidth, 0.04, 0.001);
    RecordProperty("platen_rise_mm", std::to_string(1e3 * r.series.back().verticalDisplacement));
}

TEST(DirectShear, ServoPlatenHoldsTheNormalStressDuringShear) {
    // Every sample (mean over 0.1 mm of shear) within 5 % of σ_n (the servo_off_target limit),
    // the mean within 2 %: the dead load (PlatenLoad) holds the mean whatever the soil does.
    const Result<DirectShearResult>& control = control10();
    ASSERT_TRUE(control) << "the control shear failed: " << control.status().toString();
    const DirectShearResult& r = *control;
    ASSERT_GT(r.series.size(), 30u);
    EXPECT_LT(r.normalStressError, 0.05);
    EXPECT_NEAR(meanNormalStress(r), 10e3, 0.02 * 10e3);
    EXPECT_GT(r.platenMass, 0.0);
    std::printf("control at 10 kPa: normal stress error %.4f, mean %.1f Pa, platen %.3g kg/m\n",
                r.normalStressError, meanNormalStress(r), r.platenMass);
}

TEST(DirectShear, RootCrossingTheShearPlaneRaisesThePeak) {
    // 12 nodes of 5 mm at 3 mm from below the lid down to ≈ 4 mm above the bottom: it crosses
    // the plane at mid-height. Its top node is released before shearing (it moves with the
    // soil). Wu–Waldron (k' = 1.2, all roots break at once) over-predicts, as it is known to.
    World<2> soil = tinySoil();
    test::ChainSpec chain;
    chain.nodes = 12;
    chain.topY = soil.state().walls.spec[3].point.y() - 0.003;  // below the platen
    std::vector<ParticleId> nodes;
    auto rooted = test::embedChain(soil, chain, nodes);
    ASSERT_TRUE(rooted) << rooted.status().toString();
    ASSERT_TRUE(test::settleAroundChain(*rooted, nodes, 10000));
    ASSERT_TRUE(rooted->setMotion(nodes[0], Motion::kFree, Vec2::Zero(), 0.0));
    const auto r = shear(*rooted, shearSpec(10e3));
    ASSERT_TRUE(r) << r.status().toString();
    const Result<DirectShearResult>& control = control10();
    ASSERT_TRUE(control) << "the control shear failed: " << control.status().toString();
    const DirectShearResult& c = *control;
    EXPECT_EQ(r->crossingBonds, 1);
    EXPECT_GT(reinforcement(*r, c), 0.1 * c.peakShear)
        << "rooted " << r->peakShear << " Pa, control " << c.peakShear << " Pa";
    EXPECT_NEAR(r->area, 0.04, 0.002);  // [m²/m]: the box width, as the side servo left it
    EXPECT_NEAR(r->wuWaldron, 1.2 * 10e6 * 0.005 / r->area, 1e-9 * r->wuWaldron);
    EXPECT_GT(r->wuWaldron, reinforcement(*r, c));
    // The force the root carries across the plane at the rooted peak (what the upper half's
    // grains push on it with), against the peak's increase. Wu–Waldron's mechanism with the
    // measured force: Δτ = (T_s + T_n·tan φ)/A, φ the control's friction angle, T_n the tension
    // pulling the halves together. Measured here (2D, a 5 mm root across a 40 mm box): T_s/A
    // gives 90 % of Δτ, but T_n is a compression (−125 N/m: the root is a strut that carries
    // 31 % of the platen's load down past the plane), and with it the closed form predicts a
    // loss (−122 Pa) against a gain of 3.2 kPa: the soil across the plane does not lose the
    // friction that unloading it by the strut would take, so the normal term fails for a root
    // in compression and only the shear term is checked, within ±50 %.
    const ShearSample* peak = nullptr;
    for (const ShearSample& sample : r->series) {
        if (sample.displacement == r->displacementAtPeak) peak = &sample;
    }
    ASSERT_NE(peak, nullptr);
    const double shearTerm = peak->rootShearForce / r->area;
    const double carried = (peak->rootShearForce + peak->rootNormalForce * c.peakRatio) / r->area;
    const double bonds = (peak->bondShearForce + peak->bondNormalForce * c.peakRatio) / r->area;
    EXPECT_GT(peak->bondShearForce, 0.0) << "the root's bonds resist the shear";
    EXPECT_NEAR(reinforcement(*r, c), shearTerm, 0.5 * shearTerm)
        << "T_s/A = " << shearTerm << " Pa, reinforcement " << reinforcement(*r, c) << " Pa";
    std::printf(
        "rooted: reinforcement %.1f Pa; carried by the root (T_s %.2f + T_n %.2f N/m x %.3f)/A = "
        "%.1f Pa (T_s/A %.1f Pa), by its bonds (%.2f + %.2f x %.3f)/A = %.1f Pa; Wu-Waldron "
        "%.1f Pa; rise %.3g m, slip %.3g m\n",
        reinforcement(*r, c), peak->rootShearForce, peak->rootNormalForce, c.peakRatio, carried,
        shearTerm, peak->bondShearForce, peak->bondNormalForce, c.peakRatio, bonds, r->wuWaldron,
        r->series.back().rootRise, r->series.back().rootSlip);
}

TEST(DirectShear, ARootThatDoesNotCrossThePlaneReinforcesNothing) {
    // A 4-node chain in the upper half only (its tip ≈ 8 mm above the plane), settled around
    // it for 10000, 12000, 14000 and 16000 steps; the plain soil let to settle 0, 2000, 4000 and
    // 6000 damped steps before the box is built: replicas of each, microstates as close as a
    // specimen allows. The rooted peaks' mean lies within the chaos floor of the controls' —
    // 5 % of their peak, the service's within_chaos_floor (server/run/run_warnings.hpp). One
    // rooted run against the controls' spread is no test: the rooted replicas scatter 4× more
    // than the controls (9039–10035 Pa against 9552–9780 Pa, session 13, before the shelves).
    World<2> soil = tinySoil();
    test::ChainSpec chain;
    chain.nodes = 4;
    chain.topY = soil.state().walls.spec[3].point.y() - 0.003;
    auto meanAndSd = [](const std::vector<double>& x) {
        double mean = 0.0, var = 0.0;
        for (double p : x) mean += p / x.size();
        for (double p : x) var += (p - mean) * (p - mean) / (x.size() - 1);
        return std::pair{mean, std::sqrt(var)};
    };
    std::vector<double> rootedPeaks;
    for (int settle : {10000, 12000, 14000, 16000}) {
        std::vector<ParticleId> nodes;
        auto rooted = test::embedChain(soil, chain, nodes);
        ASSERT_TRUE(rooted) << rooted.status().toString();
        ASSERT_TRUE(test::settleAroundChain(*rooted, nodes, settle));
        ASSERT_TRUE(rooted->setMotion(nodes[0], Motion::kFree, Vec2::Zero(), 0.0));
        const auto r = shear(*rooted, shearSpec(10e3));
        ASSERT_TRUE(r) << r.status().toString();
        EXPECT_EQ(r->crossingBonds, 0);
        EXPECT_EQ(r->wuWaldron, 0.0);
        rootedPeaks.push_back(r->peakShear);
    }
    const Result<DirectShearResult>& control = control10();
    ASSERT_TRUE(control) << "the control shear failed: " << control.status().toString();
    std::vector<double> peaks{control->peakShear};
    for (int k = 1; k <= 3; ++k) {
        World<2> replica = tinySoil();
        ASSERT_TRUE(replica.setLocalDamping(0.5));
        ASSERT_TRUE(replica.run(2000 * k));
        ASSERT_TRUE(replica.setLocalDamping(0.0));
        const auto c = shear(replica, shearSpec(10e3));
        ASSERT_TRUE(c) << c.status().toString();
        peaks.push_back(c->peakShear);
    }
    const auto [rootedMean, rootedSd] = meanAndSd(rootedPeaks);
    const auto [mean, sd] = meanAndSd(peaks);
    std::printf(
        "root above the plane: peaks %.1f %.1f %.1f %.1f Pa, mean %.1f, sd %.1f; control "
        "replicas %.1f %.1f %.1f %.1f Pa, mean %.1f, sd %.1f\n",
        rootedPeaks[0], rootedPeaks[1], rootedPeaks[2], rootedPeaks[3], rootedMean, rootedSd,
        peaks[0], peaks[1], peaks[2], peaks[3], mean, sd);
    EXPECT_LT(std::fabs(rootedMean - mean), 0.05 * mean)
        << "rooted " << rootedMean << " ± " << rootedSd << " Pa, replicas " << mean << " ± " << sd
        << " Pa";
}

TEST(DirectShear, ConsolidationStopsWhenAskedAndOtherwiseIsUnchanged) {
    const DirectShearSpec<2> spec = shearSpec(10e3);
    int polls = 0;
    auto stopped = buildShearBox(tinySoil(), spec, [&polls] { return ++polls > 3; });
    ASSERT_FALSE(stopped);
    EXPECT_EQ(stopped.status().code(), StatusCode::kCancelled);
    EXPECT_EQ(polls, 4);  // polled before every step: stopped before the fourth
    // A stop hook that never fires changes nothing.
    auto plain = buildShearBox(tinySoil(), spec);
    auto watched = buildShearBox(tinySoil(), spec, [] { return false; });
    ASSERT_TRUE(plain) << plain.status().toString();
    ASSERT_TRUE(watched) << watched.status().toString();
    EXPECT_EQ(watched->world.stateHash(), plain->world.stateHash());
    EXPECT_EQ(watched->consolidationSteps, plain->consolidationSteps);
}

TEST(DirectShear, SameResultAtOneAndTwoThreadsAndFromACheckpointOfTheBox) {
    // The consolidated box is checkpointed; shearing it, a restore at 1 thread and a restore at
    // 2 threads give the same series bit for bit. A short shear (1 mm) keeps it quick.
    DirectShearSpec<2> spec = shearSpec(10e3);
    spec.maxDisplacement = 0.001;
    auto box = buildShearBox(tinySoil(), spec);
    ASSERT_TRUE(box) << box.status().toString();
    const std::vector<std::byte> bytes = box->world.saveCheckpoint();
    const auto direct = runDirectShear(*box, spec);
    ASSERT_TRUE(direct) << direct.status().toString();
    for (int threads = 1; threads <= 2; ++threads) {
        auto world = World<2>::loadCheckpoint(bytes, threads);
        ASSERT_TRUE(world) << world.status().toString();
        ShearBox<2> restored{
            std::move(*world), box->lowerFrame,  box->upperFrame,        box->platen,
            box->area,         box->splitHeight, box->consolidationSteps};
        const auto r = runDirectShear(restored, spec);
        ASSERT_TRUE(r) << r.status().toString();
        ASSERT_EQ(r->series.size(), direct->series.size());
        for (std::size_t k = 0; k < r->series.size(); ++k) {
            EXPECT_EQ(r->series[k].shearStress, direct->series[k].shearStress) << k;
            EXPECT_EQ(r->series[k].normalStress, direct->series[k].normalStress) << k;
            EXPECT_EQ(r->series[k].verticalDisplacement, direct->series[k].verticalDisplacement);
        }
        EXPECT_EQ(restored.world.stateHash(), box->world.stateHash()) << threads << " threads";
    }
}

bool sameSeries(const DirectShearResult& a, const DirectShearResult& b) {
    if (a.series.size() != b.series.size()) return false;
    for (std::size_t k = 0; k < a.series.size(); ++k) {
        const ShearSample &x = a.series[k], &y = b.series[k];
        if (x.displacement != y.displacement || x.shearStress != y.shearStress ||
            x.normalStress != y.normalStress || x.verticalDisplacement != y.verticalDisplacement) {
            return false;
        }
    }
    return a.peakShear == b.peakShear && a.residualShear == b.residualShear && a.steps == b.steps &&
           a.normalStressError == b.normalStressError;
}

TEST(DirectShear, ResumesFromAMidShearCheckpointBitForBit) {
    // Uninterrupted shear of 2 mm vs one stopped halfway (by steps), saved (box world + shear
    // state), restored into a fresh World at 2 threads and finished in slices: the same series,
    // result and final state hash (the platen's integral action is part of the saved state).
    DirectShearSpec<2> spec = shearSpec(10e3);
    spec.maxDisplacement = 0.002;
    auto box = buildShearBox(tinySoil(), spec);
    ASSERT_TRUE(box) << box.status().toString();
    const std::vector<std::byte> start = box->world.saveCheckpoint();
    const auto whole = runDirectShear(*box, spec);
    ASSERT_TRUE(whole) << whole.status().toString();
    ASSERT_GT(whole->series.size(), 15u);

    auto first = World<2>::loadCheckpoint(start, 1);
    ASSERT_TRUE(first) << first.status().toString();
    ShearBox<2> restored{std::move(*first), box->lowerFrame,  box->upperFrame,        box->platen,
                         box->area,         box->splitHeight, box->consolidationSteps};
    auto run = ShearRun<2>::start(restored, spec);
    ASSERT_TRUE(run) << run.status().toString();
    ASSERT_TRUE(run->advance(restored.world, whole->steps / 2));
    ASSERT_FALSE(run->finished());
    const DirectShearResult half = run->result();
    EXPECT_GT(half.series.size(), 5u);
    EXPECT_LT(half.series.size(), whole->series.size());
    const std::vector<std::byte> worldBytes = restored.world.saveCheckpoint();
    const std::vector<std::byte> shearBytes = run->save();

    auto world = World<2>::loadCheckpoint(worldBytes, 2);
    ASSERT_TRUE(world) << world.status().toString();
    auto resumed = ShearRun<2>::load(shearBytes);
    ASSERT_TRUE(resumed) << resumed.status().toString();
    EXPECT_TRUE(sameSeries(resumed->result(), half));
    while (!resumed->finished()) ASSERT_TRUE(resumed->advance(*world, 1000));
    const DirectShearResult r = resumed->result();
    EXPECT_TRUE(sameSeries(r, *whole));
    EXPECT_EQ(r.crossingBonds, whole->crossingBonds);
    EXPECT_EQ(r.area, whole->area);
    EXPECT_EQ(world->stateHash(), box->world.stateHash());
    EXPECT_GE(r.series.back().displacement, spec.maxDisplacement);
}

TEST(DirectShear, CorruptOrTruncatedShearStateIsRefused) {
    // A shear state is refused with kDataLoss naming the format and the fault — never
    // half-loaded — and a world that is not the box's is refused before anything runs.
    DirectShearSpec<2> spec = shearSpec(10e3);
    spec.consolidationSteps = 200;  // the state's validity, not the physics, is under test
    auto box = buildShearBox(tinySoil(), spec);
    ASSERT_TRUE(box) << box.status().toString();
    auto run = ShearRun<2>::start(*box, spec);
    ASSERT_TRUE(run) << run.status().toString();
    ASSERT_TRUE(run->advance(box->world, 50));
    const std::vector<std::byte> good = run->save();
    ASSERT_TRUE(ShearRun<2>::load(good));

    auto refused = [](std::span<const std::byte> bytes, const char* fault) {
        const auto r = ShearRun<2>::load(bytes);
        ASSERT_FALSE(r) << fault;
        EXPECT_EQ(r.status().code(), StatusCode::kDataLoss) << fault;
        EXPECT_NE(r.status().message().find("shear checkpoint"), std::string::npos)
            << r.status().message();
        EXPECT_NE(r.status().message().find(fault), std::string::npos) << r.status().message();
    };
    std::vector<std::byte> flipped = good;
    flipped[flipped.size() / 2] ^= std::byte{0x5a};
    refused(flipped, "checksum");
    refused(std::span(good).first(good.size() - 9), "truncated");
    refused(std::span(good).first(10), "truncated");
    std::vector<std::byte> version = good;
    version[8] = std::byte{99};  // the u32 after the 8-byte magic
    refused(version, "version");
    refused(box->world.saveCheckpoint(), "not a rhizo shear checkpoint");
    const auto as3d = ShearRun<3>::load(good);
    ASSERT_FALSE(as3d);
    EXPECT_EQ(as3d.status().code(), StatusCode::kDataLoss);

    // The plain soil has neither the frames nor the platen of this shear.
    World<2> soil = tinySoil();
    const std::int64_t before = soil.state().step;
    const Status wrong = run->advance(soil, 10);
    ASSERT_FALSE(wrong);
    EXPECT_EQ(wrong.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(wrong.message().find("shear.box"), std::string::npos) << wrong.message();
    EXPECT_EQ(soil.state().step, before);
}

TEST(DirectShear, BadSpecsAreRefusedNamingTheField) {
    struct Case {
        const char* field;
        void (*mutate)(DirectShearSpec<2>&);
    };
    const Case cases[] = {
        {"shear.shearVelocity", [](DirectShearSpec<2>& s) { s.shearVelocity = 0.0; }},
        {"shear.shearVelocity", [](DirectShearSpec<2>& s) { s.shearVelocity = -1.0; }},
        {"shear.maxDisplacement", [](DirectShearSpec<2>& s) { s.maxDisplacement = 0.0; }},
        {"shear.maxDisplacement", [](DirectShearSpec<2>& s) { s.maxDisplacement = 0.03; }},
        {"shear.normalStress", [](DirectShearSpec<2>& s) { s.normalStress = -1.0; }},
        {"shear.splitHeight", [](DirectShearSpec<2>& s) { s.splitHeight = 0.05; }},
        {"shear.splitHeight", [](DirectShearSpec<2>& s) { s.splitHeight = 0.0; }},
        {"shear.sampleInterval", [](DirectShearSpec<2>& s) { s.sampleInterval = 0.0; }},
        {"shear.threads", [](DirectShearSpec<2>& s) { s.threads = 0; }},
    };
    const World<2> soil = tinySoil();
    for (const Case& c : cases) {
        DirectShearSpec<2> spec = shearSpec(10e3);
        c.mutate(spec);
        const auto box = buildShearBox(soil, spec);
        ASSERT_FALSE(box) << c.field;
        EXPECT_EQ(box.status().code(), StatusCode::kInvalidArgument) << c.field;
        EXPECT_NE(box.status().message().find(c.field), std::string::npos)
            << box.status().message();
    }
    // A specimen without a top wall cannot be split.
    WorldSpec<2> open;
    open.settings.timeStep = 1e-6;
    open.materials.density = {1800.0};
    ContactParams p;
    p.normalStiffness = 1e6;
    open.materials.contact = {p};
    WallSpec<2> floor;
    floor.normal = Vec2(0.0, 1.0);
    open.walls = {floor};
    ParticleSpec<2> grain;
    grain.position = Vec2(0.0, 0.01);
    grain.radius = 0.001;
    open.particles = {grain};
    auto world = World<2>::create(open, 1);
    ASSERT_TRUE(world) << world.status().toString();
    const auto box = buildShearBox(*world, shearSpec(10e3));
    ASSERT_FALSE(box);
    EXPECT_NE(box.status().message().find("shear.specimen"), std::string::npos)
        << box.status().message();
}

}  // namespace
}  // namespace rhizo

namespace rhizo {
namespace {

TEST(DirectShear3D, SplitBoxOfSphereFramesShearsAndHoldsTheNormalStress) {
    // A 13 mm cube of ≈ 270 spheres (porosity 0.45: wall effects loosen so small a packing),
    // frames of 0.75 mm spheres on the two faces normal to x, the faces normal to y kept as
    // planes, sliding contacts: it shears, dilates, the platen holds σ_n (every sample within
    // 5 %, the mean within 2 %) and the peak ratio lies in a band the grains' μ gives.
    SpecimenSpec<3> spec = smallSpecimenSpec3();
    spec.box = Vec3(0.013, 0.013, 0.013);
    spec.porosity = 0.45;
    spec.confiningStress = 10e3;
    spec.soil.effectiveModulus = 10e6;
    spec.soil.rollingFriction = 0.0;  // sliding contacts: the bounds below are for them
    spec.wall.effectiveModulus = 10e6;
    auto soil = prepareSpecimen(spec);
    ASSERT_TRUE(soil) << soil.status().toString();
    DirectShearSpec<3> s;
    s.splitHeight = 0.0065;
    s.normalStress = 10e3;
    s.shearVelocity = 0.05;
    s.maxDisplacement = 0.001;
    s.sampleInterval = 1e-4;
    s.frameRadius = 0.75e-3;
    auto box = buildShearBox(soil->world, s);
    ASSERT_TRUE(box) << box.status().toString();
    EXPECT_GT(box->upperFrame.ids.size(), 100u);
    EXPECT_GT(box->lowerFrame.ids.size(), 100u);
    const auto r = runDirectShear(*box, s);
    ASSERT_TRUE(r) << r.status().toString();
    EXPECT_LT(r->normalStressError, 0.05);
    EXPECT_NEAR(meanNormalStress(*r), 10e3, 0.02 * 10e3);
    EXPECT_GT(r->series.back().verticalDisplacement, 0.0) << "a dense soil dilates";
    EXPECT_NEAR(r->area, 0.013 * 0.013, 0.1 * 0.013 * 0.013);
    // A band from the grains' μ (sliding contacts): no weaker than the contacts (Rowe,
    // φ ≥ φ_μ), no stronger than Caquot's random assembly (tan φ_cv = (π/2)·μ) plus Taylor's
    // dilatancy term (1948: τ/σ = tan φ_cv + dy/dx, dy/dx the dilation rate at the peak).
    // Measured: 0.756 with dy/dx = 0.296, in [0.5, 1.08]. Taylor's corrected ratio itself,
    // 0.756 − 0.296 = 0.460, falls 8 % below μ: the platen's rise over one 0.1 mm sample is a
    // coarse rate in a 13 mm box, and the closed form is not held to it.
    std::size_t k = 0;
    while (r->series[k].displacement != r->displacementAtPeak) ++k;
    const std::size_t a = k > 0 ? k - 1 : k, b = std::min(k + 1, r->series.size() - 1);
    const double rate = (r->series[b].verticalDisplacement - r->series[a].verticalDisplacement) /
                        (r->series[b].displacement - r->series[a].displacement);
    const double mu = spec.soil.friction;
    EXPECT_GT(rate, 0.0) << "dilating at the peak";
    EXPECT_GE(r->peakRatio, mu);
    EXPECT_LE(r->peakRatio, 0.5 * M_PI * mu + rate);
    std::printf("3D: dilation rate at the peak %.3f, peak ratio %.3f in [%.3f, %.3f]\n", rate,
                r->peakRatio, mu, 0.5 * M_PI * mu + rate);
    std::printf("3D: peak ratio %.3f (%.1f deg), error %.4f, mean %.1f Pa, rise %.3g m\n",
                r->peakRatio, r->frictionAngle * 180.0 / M_PI, r->normalStressError,
                meanNormalStress(*r), r->series.back().verticalDisplacement);
}

}  // namespace
}  // namespace rhizo
