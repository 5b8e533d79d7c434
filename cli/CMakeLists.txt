# The rockcal executable: the only module that knows CLI11 and the TOML scene format.
find_package(nlohmann_json REQUIRED)
add_library(rockcal_cli_lib STATIC input_file.cpp scene_file.cpp regress_files.cpp rock_file.cpp plot.cpp run_command.cpp parity_cases.cpp parity_command.cpp envelope_command.cpp
            bench_command.cpp model_commands.cpp fit_commands.cpp calibrate_command.cpp sweep_command.cpp regress_command.cpp study_command.cpp)
target_include_directories(rockcal_cli_lib PUBLIC .)
target_link_libraries(rockcal_cli_lib PUBLIC rockcal_calibrate rockcal_solver rockcal_regress rockcal_db CLI11::CLI11
                      PkgConfig::TOMLPP spdlog::spdlog nlohmann_json::nlohmann_json)
target_include_directories(rockcal_cli_lib PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_executable(rockcal main.cpp)
target_link_libraries(rockcal PRIVATE rockcal_cli_lib)
set_target_properties(rockcal PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
