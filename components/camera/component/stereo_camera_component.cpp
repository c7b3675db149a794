// mavi::StereoCamera — the head's stereo pair from real cameras or a recording, through OpenCV's
// VideoCapture (video_capture_source.hpp), published as stereo_publisher.hpp describes. In the
// simulator, mavi::Simulator renders and publishes the same topics instead.
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include "mavi/camera/video_capture_source.hpp"
#include "mavi/ptru/head_mapping.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/registry.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "stereo_publisher.hpp"

namespace mavi::camera {
namespace {

// Its images are the StereoPublisher's ports (stereo_publisher.hpp); this is its own.
const auto kJointStates =
    subscribes<sensor_msgs::msg::JointState>("joint_states", Qos::sensor_data(), "100 Hz",
                                             "ptru_pan, ptru_tilt, ptru_roll")
        .when("when capture_orientation is on");

}  // namespace

class StereoCameraComponent : public Component {
 public:
  static ComponentDescription describe() {
    ComponentDescription d;
    d.summary =
        "stereo pair from two cameras, or one side-by-side camera or video file, via OpenCV "
        "VideoCapture";
    d.parameters
        .declare("left", "0",
                 {.description = "device index or video file; alone: side-by-side pairs"})
        .declare(
            "right", "",
            {.description = "device index or video file of the right camera (empty: side by side)"})
        .declare("loop", true, {.description = "start a video file again at its end"})
        .declare("rate_hz", 30.0,
                 {.unit = "Hz", .description = "frames per second to grab", .min = 1, .max = 120})
        .declare("horizontal_fov", 1.2,
                 {.unit = "rad",
                  .description = "of each camera, for camera_info",
                  .min = 0.1,
                  .max = 3.5})
        .declare("fisheye", false, {.description = "equidistant lenses (else pinhole)"})
        .declare(
            "baseline", 0.06,
            {.unit = "m", .description = "distance between the cameras", .min = 0.01, .max = 1})
        .declare("prefix", "stereo", {.description = "topic prefix"})
        .declare("frame", "stereo", {.description = "frame prefix (<frame>_left_optical)"})
        .declare("jpeg_quality", 80,
                 {.description =
                      "JPEG <prefix>/*/image_raw/compressed for links off the robot (0: none)",
                  .min = 0,
                  .max = 100})
        .declare("capture_orientation", true,
                 {.description =
                      "stamp each pair with the head's orientation from the PTRU's joint_states"});
    d.topics = StereoPublisher::describe("rate_hz");
    d.topics.push_back(kJointStates.describe());
    return d;
  }

  explicit StereoCameraComponent(ComponentContext& context) : Component(context) {
    const double fov = params().get<double>("horizontal_fov");
    intrinsics_.fisheye = params().get<bool>("fisheye");
    intrinsics_.baseline_m = params().get<double>("baseline");
    fov_ = fov;
    if (params().get<std::string>("prefix").empty()) {
      throw std::invalid_argument("prefix: the topic prefix must not be empty");
    }
    publisher_ = std::make_unique<StereoPublisher>(context, params().get<std::string>("prefix"),
                                                   params().get<std::string>("frame"), intrinsics_);
    publisher_->set_jpeg_quality(params().get<int>("jpeg_quality"));
    if (params().get<bool>("capture_orientation")) {
      joints_ = context.create_subscription(
          kJointStates, [this](std::shared_ptr<const sensor_msgs::msg::JointState> m) {
            static const char* const kJoints[3] = {"ptru_pan", "ptru_tilt", "ptru_roll"};
            std::array<std::optional<double>, 3> a;
            for (std::size_t i = 0; i < m->name().size() && i < m->position().size(); ++i) {
              for (std::size_t k = 0; k < 3; ++k) {
                if (m->name()[i] == kJoints[k]) a[k] = m->position()[i];
              }
            }
            if (!a[0] || !a[1] || !a[2]) return;  // the DCM leaves out joints without fresh data
            head_ = {*a[0], *a[1], *a[2]};
            head_read_ = this->context().now();
          });
    }
    context.create_timer(from_seconds(1.0 / params().get<double>("rate_hz")), [this] { grab(); });
    open();
  }

 private:
  // A camera that is not there (unplugged, not yet enumerated) is retried every second; the rest
  // of the robot starts without it.
  bool open() {
    try {
      source_ = std::make_unique<VideoCaptureSource>(params().get<std::string>("left"),
                                                     params().get<std::string>("right"),
                                                     params().get<bool>("loop"));
    } catch (const std::exception& e) {
      if (!reported_) log().error(std::string(e.what()) + "; retrying every second");
      reported_ = true;
      context().diagnostics().set_status(Diagnostics::Level::kError, e.what());
      next_open_ = context().now() + std::chrono::seconds(1);
      return false;
    }
    log().info("stereo from " + source_->describe());
    reported_ = false;
    return true;
  }

  void grab() {
    if (!source_ && (context().now() < next_open_ || !open())) return;
    Frame left, right;
    if (!source_->grab(left, right)) {
      log().error("no frame from " + source_->describe() + "; reopening");
      context().diagnostics().set_status(Diagnostics::Level::kError,
                                         "no frame from " + source_->describe());
      source_.reset();
      next_open_ = context().now() + std::chrono::seconds(1);
      return;
    }
    context().diagnostics().set_status(Diagnostics::Level::kOk, "streaming");
    reported_ = false;
    if (left.width != width_) {
      // The focal length follows from the frame width and the field of view.
      width_ = left.width;
      intrinsics_.focal_px =
          intrinsics_.fisheye ? (width_ / 2.0) / (fov_ / 2) : (width_ / 2.0) / std::tan(fov_ / 2);
      publisher_->set_intrinsics(intrinsics_);
    }
    // Only a reading of all three joints within the last 50 ms says where the head is.
    if (!head_read_ || context().now() - *head_read_ > std::chrono::milliseconds(50)) {
      publisher_->publish(std::move(left), std::move(right), context().now());
      return;
    }
    // The head's orientation in base_link, as the PTRU stacks its joints.
    const Eigen::Quaterniond q = ptru::orientation_of({head_[0], head_[1], head_[2]});
    publisher_->publish(std::move(left), std::move(right), context().now(),
                        {q.w(), q.x(), q.y(), q.z()});
  }

  std::unique_ptr<VideoCaptureSource> source_;
  Time next_open_{};
  StereoIntrinsics intrinsics_;
  double fov_ = 1.2;
  int width_ = 0;
  bool reported_ = false;
  std::unique_ptr<StereoPublisher> publisher_;
  std::shared_ptr<Subscription<sensor_msgs::msg::JointState>> joints_;
  std::array<double, 3> head_{};
  std::optional<Time> head_read_;
};

static const RegisterComponent<StereoCameraComponent> kRegistration{"mavi::StereoCamera"};

}  // namespace mavi::camera
