# rhizo_jobs: the job graph, executor, progress bus and SQLite store. No gRPC, no protobuf, no
# TBB (it uses only the core's headers), so its tests also run under ThreadSanitizer.
add_library(rhizo_jobs STATIC
    jobs/executor.cpp
    jobs/job_record.cpp
    jobs/progress_bus.cpp
    jobs/scheduler.cpp
    store/artefact_files.cpp
    store/db_lock.cpp
    store/job_results.cpp
    store/job_store.cpp
    store/migrations.cpp
    store/sqlite.cpp
)
target_include_directories(rhizo_jobs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo_jobs PUBLIC SQLite::SQLite3 Threads::Threads nlohmann_json::nlohmann_json)
target_compile_features(rhizo_jobs PUBLIC cxx_std_20)
target_compile_options(rhizo_jobs PRIVATE ${RHIZO_WARNINGS})
if(RHIZO_TSAN)
    return()
endif()

# rhizo_server_lib: proto ⇄ core conversion, the submitter (the job graph's entry, which reads
# rhizo.v1 requests: hence here and not in rhizo_jobs), the core's job runners and the gRPC
# service.
add_library(rhizo_server_lib STATIC
    convert/boundary_convert.cpp
    convert/fidelity_convert.cpp
    convert/growth_convert.cpp
    convert/pullout_convert.cpp
    convert/shear_convert.cpp
    convert/spec_json.cpp
    convert/specimen_convert.cpp
    convert/sweep_expand.cpp
    convert/trial_convert.cpp
    jobs/submitter.cpp
    rhizo_server.cpp
    rpc/grain_state.cpp
    rpc/proto_convert.cpp
    rpc/simulations_service.cpp
    rpc/spec_fields.cpp
    rpc/state_reactor.cpp
    rpc/status_map.cpp
    rpc/users.cpp
    rpc/watch_reactor.cpp
    run/growth_runner.cpp
    run/job_inputs.cpp
    run/pullout_runner.cpp
    run/root_polylines.cpp
    run/shear_runner.cpp
    run/slice_loop.cpp
    run/soil_response_output.cpp
    run/specimen_runner.cpp
    run/sweep_runner.cpp
)
target_link_libraries(rhizo_server_lib PUBLIC rhizo_jobs rhizo_core rhizo_proto gRPC::grpc++_reflection)
target_compile_definitions(rhizo_server_lib PRIVATE RHIZO_MODEL_VERSION="${RHIZO_MODEL_VERSION}")
target_compile_options(rhizo_server_lib PRIVATE ${RHIZO_WARNINGS})
rhizo_precompile(rhizo_server_lib ${RHIZO_PCH_SERVICE})
rhizo_unity(rhizo_server_lib)

add_executable(rhizod main.cpp)
target_link_libraries(rhizod PRIVATE rhizo_server_lib CLI11::CLI11)
target_compile_definitions(rhizod PRIVATE RHIZO_MODEL_VERSION="${RHIZO_MODEL_VERSION}")
target_compile_options(rhizod PRIVATE ${RHIZO_WARNINGS})
install(TARGETS rhizod RUNTIME DESTINATION bin)
