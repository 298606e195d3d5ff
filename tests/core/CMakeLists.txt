# Every *_test.cpp under this folder (its folders mirror core/; verification/ holds physics.md
# §8) is part of the core test binary (the core alone: Eigen, TBB, GoogleTest).
file(GLOB_RECURSE RHIZO_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(rhizo_core_tests ${RHIZO_CORE_TEST_SOURCES})
target_include_directories(rhizo_core_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo_core_tests PRIVATE rhizo_core GTest::gtest_main)
target_compile_options(rhizo_core_tests PRIVATE ${RHIZO_WARNINGS})

# `ctest -j2` (.ci/run, README) runs two tests at a time. The long tests that run their scene on
# 2 threads take both cores (PROCESSORS 2): ctest runs them alone instead of letting two of them
# fight over the cores. The rest — single-threaded, or multi-threaded for a second or two — run
# two at a time (label core; `ctest -L core` selects both, the label being a regular
# expression). The list: every test above ~10 s (a -j2 run on a loaded machine, issue 14) that
# uses more than one thread.
set(RHIZO_CORE_HEAVY_TESTS
    PulloutLarger.*
    Pullout3D.*
    ReferenceRun.*
    RootCompaction.*
    RootGrowthInSoil.*
    RootStiffness.*
    Specimen.SameSeedGivesSameStateAtOneAndTwoThreads
    SpecimenMethods.LayeredDepositionGivesThePorosityItsFrictionGivesAndChecksIt
    SpecimenMethods.ThreeDimensionalPresetReachesItsTarget
)
list(JOIN RHIZO_CORE_HEAVY_TESTS ":" RHIZO_CORE_HEAVY_FILTER)
gtest_discover_tests(rhizo_core_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${RHIZO_CORE_HEAVY_FILTER}"
    PROPERTIES LABELS core)
gtest_discover_tests(rhizo_core_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${RHIZO_CORE_HEAVY_FILTER}"
    PROPERTIES LABELS core-heavy PROCESSORS 2)
