# Every *_test.cpp under this folder (its folders mirror core/; verification/ holds physics.md
# §8) is part of the core test binary (the core alone: Eigen, TBB, GoogleTest).
file(GLOB_RECURSE RHIZO_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(rhizo_core_tests ${RHIZO_CORE_TEST_SOURCES})
target_include_directories(rhizo_core_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo_core_tests PRIVATE rhizo_core GTest::gtest_main)
target_compile_options(rhizo_core_tests PRIVATE ${RHIZO_WARNINGS})

# `ctest -j2` (.ci/run, README) runs two tests at a time. The tests that run a scene of
# thousands of steps on 2 threads take both cores (PROCESSORS 2): ctest runs them alone instead
# of letting two of them fight over the cores. The rest are single-threaded (label core; `ctest
# -L core` selects both, the label being a regular expression).
set(RHIZO_CORE_HEAVY_TESTS
    Determinism.*
    Checkpoint.ResumedRunMatchesUninterruptedRunBitForBit*
    DormantSoil.FrozenSoilRunsTheSameAtOneAndTwoThreadsAndResumesBitForBit
    DirectShear.SameResultAtOneAndTwoThreadsAndFromACheckpointOfTheBox
    DirectShear.ResumesFromAMidShearCheckpointBitForBit
    Pullout.SameResultAtOneAndTwoThreadsAndFromACheckpoint
    Pullout.ResumesFromAMidPullCheckpointBitForBit
    PulloutLarger.*
    Pullout3D.*
    ReferenceRun.GrowsAndPullsWithTheFarSoilDormantAndSetsThePullUp
    RootCompaction.*
    RootGrowth.SameStateHashAtOneAndTwoThreads
    RootGrowth.ResumesFromAMidGrowthCheckpointBitForBit
    RootGrowthInSoil.*
    SpecimenMethods.*
    SpecimenResume.*
)
list(JOIN RHIZO_CORE_HEAVY_TESTS ":" RHIZO_CORE_HEAVY_FILTER)
gtest_discover_tests(rhizo_core_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${RHIZO_CORE_HEAVY_FILTER}"
    PROPERTIES LABELS core)
gtest_discover_tests(rhizo_core_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${RHIZO_CORE_HEAVY_FILTER}"
    PROPERTIES LABELS core-heavy PROCESSORS 2)
