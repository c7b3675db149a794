// The VideoCapture stereo source on a recording: a side-by-side MJPEG file written here with
// OpenCV's own encoder, read back pair by pair and split, looping at its end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/videoio.hpp>

#include "mavi/camera/video_capture_source.hpp"

namespace mavi::camera {
namespace {

TEST(VideoCaptureSource, SplitsSideBySidePairsAndLoops) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("mavi_pairs_" + std::to_string(getpid()) + ".avi"))
          .string();
  {
    cv::VideoWriter writer(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                           30, cv::Size(320, 120));
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 3; ++i) {
      cv::Mat frame(120, 320, CV_8UC3);
      frame(cv::Rect(0, 0, 160, 120)).setTo(cv::Scalar(255, 0, 0));    // left half blue (BGR)
      frame(cv::Rect(160, 0, 160, 120)).setTo(cv::Scalar(0, 0, 255));  // right half red
      writer.write(frame);
    }
  }
  VideoCaptureSource source(path, "", true);
  Frame left, right;
  for (int i = 0; i < 5; ++i) {  // 3 frames in the file: the last two come from the loop
    ASSERT_TRUE(source.grab(left, right)) << "pair " << i;
    ASSERT_EQ(left.width, 160);
    ASSERT_EQ(right.height, 120);
    const std::size_t centre = (60u * 160 + 80) * 3;
    EXPECT_GT(left.rgb[centre + 2], 200);  // blue, as RGB
    EXPECT_LT(left.rgb[centre + 0], 50);
    EXPECT_GT(right.rgb[centre + 0], 200);  // red
    EXPECT_LT(right.rgb[centre + 2], 50);
  }
  VideoCaptureSource once(path, "", false);
  int pairs = 0;
  while (once.grab(left, right)) ++pairs;
  EXPECT_EQ(pairs, 3);
  std::filesystem::remove(path);
  EXPECT_THROW(VideoCaptureSource("/nonexistent/video.avi", "", false), std::runtime_error);
}

}  // namespace
}  // namespace mavi::camera
