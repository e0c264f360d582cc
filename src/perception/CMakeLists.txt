# vigo_perception: every .cpp in this folder.
file(GLOB VIGO_PERCEPTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vigo_perception ${VIGO_PERCEPTION_SOURCES})
# Only vigo_core and OpenCV's core and imgproc (the u-depth detector): no simulator, no camera.
target_link_libraries(vigo_perception PUBLIC vigo_core PRIVATE opencv_core opencv_imgproc vigo_warnings)
