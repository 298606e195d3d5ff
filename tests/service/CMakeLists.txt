# Service tests. rhizo_jobs_tests (store, bus, scheduler, executor with fake runners) needs no
# gRPC, protobuf or TBB, so it also builds with -DRHIZO_TSAN=ON (.ci/run runs it there).
add_executable(rhizo_jobs_tests
    jobs/progress_bus_test.cpp
    jobs/scheduler_test.cpp
    jobs/store_test.cpp
)
target_include_directories(rhizo_jobs_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo_jobs_tests PRIVATE rhizo_jobs GTest::gtest_main)
target_compile_options(rhizo_jobs_tests PRIVATE ${RHIZO_WARNINGS})
gtest_discover_tests(rhizo_jobs_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "service;jobs")
if(RHIZO_TSAN)
    return()
endif()
