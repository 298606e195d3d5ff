# rhizo_jobs: the job graph, executor, progress bus and SQLite store. No gRPC, no protobuf, no
# TBB (it uses only the core's headers), so its tests also run under ThreadSanitizer.
add_library(rhizo_jobs STATIC
    jobs/executor.cpp
    jobs/job_record.cpp
    jobs/progress_bus.cpp
    jobs/scheduler.cpp
    store/artefact_files.cpp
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
