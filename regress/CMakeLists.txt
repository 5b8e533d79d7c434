# Fitting (Ceres) and inversion (NLopt) of micro-macro relations; closed-form rock models.
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
add_library(rockcal_regress
  src/fit.cpp
  src/inversion.cpp
  src/strength_criteria.cpp src/strength_fits.cpp
  src/dynamic_strength.cpp src/dynamic_fit.cpp
  src/damage_model.cpp src/damage_fit.cpp)
target_include_directories(rockcal_regress PUBLIC include)
target_link_libraries(rockcal_regress PUBLIC Ceres::ceres NLopt::nlopt)
