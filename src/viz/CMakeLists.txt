# vigo_viz: pictures of episodes (the top-down map, the video, the chase camera).
file(GLOB VIGO_VIZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vigo_viz ${VIGO_VIZ_SOURCES})
target_link_libraries(vigo_viz PUBLIC vigo_runner vigo_sim opencv_core opencv_videoio
                      PRIVATE opencv_imgproc opencv_imgcodecs vigo_warnings)
