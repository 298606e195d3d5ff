# rhizo-demo needs only the core; the `rhizo` command line (cli/) comes with the service.
add_executable(rhizo-demo demo/demo_main.cpp demo/reference_demo.cpp)
target_include_directories(rhizo-demo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo-demo PRIVATE rhizo_core)
target_compile_options(rhizo-demo PRIVATE ${RHIZO_WARNINGS})

if(RHIZO_BUILD_SERVICE AND NOT RHIZO_TSAN)
    # What `rhizo plot` draws and `rhizo export` writes, pure functions of rhizo.v1 messages (the
    # unit tests link it too).
    add_library(rhizo_cli_views STATIC
        cli/export_rsml.cpp
        cli/export_vtk.cpp
        cli/plot_chart.cpp
        cli/plot_scene.cpp
        cli/plot_sweep.cpp
        cli/svg_writer.cpp
    )
    target_include_directories(rhizo_cli_views PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(rhizo_cli_views PUBLIC rhizo_proto)
    target_compile_options(rhizo_cli_views PRIVATE ${RHIZO_WARNINGS})
    add_executable(rhizo
        cli/main.cpp
        cli/commands_jobs.cpp
        cli/commands_export.cpp
        cli/commands_plot.cpp
        cli/commands_read.cpp
        cli/commands_spec.cpp
        cli/commands_table.cpp
        cli/commands_watch.cpp
        cli/connection.cpp
        cli/errors.cpp
        cli/output.cpp
        cli/spec_comments.cpp
        cli/spec_examples.cpp
        cli/spec_file.cpp
        cli/spec_override.cpp
        cli/text_table.cpp
        cli/watch_board.cpp
        cli/watch_text.cpp
        cli/state_reader.cpp
    )
    target_include_directories(rhizo PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(rhizo PRIVATE rhizo_cli_views rhizo_proto CLI11::CLI11 nlohmann_json::nlohmann_json)
    rhizo_precompile(rhizo ${RHIZO_PCH_SERVICE} <CLI/CLI.hpp> <nlohmann/json.hpp>)
    target_compile_definitions(rhizo PRIVATE RHIZO_MODEL_VERSION="${RHIZO_MODEL_VERSION}"
                                             RHIZO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_options(rhizo PRIVATE ${RHIZO_WARNINGS})
    install(TARGETS rhizo RUNTIME DESTINATION bin)
endif()
