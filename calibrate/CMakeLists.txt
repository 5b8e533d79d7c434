# Orchestrates lab tests, fits and inversions into a calibration.
add_library(rockcal_calibrate INTERFACE)
target_include_directories(rockcal_calibrate INTERFACE include)
target_link_libraries(rockcal_calibrate INTERFACE rockcal_solver rockcal_regress rockcal_db)
