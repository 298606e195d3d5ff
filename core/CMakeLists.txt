# rhizo_core: the pure DEM library (C++20, Eigen, oneTBB). No gRPC, protobuf, SQLite, printing
# or exiting: the server, the CLI, the tests and the benchmarks are its clients.
add_library(rhizo_core
    base/envelope.cpp
    base/format.cpp
    base/status.cpp
    bonds/bond_pass.cpp
    contact/contact_pass.cpp
    contact/contact_simd.cpp
    contact/contact_simd_avx2.cpp
    contact/contact_simd_avx512.cpp
    contact/contact_validation.cpp
    integrate/integrator.cpp
    integrate/time_step.cpp
    integrate/watchdog.cpp
    neighbor/frozen_grid.cpp
    neighbor/kept_contacts.cpp
    neighbor/neighbor_grid.cpp
    neighbor/neighbor_list.cpp
    observe/energy.cpp
    observe/growth_response.cpp
    observe/soil_metrics.cpp
    particles/particle_store.cpp
    walls/servo.cpp
    walls/wall_motion.cpp
    scenes/specimen/specimen.cpp
    scenes/specimen/specimen_checkpoint.cpp
    scenes/specimen/specimen_generation.cpp
    scenes/specimen/preparation.cpp
    scenes/specimen/specimen_run.cpp
    scenes/growth/direction_rule.cpp
    scenes/growth/root_growth.cpp
    scenes/growth/root_tip.cpp
    scenes/growth/root_spec.cpp
    scenes/growth/root_growth_checkpoint.cpp
    scenes/growth/root_seed.cpp
    scenes/growth/soil_response.cpp
    world/checkpoint.cpp
    world/checkpoint_file.cpp
    world/sleep.cpp
    world/world.cpp
    world/world_controls.cpp
    world/world_materials.cpp
    world/world_validation.cpp
    observe/body_forces.cpp
    scenes/specimen/dormant_soil.cpp
    scenes/pullout/pullout.cpp
    scenes/pullout/pullout_analysis.cpp
    scenes/pullout/pullout_checkpoint.cpp
    scenes/pullout/pullout_spec.cpp
    scenes/shear/direct_shear.cpp
    scenes/shear/direct_shear_box.cpp
    scenes/shear/direct_shear_checkpoint.cpp
    scenes/shear/direct_shear_roots.cpp
    scenes/reference/reference_run.cpp
    scenes/reference/reference_scene.cpp
    scenes/stage_boundary.cpp
    scenes/replica.cpp
    scenes/fidelity/stage_fidelity.cpp
)
target_include_directories(rhizo_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rhizo_core PUBLIC Eigen3::Eigen TBB::tbb)
target_compile_features(rhizo_core PUBLIC cxx_std_20)
target_compile_options(rhizo_core PRIVATE ${RHIZO_WARNINGS})
# The SIMD contact kernels (contact/contact_simd.hpp): only these two files are compiled for
# AVX2 / AVX-512, and only called when the CPU has them; no FMA contraction (as everywhere).
set_source_files_properties(contact/contact_simd_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
set_source_files_properties(contact/contact_simd_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-ffp-contract=off")
