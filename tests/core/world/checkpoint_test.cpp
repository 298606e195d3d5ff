/// Checkpoints (DESIGN §4): a world restored from a checkpoint continues bit for bit as the
/// uninterrupted run; a damaged, truncated, foreign-version or foreign-dimension buffer is refused
/// with kDataLoss and a message saying which; the file API writes atomically and names the path.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/base/hasher.hpp"
#include "core/world/checkpoint_file.hpp"
#include "tests/core/dense_box.hpp"

namespace rhizo::testing {
namespace {

constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8;  // magic, version, dimension, payload size

/// The dense box with its top wall under servo control and a chain weak enough to break.
template <int D>
DenseBoxOptions<D> checkpointBox() {
    DenseBoxOptions<D> o;
    if constexpr (D == 2) {
        o.perAxis = {32, 24};
    } else {
        o.perAxis = {10, 10, 8};
    }
    o.servoTop = true;
    o.bondStrength = 5e3;
    return o;
}

template <int D>
World<D> makeWorld(int threads = 1) {
    auto world = World<D>::create(denseBox<D>(checkpointBox<D>()), threads);
    EXPECT_TRUE(world) << world.status().toString();
    return std::move(world).value();
}

void runOk(auto& world, std::int64_t steps) {
    const Status ran = world.run(steps);
    ASSERT_TRUE(ran) << ran.toString();
}

template <int D>
void expectResumedRunMatchesUninterruptedRun() {
    constexpr std::int64_t kAfter = 1500;
    World<D> world = makeWorld<D>(2);
    const std::size_t top = 2 * (D - 1) + 1;
    const Vec<D> topAtStart = world.state().walls.spec[top].point;
    for (std::int64_t saveAt : {std::int64_t{0}, std::int64_t{1234}}) {
        SCOPED_TRACE("saved at step " + std::to_string(saveAt));
        runOk(world, saveAt - world.state().step);
        const std::vector<std::byte> bytes = world.saveCheckpoint();
        const std::uint64_t hashAtSave = world.stateHash();
        World<D> uninterrupted = std::move(world);
        runOk(uninterrupted, kAfter);
        const std::uint64_t hashAfter = uninterrupted.stateHash();
        for (int threads : {1, 2}) {
            auto resumed = World<D>::loadCheckpoint(bytes, threads);
            ASSERT_TRUE(resumed) << resumed.status().toString();
            EXPECT_EQ(resumed->stateHash(), hashAtSave);
            runOk(*resumed, kAfter);
            EXPECT_EQ(resumed->stateHash(), hashAfter) << "threads = " << threads;
            EXPECT_EQ(resumed->state().step, saveAt + kAfter);
        }
        // Continue from the restored state of the last save point.
        auto next = World<D>::loadCheckpoint(bytes, 2);
        ASSERT_TRUE(next) << next.status().toString();
        world = std::move(next).value();
        // The run carried what a checkpoint must restore: moving servo wall, broken and intact
        // bonds, rolling history, several neighbour builds.
        const WorldState<D>& s = uninterrupted.state();
        EXPECT_NE(s.walls.spec[top].point, topAtStart);
        EXPECT_GT(s.rebuilds, 5);
        EXPECT_GT(s.bonds.breaks.size(), 0u);
        EXPECT_GT(s.bonds.intactCount(), 0u);
        bool rolling = false;
        for (const auto& h : s.pairs.history) rolling |= spinNorm2(h.rollingMoment) > 0.0;
        EXPECT_TRUE(rolling);
    }
}

TEST(Checkpoint, ResumedRunMatchesUninterruptedRunBitForBit2D) {
    expectResumedRunMatchesUninterruptedRun<2>();
}

TEST(Checkpoint, ResumedRunMatchesUninterruptedRunBitForBit3D) {
    expectResumedRunMatchesUninterruptedRun<3>();
}

/// A 2D checkpoint of the box after 300 steps, made once.
const std::vector<std::byte>& savedCheckpoint2D() {
    static const std::vector<std::byte> bytes = [] {
        World<2> world = makeWorld<2>();
        EXPECT_TRUE(world.run(300));
        return world.saveCheckpoint();
    }();
    return bytes;
}

void expectDataLoss(std::span<const std::byte> bytes, const std::string& fragment) {
    auto loaded = World<2>::loadCheckpoint(bytes);
    ASSERT_FALSE(loaded) << "a damaged checkpoint loaded";
    EXPECT_EQ(loaded.status().code(), StatusCode::kDataLoss) << loaded.status().toString();
    EXPECT_NE(loaded.status().message().find(fragment), std::string::npos)
        << loaded.status().toString();
}

TEST(Checkpoint, FlippedByteAnywhereIsRefusedAsDataLoss) {
    const std::vector<std::byte>& good = savedCheckpoint2D();
    ASSERT_TRUE(World<2>::loadCheckpoint(good));
    // Every header byte, then bytes spread over the payload and the checksum.
    std::vector<std::size_t> where;
    for (std::size_t k = 0; k < kHeaderBytes; ++k) where.push_back(k);
    for (std::size_t k = kHeaderBytes; k < good.size(); k += good.size() / 97) where.push_back(k);
    for (std::size_t k = good.size() - 8; k < good.size(); ++k) where.push_back(k);
    for (std::size_t k : where) {
        SCOPED_TRACE("byte " + std::to_string(k));
        std::vector<std::byte> bad = good;
        bad[k] ^= std::byte{0x10};
        const std::string fragment = k < 8    ? "not a rhizo checkpoint"
                                     : k < 12 ? "format version"
                                     : k < 16 ? "expected 2D"
                                     : k < 24 ? "header says"
                                              : "checksum mismatch";
        expectDataLoss(bad, fragment);
    }
}

TEST(Checkpoint, TruncatedBufferIsRefusedAsDataLoss) {
    const std::vector<std::byte>& good = savedCheckpoint2D();
    for (std::size_t size : {std::size_t{0}, std::size_t{5}, kHeaderBytes, kHeaderBytes + 7,
                             good.size() / 2, good.size() - 1}) {
        SCOPED_TRACE("size " + std::to_string(size));
        expectDataLoss(std::span(good).first(size), "truncated");
    }
}

TEST(Checkpoint, OtherFormatVersionIsRefusedAsDataLoss) {
    std::vector<std::byte> bytes = savedCheckpoint2D();
    std::uint32_t version = 0;
    std::memcpy(&version, bytes.data() + 8, sizeof version);
    ++version;  // a version this build does not read
    std::memcpy(bytes.data() + 8, &version, sizeof version);
    expectDataLoss(bytes, "checkpoint format version " + std::to_string(version) + " is not supported");
}

TEST(Checkpoint, OtherDimensionIsRefusedAsDataLoss) {
    auto as3D = World<3>::loadCheckpoint(savedCheckpoint2D());
    ASSERT_FALSE(as3D);
    EXPECT_EQ(as3D.status().code(), StatusCode::kDataLoss);
    EXPECT_NE(as3D.status().message().find("checkpoint is 2D, expected 3D"), std::string::npos)
        << as3D.status().toString();
    World<3> world3 = makeWorld<3>();
    auto as2D = World<2>::loadCheckpoint(world3.saveCheckpoint());
    ASSERT_FALSE(as2D);
    EXPECT_EQ(as2D.status().code(), StatusCode::kDataLoss);
    EXPECT_NE(as2D.status().message().find("checkpoint is 3D, expected 2D"), std::string::npos)
        << as2D.status().toString();
}

/// Rewrites the checksum after damaging the payload, as a foreign or buggy writer would.
std::vector<std::byte> withValidChecksum(std::vector<std::byte> bytes) {
    const std::size_t payload = bytes.size() - kHeaderBytes - 8;
    const std::uint64_t size = payload;
    std::memcpy(bytes.data() + 16, &size, sizeof size);
    Hasher h;
    h.bytes(bytes.data() + kHeaderBytes, payload);
    const std::uint64_t digest = h.digest();
    std::memcpy(bytes.data() + kHeaderBytes + payload, &digest, sizeof digest);
    return bytes;
}

TEST(Checkpoint, DamagedPayloadWithValidChecksumNeverCrashes) {
    const std::vector<std::byte>& good = savedCheckpoint2D();
    // A payload cut short of its last field, with header and checksum made to match.
    std::vector<std::byte> cut(good.begin(), good.end() - 16);
    cut.resize(cut.size() + 8);
    expectDataLoss(withValidChecksum(cut), "payload does not match the format");
    // Bytes set to 0xff across the payload: each is refused, or loads into a world that then
    // steps (possibly into an error) without crashing.
    int refused = 0;
    for (std::size_t k = kHeaderBytes; k + 8 < good.size(); k += good.size() / 211) {
        SCOPED_TRACE("byte " + std::to_string(k));
        std::vector<std::byte> bad = good;
        bad[k] = std::byte{0xff};
        auto loaded = World<2>::loadCheckpoint(withValidChecksum(std::move(bad)));
        if (!loaded) {
            EXPECT_EQ(loaded.status().code(), StatusCode::kDataLoss) << loaded.status().toString();
            ++refused;
            continue;
        }
        (void)loaded->run(3);  // any status: only the absence of a crash or hang is checked
    }
    EXPECT_GT(refused, 0);
}

std::string tempPath(const std::string& name) {
    return (std::filesystem::temp_directory_path() /
            ("rhizo_ckpt_test_" + std::to_string(::getpid()) + "_" + name))
        .string();
}

TEST(CheckpointFile, WrittenFileReadsBackAndContinuesBitForBit) {
    World<3> world = makeWorld<3>();
    runOk(world, 200);
    const std::string path = tempPath("resume.ckpt");
    ASSERT_TRUE(writeCheckpointFile(world, path));
    // Overwriting an existing file goes through the same temp-and-rename path.
    runOk(world, 100);
    const Status written = writeCheckpointFile(world, path);
    ASSERT_TRUE(written) << written.toString();
    auto restored = readCheckpointFile<3>(path, 2);
    ASSERT_TRUE(restored) << restored.status().toString();
    EXPECT_EQ(restored->stateHash(), world.stateHash());
    runOk(world, 300);
    runOk(*restored, 300);
    EXPECT_EQ(restored->stateHash(), world.stateHash());
    // No temporary file is left beside the checkpoint.
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    const std::string stem = std::filesystem::path(path).filename().string();
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        EXPECT_FALSE(name.starts_with(stem + ".tmp")) << name;
    }
    std::filesystem::remove(path);
}

TEST(CheckpointFile, MissingFileIsNotFoundNamingThePath) {
    const std::string path = tempPath("does_not_exist.ckpt");
    auto read = readCheckpointFile<2>(path);
    ASSERT_FALSE(read);
    EXPECT_EQ(read.status().code(), StatusCode::kNotFound);
    EXPECT_NE(read.status().message().find(path), std::string::npos) << read.status().toString();
}

TEST(CheckpointFile, UnwritableDirectoryIsAnErrorNamingThePath) {
    World<2> world = makeWorld<2>();
    const std::string path = tempPath("no_such_dir") + "/x.ckpt";
    const Status written = writeCheckpointFile(world, path);
    ASSERT_FALSE(written);
    EXPECT_EQ(written.code(), StatusCode::kNotFound);
    EXPECT_NE(written.message().find(path), std::string::npos) << written.toString();
}

TEST(CheckpointFile, CorruptFileIsDataLossNamingThePath) {
    const std::string path = tempPath("corrupt.ckpt");
    std::vector<std::byte> bytes = savedCheckpoint2D();
    bytes[bytes.size() / 2] ^= std::byte{1};
    {
        std::ofstream out(path, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bytes.data()),
                  static_cast<std::streamsize>(bytes.size()));
    }
    auto read = readCheckpointFile<2>(path);
    ASSERT_FALSE(read);
    EXPECT_EQ(read.status().code(), StatusCode::kDataLoss);
    EXPECT_NE(read.status().message().find("checkpoint file " + path + ": checkpoint checksum"),
              std::string::npos)
        << read.status().toString();
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace rhizo::testing
