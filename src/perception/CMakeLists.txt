# vigo_perception: every .cpp in this folder.
file(GLOB VIGO_PERCEPTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vigo_perception ${VIGO_PERCEPTION_SOURCES})
target_link_libraries(vigo_perception PUBLIC vigo_sensors PRIVATE vigo_warnings)
target_link_libraries(vigo_perception PUBLIC opencv_core opencv_imgproc)
