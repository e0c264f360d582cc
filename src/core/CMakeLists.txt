add_library(vigo_core
  config.cpp
  order_statistics.cpp
  rng.cpp
  types.cpp
)
target_include_directories(vigo_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vigo_core PUBLIC Eigen3::Eigen yaml-cpp PRIVATE vigo_warnings)
