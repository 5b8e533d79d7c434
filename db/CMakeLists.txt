# The SQLite run store.
find_package(SQLite3 REQUIRED)
add_library(rockcal_db src/run_store.cpp)
target_include_directories(rockcal_db PUBLIC include)
target_link_libraries(rockcal_db PUBLIC SQLite::SQLite3)
