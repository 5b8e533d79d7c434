# The SQLite run store.
add_library(rockcal_db INTERFACE)
target_include_directories(rockcal_db INTERFACE include)
