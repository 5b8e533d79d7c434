# Google Benchmark kernels (not run by the tests); `rockcal bench` times whole runs.
add_executable(solver_benchmarks flat_joint_benchmark.cpp)
target_include_directories(solver_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
target_link_libraries(solver_benchmarks PRIVATE rockcal_solver benchmark::benchmark)
