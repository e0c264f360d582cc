# vigo_sensors: every .cpp in this folder.
file(GLOB VIGO_SENSORS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vigo_sensors ${VIGO_SENSORS_SOURCES})
target_link_libraries(vigo_sensors PUBLIC vigo_sim PRIVATE vigo_warnings)
target_link_libraries(vigo_sensors PUBLIC opencv_core opencv_imgcodecs)
