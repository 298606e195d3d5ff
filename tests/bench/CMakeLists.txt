# rhizo-bench-scene: the peer benchmark's scenes (/work/shared/peers) run in rhizo. See README.md.
add_executable(rhizo-bench-scene bench_scene.cpp lammps_data.cpp)
target_include_directories(rhizo-bench-scene PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo-bench-scene PRIVATE rhizo_core)
target_compile_options(rhizo-bench-scene PRIVATE ${RHIZO_WARNINGS})
