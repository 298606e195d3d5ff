# rhizo-bench-scene: the peer benchmark's scenes (/work/shared/peers) run in rhizo. See README.md.
add_executable(rhizo-bench-scene bench_scene.cpp lammps_data.cpp)
target_include_directories(rhizo-bench-scene PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo-bench-scene PRIVATE rhizo_core)
target_compile_options(rhizo-bench-scene PRIVATE ${RHIZO_WARNINGS})

# rhizo-prepare-specimen: prepares the small or the reference soil specimen (core/scenes/specimen)
# and prints porosity, coordination, steps, wall time and particle-steps/s.
add_executable(rhizo-prepare-specimen prepare_specimen.cpp)
target_include_directories(rhizo-prepare-specimen PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo-prepare-specimen PRIVATE rhizo_core)
target_compile_options(rhizo-prepare-specimen PRIVATE ${RHIZO_WARNINGS})

# rhizo-grow-in-specimen: grows a root in the small or the reference specimen and prints the
# wall time, particle-steps/s, tortuosity and the soil response bands.
add_executable(rhizo-grow-in-specimen grow_in_specimen.cpp)
target_include_directories(rhizo-grow-in-specimen PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo-grow-in-specimen PRIVATE rhizo_core)
target_compile_options(rhizo-grow-in-specimen PRIVATE ${RHIZO_WARNINGS})

# rhizo-pullout-reference: the reference pullout scene of issue 4 on a smaller box (specimen,
# growth, pull); prints pullout strength, failure mode, estimates and wall time. Not run in CI.
add_executable(rhizo-pullout-reference pullout_reference.cpp)
target_include_directories(rhizo-pullout-reference PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo-pullout-reference PRIVATE rhizo_core)
target_compile_options(rhizo-pullout-reference PRIVATE ${RHIZO_WARNINGS})

# rhizo-pullout-domain: the reference pullout scene in the study's whole box with the far soil
# dormant, and the domain-size check of that reduction (one growth, pulls at several margins).
add_executable(rhizo-pullout-domain pullout_domain.cpp)
target_include_directories(rhizo-pullout-domain PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo-pullout-domain PRIVATE rhizo_core)
target_compile_options(rhizo-pullout-domain PRIVATE ${RHIZO_WARNINGS})

# rhizo-speed-accuracy: the speed–accuracy chart of a pullout spec (issue 17 §1): a converged
# reference with replicas (the chaos floor), each fidelity knob one at a time and the presets;
# writes a CSV and an SVG. Reads the service's spec files, so it needs the service's converters.
if(RHIZO_BUILD_SERVICE AND NOT RHIZO_TSAN)
    add_executable(rhizo-speed-accuracy speed_accuracy.cpp speed_accuracy_chart.cpp)
    target_include_directories(rhizo-speed-accuracy PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(rhizo-speed-accuracy PRIVATE rhizo_server_lib)
    target_compile_options(rhizo-speed-accuracy PRIVATE ${RHIZO_WARNINGS})
endif()

# rhizo-stability-map: the stability map of issue 17 §2 (Δt/Δt_bound against contact damping,
# k_t/k_n, rolling friction and bond stiffness on a small bed with a bonded chain, 2D and 3D);
# prints the tables and writes tests/bench/figures/stability_{2d,3d}.svg. Not run in CI. The SVG
# writer is the CLI's (core-free, compiled in directly).
add_executable(rhizo-stability-map stability_map.cpp ${PROJECT_SOURCE_DIR}/client/cli/svg_writer.cpp)
target_include_directories(rhizo-stability-map PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo-stability-map PRIVATE rhizo_core)
target_compile_options(rhizo-stability-map PRIVATE ${RHIZO_WARNINGS})

# rhizo-bench-dormant: 60k disks, ~1.5k awake and the rest frozen, a prescribed disk ploughing
# the awake patch; prints active particle-steps/s and the state hash. Not run in CI.
add_executable(rhizo-bench-dormant bench_dormant.cpp)
target_include_directories(rhizo-bench-dormant PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo-bench-dormant PRIVATE rhizo_core)
target_compile_options(rhizo-bench-dormant PRIVATE ${RHIZO_WARNINGS})
