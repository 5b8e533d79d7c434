find_package(GTest REQUIRED)
include(GoogleTest)

# ctest -j2 runs two tests at once on a 2-core machine, and a test with a 2-thread world then
# shares the cores with another: OpenMP's default spin-waiting at the step's barriers makes each
# thread wait out the other's time slice (Bench.Compare with Determinism.ThreadCount: 121 s
# together, 1.5 s and 0.7 s alone). Passive waiting sleeps instead (3.4 s together). Only for the
# tests: a lone run spins, which is faster.
set(ROCKCAL_TEST_ENVIRONMENT "OMP_WAIT_POLICY=passive")

# Solver tests see the solver's private headers: they check the contact laws and integrator
# directly, the way LAMMPS' force-style tests do.
add_executable(solver_tests
  two_disk_test.cpp
  flat_joint_test.cpp
  hexagonal_packing_test.cpp
  specimen_test.cpp
  stability_test.cpp
  determinism_test.cpp
  damaged_joints_test.cpp
  brazilian_test.cpp
  biaxial_test.cpp
  smooth_joint_test.cpp
  direct_shear_test.cpp
  team_split_test.cpp)
target_include_directories(solver_tests PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
target_link_libraries(solver_tests PRIVATE rockcal_solver GTest::gtest_main)
gtest_discover_tests(solver_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT "${ROCKCAL_TEST_ENVIRONMENT}")

add_executable(cli_tests scene_file_test.cpp regress_files_test.cpp study_label_test.cpp
                         crack_rose_test.cpp specimen_picture_test.cpp)
target_link_libraries(cli_tests PRIVATE rockcal_cli_lib GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE ROCKCAL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${ROCKCAL_TEST_ENVIRONMENT}")

add_executable(regress_tests rock_models_test.cpp fit_test.cpp inversion_test.cpp)
target_link_libraries(regress_tests PRIVATE rockcal_regress GTest::gtest_main)
gtest_discover_tests(regress_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${ROCKCAL_TEST_ENVIRONMENT}")

add_executable(db_tests run_store_test.cpp)
target_link_libraries(db_tests PRIVATE rockcal_db GTest::gtest_main)
gtest_discover_tests(db_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${ROCKCAL_TEST_ENVIRONMENT}")

# Bad input through the real executable: exit 3, a message naming the input, nothing changed.
add_executable(refusal_tests refusal_test.cpp)
target_link_libraries(refusal_tests PRIVATE rockcal_db GTest::gtest_main)
add_dependencies(refusal_tests rockcal)
target_compile_definitions(refusal_tests PRIVATE ROCKCAL_EXE="$<TARGET_FILE:rockcal>"
                           ROCKCAL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(refusal_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${ROCKCAL_TEST_ENVIRONMENT}")

add_executable(calibrate_tests calibration_test.cpp friction_test.cpp cost_study_test.cpp specimen_cache_test.cpp
                               lab_tests_test.cpp studies_test.cpp)
find_package(nlohmann_json REQUIRED)
target_link_libraries(calibrate_tests PRIVATE rockcal_calibrate nlohmann_json::nlohmann_json
                                              GTest::gtest_main)
gtest_discover_tests(calibrate_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT "${ROCKCAL_TEST_ENVIRONMENT}")

# Studies under mpirun with several ranks on this machine (needs Open MPI: scripts/setup.sh).
if(ROCKCAL_HAVE_MPI)
  add_executable(mpi_tests mpi_test.cpp)
  target_link_libraries(mpi_tests PRIVATE rockcal_db nlohmann_json::nlohmann_json GTest::gtest_main)
  add_dependencies(mpi_tests rockcal)
  target_compile_definitions(mpi_tests PRIVATE ROCKCAL_EXE="$<TARGET_FILE:rockcal>"
                             MPIEXEC="${MPIEXEC_EXECUTABLE}")
  gtest_discover_tests(mpi_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "${ROCKCAL_TEST_ENVIRONMENT}")
endif()
