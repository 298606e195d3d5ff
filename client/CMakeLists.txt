# The `rhizo` command line comes with the service (issue: CLI). The demo below needs only the core.
add_executable(rhizo-demo demo/demo_main.cpp)
target_link_libraries(rhizo-demo PRIVATE rhizo_core)
target_compile_options(rhizo-demo PRIVATE ${RHIZO_WARNINGS})
