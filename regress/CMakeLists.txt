# Fitting (Ceres) and inversion (NLopt) of micro-macro relations; closed-form rock models.
add_library(rockcal_regress INTERFACE)
target_include_directories(rockcal_regress INTERFACE include)
