# rhizo-demo needs only the core; the `rhizo` command line (cli/) comes with the service.
add_executable(rhizo-demo demo/demo_main.cpp demo/reference_demo.cpp)
target_include_directories(rhizo-demo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo-demo PRIVATE rhizo_core)
target_compile_options(rhizo-demo PRIVATE ${RHIZO_WARNINGS})

if(RHIZO_BUILD_SERVICE AND NOT RHIZO_TSAN)
    add_executable(rhizo
        cli/main.cpp
        cli/commands_jobs.cpp
        cli/commands_read.cpp
        cli/commands_spec.cpp
        cli/commands_table.cpp
        cli/commands_watch.cpp
        cli/connection.cpp
        cli/errors.cpp
        cli/output.cpp
        cli/spec_examples.cpp
        cli/spec_file.cpp
        cli/spec_override.cpp
        cli/text_table.cpp
        cli/watch_board.cpp
        cli/watch_text.cpp
    )
    target_include_directories(rhizo PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(rhizo PRIVATE rhizo_proto CLI11::CLI11 nlohmann_json::nlohmann_json)
    target_compile_definitions(rhizo PRIVATE RHIZO_MODEL_VERSION="${RHIZO_MODEL_VERSION}"
                                             RHIZO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_options(rhizo PRIVATE ${RHIZO_WARNINGS})
    install(TARGETS rhizo RUNTIME DESTINATION bin)
endif()
