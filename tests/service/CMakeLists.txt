# Service tests. rhizo_jobs_tests (store, bus, scheduler, executor with fake runners) needs no
# gRPC, protobuf or TBB, so it also builds with -DRHIZO_TSAN=ON (.ci/run runs it there).
add_executable(rhizo_jobs_tests
    jobs/attempts_test.cpp
    jobs/owners_store_test.cpp
    jobs/progress_bus_test.cpp
    jobs/scheduler_test.cpp
    jobs/store_test.cpp
    jobs/trajectory_store_test.cpp
    jobs/warnings_store_test.cpp
)
target_include_directories(rhizo_jobs_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo_jobs_tests PRIVATE rhizo_jobs GTest::gtest_main)
target_compile_options(rhizo_jobs_tests PRIVATE ${RHIZO_WARNINGS})
gtest_discover_tests(rhizo_jobs_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS service-jobs)
if(RHIZO_TSAN)
    return()
endif()

# The plot and export tests read SVG and RSML with libxml2 and validate RSML against the RSML 1.0
# schema (e2e/data/rsml.xsd, a reference standard) with xmllint; the end-to-end ones also run
# chromium and python3-vtk9 (deploy/install-deps.sh).
find_package(LibXml2 REQUIRED)

# The service's pure parts, no server: the converters (every field's range and the error's field
# path), the status mapping and the CLI's printing, plotting and RSML.
add_executable(rhizo_service_unit_tests
    cli/enum_text_test.cpp
    cli/watch_board_test.cpp
    cli/see_views_test.cpp
    convert/growth_convert_test.cpp
    convert/reference_specs_test.cpp
    convert/spec_json_test.cpp
    convert/specimen_convert_test.cpp
    convert/sweep_expand_test.cpp
    convert/trial_convert_test.cpp
    rpc/spec_fields_test.cpp
    rpc/status_map_test.cpp
    ${PROJECT_SOURCE_DIR}/client/cli/watch_board.cpp
    ${PROJECT_SOURCE_DIR}/client/cli/watch_text.cpp
)
target_include_directories(rhizo_service_unit_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo_service_unit_tests PRIVATE rhizo_server_lib rhizo_cli_views
    GTest::gtest_main LibXml2::LibXml2)
target_compile_definitions(rhizo_service_unit_tests PRIVATE
    RHIZO_RSML_XSD="${CMAKE_CURRENT_SOURCE_DIR}/e2e/data/rsml.xsd"
    RHIZO_STUDIES="${PROJECT_SOURCE_DIR}/tests/studies")
target_compile_options(rhizo_service_unit_tests PRIVATE ${RHIZO_WARNINGS})
rhizo_precompile(rhizo_service_unit_tests <gtest/gtest.h> ${RHIZO_PCH_SERVICE})
rhizo_unity(rhizo_service_unit_tests)
gtest_discover_tests(rhizo_service_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS service-unit)

# End-to-end tests: a real rhizod on 127.0.0.1:0 with a temporary database (in process, and as a
# child process for kill -9).
add_executable(rhizo_service_tests
    e2e/access_test.cpp
    e2e/attempts_test.cpp
    e2e/cli_test.cpp
    e2e/cli_spec_test.cpp
    e2e/cli_watch_test.cpp
    e2e/db_lock_test.cpp
    e2e/failure_test.cpp
    e2e/free_surface_test.cpp
    e2e/fidelity_test.cpp
    e2e/idempotency_test.cpp
    e2e/operations_test.cpp
    e2e/owners_test.cpp
    e2e/refusal_ranges_test.cpp
    e2e/restart_test.cpp
    e2e/see_test.cpp
    e2e/shear_source_test.cpp
    e2e/soil_response_test.cpp
    e2e/submission_test.cpp
    e2e/submit_watch_test.cpp
    e2e/three_d_test.cpp
    e2e/validation_test.cpp
    e2e/warnings_test.cpp
)
target_include_directories(rhizo_service_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo_service_tests PRIVATE rhizo_server_lib GTest::gtest_main
    LibXml2::LibXml2)
target_compile_definitions(rhizo_service_tests PRIVATE RHIZOD_PATH="$<TARGET_FILE:rhizod>"
    RHIZO_CLI_PATH="$<TARGET_FILE:rhizo>"
    RHIZO_RSML_XSD="${CMAKE_CURRENT_SOURCE_DIR}/e2e/data/rsml.xsd"
    RHIZO_STUDIES="${PROJECT_SOURCE_DIR}/tests/studies")
target_compile_options(rhizo_service_tests PRIVATE ${RHIZO_WARNINGS})
rhizo_precompile(rhizo_service_tests <gtest/gtest.h> ${RHIZO_PCH_SERVICE} <nlohmann/json.hpp>)
rhizo_unity(rhizo_service_tests)
# The TLS test makes its certificate with the openssl command line (deploy/install-deps.sh).
add_dependencies(rhizo_service_tests rhizod rhizo)
gtest_discover_tests(rhizo_service_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS service-e2e TIMEOUT 120)

if(RHIZO_BUILD_BENCH)
    # A benchmark, not a test: submission latency, throughput, server CPU with 50 watchers.
    add_executable(rhizo-service-bench bench/service_bench.cpp)
    target_include_directories(rhizo-service-bench PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(rhizo-service-bench PRIVATE rhizo_server_lib GTest::gtest)
    target_compile_definitions(rhizo-service-bench PRIVATE RHIZOD_PATH="$<TARGET_FILE:rhizod>")
    target_compile_options(rhizo-service-bench PRIVATE ${RHIZO_WARNINGS})
    add_dependencies(rhizo-service-bench rhizod)
endif()

# The kill -9 loop (README "Failure tests"): over a minute, so a `long` test outside the default
# set. Always built; registered with ctest when -DRHIZO_LONG_TESTS=ON (then `ctest -L long`).
add_executable(rhizo_service_long_tests e2e/kill_loop_test.cpp)
target_include_directories(rhizo_service_long_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo_service_long_tests PRIVATE rhizo_server_lib GTest::gtest_main)
target_compile_definitions(rhizo_service_long_tests PRIVATE RHIZOD_PATH="$<TARGET_FILE:rhizod>")
target_compile_options(rhizo_service_long_tests PRIVATE ${RHIZO_WARNINGS})
add_dependencies(rhizo_service_long_tests rhizod)
option(RHIZO_LONG_TESTS "register the long service tests (kill -9 loop) with ctest" OFF)
if(RHIZO_LONG_TESTS)
    gtest_discover_tests(rhizo_service_long_tests DISCOVERY_TIMEOUT 60
        PROPERTIES LABELS long TIMEOUT 1800)
endif()
