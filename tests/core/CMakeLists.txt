add_executable(rhizo_core_tests
    smoke_test.cpp
)
target_link_libraries(rhizo_core_tests PRIVATE rhizo_core GTest::gtest_main)
target_compile_options(rhizo_core_tests PRIVATE ${RHIZO_WARNINGS})
gtest_discover_tests(rhizo_core_tests DISCOVERY_TIMEOUT 60)
