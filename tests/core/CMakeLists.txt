# Every *_test.cpp under this folder (its folders mirror core/; verification/ holds physics.md
# §8) is part of the core test binary (the core alone: Eigen, TBB, GoogleTest).
file(GLOB_RECURSE RHIZO_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(rhizo_core_tests ${RHIZO_CORE_TEST_SOURCES})
target_include_directories(rhizo_core_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo_core_tests PRIVATE rhizo_core GTest::gtest_main)
target_compile_options(rhizo_core_tests PRIVATE ${RHIZO_WARNINGS})
gtest_discover_tests(rhizo_core_tests DISCOVERY_TIMEOUT 60)
