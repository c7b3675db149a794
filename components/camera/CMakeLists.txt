# Stereo cameras. Library: the StereoSource interface and its OpenCV VideoCapture implementation
# (OpenCV only in the .cpp). Publishing (images + camera_info, JPEG through mavi_jpeg) is shared by
# the simulator and mavi::StereoCamera (component/, link whole).
add_library(mavi_camera_source STATIC src/video_capture_source.cpp)
target_include_directories(mavi_camera_source PUBLIC include)
target_compile_options(mavi_camera_source PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_camera_source PRIVATE mavi_opencv)

add_library(mavi_stereo_publisher STATIC component/stereo_publisher.cpp)
target_include_directories(mavi_stereo_publisher PUBLIC component)
target_compile_options(mavi_stereo_publisher PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_stereo_publisher PUBLIC mavi_camera_source mavi_runtime mavi_msgs mavi_jpeg)

add_library(mavi_camera STATIC component/stereo_camera_component.cpp)
target_compile_options(mavi_camera PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_camera PUBLIC mavi_stereo_publisher PRIVATE mavi_ptru_core)

mavi_add_test(camera_test SOURCES test/video_capture_source_test.cpp LIBS mavi_camera_source mavi_opencv)

# The component on a recording: its endpoints against its describe(), and a pair published.
mavi_add_test(stereo_camera_component_test SOURCES test/stereo_camera_component_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,mavi_camera>" mavi_opencv)
