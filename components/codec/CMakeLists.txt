# Picture codecs, plain libraries with no DDS. mavi_jpeg: JPEG through libturbojpeg (Debian's
# libturbojpeg0-dev, found with pkg-config), rgb8 in and out with no colour-conversion pass, the
# encoder's and decoder's handles and buffers kept across frames. turbojpeg.h stays in the .cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)

add_library(mavi_jpeg STATIC src/jpeg_encoder.cpp src/jpeg_decoder.cpp)
target_include_directories(mavi_jpeg PUBLIC include)
target_compile_options(mavi_jpeg PRIVATE ${MAVI_WARNINGS})
target_link_libraries(mavi_jpeg PRIVATE PkgConfig::TURBOJPEG)

mavi_add_test(jpeg_test SOURCES test/jpeg_codec_test.cpp LIBS mavi_jpeg)
