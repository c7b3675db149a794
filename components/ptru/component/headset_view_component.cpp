// mavi::HeadsetView — the client's side of the head: what the HMD shows (library:
// reprojection.hpp, head_prediction.hpp).
//
// Subscribes the stereo pair (stereo/{left,right}/image_raw, or their JPEG .../compressed with
// `compressed: true`, decoded by libturbojpeg straight to rgb8 into storage kept across frames:
// mavi/codec/jpeg_decoder.hpp), stereo/left/camera_info (the lens), stereo/capture_orientation (the
// head's orientation at each capture) and hmd/orientation (the user's head, as the HMD measures
// it). Publishes at rate_hz headset/{left,right}/image_raw: each eye's pinhole view of `view_fov`,
// re-projected from the newest picture's capture orientation to where the head will be when the
// view is shown (display_latency_s ahead of the newest HMD sample), so the world stays put while
// the picture is still on its way; and headset/downlink_latency (std_msgs/Float64, 1 Hz): capture
// to display, which the robot's mavi::Ptru adds to its prediction's horizon, unless
// publish_downlink_latency is off (mavi::OperatorStation publishes the one measured to the paint
// then: one publisher per topic). Before each pair of views, headset/view_capture
// (mavi_msgs/ViewCapture): the views' stamp and the capture stamp of the pictures they are made
// from, which a view's own stamp (its display time) does not say.
// headset/snapshot (std_msgs/String, a path) writes the left eye's view as a PNG.
//
// An eye is re-projected only while its view has a subscriber (in this process or through DDS),
// the left one also for a pending snapshot: the views are the HMD's, and with none attached (the
// all-in-one `make run`) re-projecting two pictures 30 times a second for nobody was nearly all
// of the client's CPU. A viewer that subscribes gets views from the next cycle on. The downlink
// latency goes on regardless: the robot's head prediction needs it whether or not anyone looks.
// Diagnostics value `watched_eyes` (0, 1, 2) says how many eyes are being shown.
//
// The views' frames, headset_left and headset_right, go on tf with each view (same stamp): each is
// its camera's optical frame (the frame its picture names, stereo_left_optical...) as it would be
// with the head at the display orientation, base_link -> camera through the robot description
// (urdf_file) at the PTRU angles of that orientation. That is what a rotation-only re-projection
// shows: the picture turned by view_rotation(capture, display) about the camera, parallax ignored.
// Why from base_link and not from the camera's frame: the camera's frame on tf is where the head
// is now, not where it was at capture, and a view re-shown for the same capture with a new
// orientation must not give one stamp two transforms.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <span>
#include <stdexcept>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "mavi/codec/jpeg_decoder.hpp"
#include "mavi/geometry/time_conversions.hpp"
#include "mavi/ptru/head_mapping.hpp"
#include "mavi/ptru/head_prediction.hpp"
#include "mavi/ptru/reprojection.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi_msgs/msg/ViewCapture.hpp"
#include "sensor_msgs/msg/CameraInfo.hpp"
#include "sensor_msgs/msg/CompressedImage.hpp"
#include "sensor_msgs/msg/Image.hpp"
#include "std_msgs/msg/Float64.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::ptru {
namespace {

// Its topics, declared once: they create the endpoints and describe() lists them. The stereo pair
// comes either raw or as JPEG, as `compressed` says: one pair of ports each.
const auto kLeftImage =
    subscribes<sensor_msgs::msg::Image>("stereo/left/image_raw", Qos::sensor_data(), "30 Hz",
                                        "the left picture, rgb8")
        .when("when compressed is off");
const auto kRightImage =
    subscribes<sensor_msgs::msg::Image>("stereo/right/image_raw", Qos::sensor_data(), "30 Hz",
                                        "the right picture, rgb8")
        .when("when compressed is off");
const auto kLeftJpeg =
    subscribes<sensor_msgs::msg::CompressedImage>(
        "stereo/left/image_raw/compressed", Qos::sensor_data(), "30 Hz", "the left picture, JPEG")
        .when("when compressed is on");
const auto kRightJpeg =
    subscribes<sensor_msgs::msg::CompressedImage>(
        "stereo/right/image_raw/compressed", Qos::sensor_data(), "30 Hz", "the right picture, JPEG")
        .when("when compressed is on");
const auto kCameraInfo = subscribes<sensor_msgs::msg::CameraInfo>(
    "stereo/left/camera_info", Qos::sensor_data(), "30 Hz", "the lens");
const auto kCaptureOrientation = subscribes<geometry_msgs::msg::QuaternionStamped>(
    "stereo/capture_orientation", Qos::sensor_data(), "30 Hz", "the head at capture");
const auto kHmd = subscribes<geometry_msgs::msg::QuaternionStamped>(
    "hmd/orientation", Qos::sensor_data(), "60-90 Hz", "the user's head");
const auto kSnapshot =
    subscribes<std_msgs::msg::String>("headset/snapshot", Qos::reliable(5), "on command",
                                      "a path: the left eye's next view is written there as a PNG");
const auto kLeftView = publishes<sensor_msgs::msg::Image>(
    "headset/left/image_raw", Qos::sensor_data(),
    "rate_hz while pictures come and it is subscribed", "the left eye's view");
const auto kRightView = publishes<sensor_msgs::msg::Image>(
    "headset/right/image_raw", Qos::sensor_data(),
    "rate_hz while pictures come and it is subscribed", "the right eye's view");
const auto kDownlink =
    publishes<std_msgs::msg::Float64>("headset/downlink_latency", Qos::reliable(5),
                                      "1 Hz while pictures come", "capture to display, s")
        .when("when publish_downlink_latency is on");
const auto kViewCapture = publishes<mavi_msgs::msg::ViewCapture>(
    "headset/view_capture", Qos::reliable(10), "before each pair of views shown",
    "the views' stamp and their pictures' capture stamp");
const auto kTf =
    publishes<tf2_msgs::msg::TFMessage>("tf", Qos::reliable(100), "with each view shown",
                                        "base_link -> headset_{left,right}, the views' frames");

// The newest picture of one side. Its storage is kept: a steady stream of one size fills the same
// `rgb` (and `frame`) every time, with no allocation.
struct Picture {
  double stamp = -1;
  builtin_interfaces::msg::Time capture;  // the same stamp, as it came (for headset/view_capture)
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  std::string frame;  // its camera's optical frame
};

}  // namespace

class HeadsetViewComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit HeadsetViewComponent(ComponentContext& context);

 private:
  // A raw rgb8 picture: copied into its side's storage.
  void on_image(bool right, const sensor_msgs::msg::Image& m);
  // A JPEG: decoded into the spare buffer, which then trades places with its side's storage, so a
  // picture that fails half-way leaves the previous one whole.
  void on_jpeg(bool right, const sensor_msgs::msg::CompressedImage& m);
  // The side's pixels are in place: the rest of it, and the pictures' age.
  void took(Picture& p, double stamp, int width, int height, const std::string& frame);
  void show();
  // base_link -> headset_{left,right} with the head at `display`, stamped `t`.
  void publish_view_frames(const Eigen::Quaterniond& display, Time t);
  double now_s() const { return to_seconds(context().now().time_since_epoch()); }

  const robot::RobotDescription description_;
  Intrinsics view_;
  std::optional<Intrinsics> camera_;
  std::unique_ptr<HeadPredictor> hmd_;
  double display_latency_s_;
  bool reproject_;
  Picture left_, right_;
  codec::JpegDecoder jpeg_;
  std::vector<std::uint8_t> decoded_;  // the spare: a picture's size once the first one came
  std::map<double, Eigen::Quaterniond> captures_;  // stamp -> head orientation, the last second
  Eigen::Quaterniond last_display_ = Eigen::Quaterniond::Identity();
  double latency_sum_ = 0;
  int latency_count_ = 0;
  std::uint64_t cycles_ = 0, shown_ = 0;
  double uncovered_ = 0;
  std::string snapshot_request_;
  std::set<std::string> unknown_frames_;  // pictures' frames the description lacks, warned once

  std::shared_ptr<Publisher<sensor_msgs::msg::Image>> left_out_, right_out_;
  std::shared_ptr<Publisher<std_msgs::msg::Float64>> downlink_;  // null: not published here
  std::shared_ptr<Publisher<mavi_msgs::msg::ViewCapture>> view_capture_;
  std::shared_ptr<Publisher<tf2_msgs::msg::TFMessage>> tf_;
  std::vector<std::shared_ptr<void>> subscriptions_;
};

ComponentDescription HeadsetViewComponent::describe() {
  ComponentDescription d;
  d.summary =
      "the HMD's two eye views: the stereo pictures re-projected to where the head is when they "
      "are shown";
  d.parameters
      .declare("rate_hz", 30.0,
               {.unit = "Hz", .description = "views shown per second", .min = 1, .max = 120})
      .declare("view_width", 400,
               {.unit = "px", .description = "each eye's view", .min = 16, .max = 4096})
      .declare("view_height", 400,
               {.unit = "px", .description = "each eye's view", .min = 16, .max = 4096})
      .declare("view_fov", 1.6,
               {.unit = "rad",
                .description = "each eye's horizontal field of view",
                .min = 0.2,
                .max = 3.0})
      .declare("display_latency_s", 0.016,
               {.unit = "s",
                .description = "from the newest HMD sample to the photons",
                .min = 0,
                .max = 0.2})
      .declare(
          "reproject", true,
          {.description = "turn each picture to the head's display orientation (off: as captured)"})
      .declare("compressed", false,
               {.description = "take the JPEG pictures (stereo/*/image_raw/compressed)"})
      .declare("predictor", "linear",
               {.description = "for the display's own latency",
                .choices = {"hold", "constant_velocity", "damped_velocity", "linear"}})
      .declare("predictor_file", "head_predictor.yaml",
               {.description = "the linear predictor's coefficients"})
      .declare("urdf_file", "mavi.urdf",
               {.description = "the robot description: where the cameras sit on the head"})
      .declare("publish_downlink_latency", true,
               {.description = "publish headset/downlink_latency (the pictures' age on arrival "
                               "plus display_latency_s); off where the operator station "
                               "publishes the latency measured to the paint"});
  d.topics = {kLeftImage.describe(), kRightImage.describe(), kLeftJpeg.describe(),
              kRightJpeg.describe(), kCameraInfo.describe(), kCaptureOrientation.describe(),
              kHmd.describe(),       kSnapshot.describe(),   kLeftView.describe(),
              kRightView.describe(), kDownlink.describe(),   kViewCapture.describe(),
              kTf.describe()};
  return d;
}

HeadsetViewComponent::HeadsetViewComponent(ComponentContext& context)
    : Component(context),
      description_(robot::RobotDescription::load(
          find_params_file(params().get<std::string>("urdf_file"), "urdf_file"))),
      view_(Intrinsics::pinhole(params().get<int>("view_width"), params().get<int>("view_height"),
                                params().get<double>("view_fov"))),
      display_latency_s_(params().get<double>("display_latency_s")),
      reproject_(params().get<bool>("reproject")) {
  // OpenCV on its caller's thread alone (process-wide; set while the components are built, before
  // any executor runs): its worker threads made the re-projection cost 11-19 % more CPU, paced as
  // here (mavi_bench_reprojection --paced-hz 30), to finish an eye under a millisecond sooner,
  // and CPU is what the client's two cores are short of, not that millisecond of a 33 ms frame.
  cv::setNumThreads(1);
  PredictorParams p;
  const std::string predictor = params().get<std::string>("predictor");
  if (predictor == "linear")
    p.linear = load_linear_predictor(
        find_params_file(params().get<std::string>("predictor_file"), "predictor_file"));
  hmd_ = make_predictor(predictor, p);
  left_out_ = context.create_publisher(kLeftView);
  right_out_ = context.create_publisher(kRightView);
  if (params().get<bool>("publish_downlink_latency"))
    downlink_ = context.create_publisher(kDownlink);
  view_capture_ = context.create_publisher(kViewCapture);
  tf_ = context.create_publisher(kTf);
  if (params().get<bool>("compressed")) {
    for (const bool right : {false, true}) {
      subscriptions_.push_back(context.create_subscription(
          right ? kRightJpeg : kLeftJpeg,
          [this, right](std::shared_ptr<const sensor_msgs::msg::CompressedImage> m) {
            on_jpeg(right, *m);
          }));
    }
  } else {
    for (const bool right : {false, true}) {
      subscriptions_.push_back(context.create_subscription(
          right ? kRightImage : kLeftImage,
          [this, right](std::shared_ptr<const sensor_msgs::msg::Image> m) {
            on_image(right, *m);
          }));
    }
  }
  subscriptions_.push_back(context.create_subscription(
      kCameraInfo, [this](std::shared_ptr<const sensor_msgs::msg::CameraInfo> m) {
        if (m->k().size() != 9 || !(m->k()[0] > 0)) return;
        Intrinsics k;
        k.width = static_cast<int>(m->width());
        k.height = static_cast<int>(m->height());
        k.fx = m->k()[0];
        k.fy = m->k()[4];
        k.cx = m->k()[2];
        k.cy = m->k()[5];
        k.fisheye = m->distortion_model() == "equidistant";
        if (!k.valid()) {
          log().warn("a camera_info that is not a camera's (size or intrinsics), ignored");
          return;
        }
        camera_ = k;
      }));
  subscriptions_.push_back(context.create_subscription(
      kCaptureOrientation, [this](std::shared_ptr<const geometry_msgs::msg::QuaternionStamped> m) {
        const auto& q = m->quaternion();
        const Eigen::Quaterniond quat{q.w(), q.x(), q.y(), q.z()};
        if (!quat.coeffs().allFinite() || quat.norm() < 0.5) return;
        const double t = seconds(m->header().stamp());
        captures_[t] = canonical(quat);
        while (!captures_.empty() && captures_.begin()->first < t - 1.0)
          captures_.erase(captures_.begin());
      }));
  subscriptions_.push_back(context.create_subscription(
      kHmd, [this](std::shared_ptr<const geometry_msgs::msg::QuaternionStamped> m) {
        const auto& q = m->quaternion();
        hmd_->add(seconds(m->header().stamp()), {q.w(), q.x(), q.y(), q.z()});
      }));
  subscriptions_.push_back(context.create_subscription(
      kSnapshot,
      [this](std::shared_ptr<const std_msgs::msg::String> m) { snapshot_request_ = m->data(); }));
  context.create_timer(from_seconds(1.0 / params().get<double>("rate_hz")), [this] { show(); });
}

void HeadsetViewComponent::on_image(bool right, const sensor_msgs::msg::Image& m) {
  if (m.encoding() != "rgb8" || m.data().size() != std::size_t{m.width()} * m.height() * 3) {
    log().warn("a picture that is not rgb8 of its size, dropped");
    return;
  }
  Picture& p = right ? right_ : left_;
  p.rgb.assign(m.data().begin(), m.data().end());
  p.capture = m.header().stamp();
  took(p, seconds(m.header().stamp()), static_cast<int>(m.width()), static_cast<int>(m.height()),
       m.header().frame_id());
}

void HeadsetViewComponent::on_jpeg(bool right, const sensor_msgs::msg::CompressedImage& m) {
  const codec::JpegResult r = jpeg_.decode(std::span(m.data()), decoded_);
  if (!r) {
    log().warn("a JPEG picture that does not decode, dropped: " + r.message);
    return;
  }
  Picture& p = right ? right_ : left_;
  std::swap(p.rgb, decoded_);
  p.capture = m.header().stamp();
  took(p, seconds(m.header().stamp()), r.width, r.height, m.header().frame_id());
}

void HeadsetViewComponent::took(Picture& p, double stamp, int width, int height,
                                const std::string& frame) {
  p.stamp = stamp;
  p.width = width;
  p.height = height;
  p.frame = frame;
  latency_sum_ += now_s() - stamp;
  ++latency_count_;
}

void HeadsetViewComponent::show() {
  ++cycles_;
  const double now = now_s();
  if (latency_count_ > 0 &&
      cycles_ % static_cast<std::uint64_t>(std::max(1.0, params().get<double>("rate_hz"))) == 0) {
    // Capture to display: the pictures' age on arrival, plus the display's own latency.
    const double downlink =
        std::clamp(latency_sum_ / latency_count_, 0.0, 1.0) + display_latency_s_;
    if (downlink_) {
      auto m = std::make_unique<std_msgs::msg::Float64>();
      m->data(downlink);
      downlink_->publish(std::move(m));
    }
    context().diagnostics().set_value("downlink_latency_s", downlink);
    latency_sum_ = 0;
    latency_count_ = 0;
  }
  const bool left_watched = left_out_->subscriber_count() > 0 || !snapshot_request_.empty();
  const bool right_watched = right_out_->subscriber_count() > 0;
  context().diagnostics().set_value("watched_eyes", double(left_watched) + double(right_watched));
  if (!left_watched && !right_watched) return;  // nobody sees them: no view, no frames
  if (!camera_ || left_.stamp < 0 || right_.stamp != left_.stamp)
    return;  // a whole pair, one capture
  for (const Picture* p : {&left_, &right_}) {
    if (p->width != camera_->width || p->height != camera_->height ||
        p->rgb.size() != std::size_t(p->width) * p->height * 3)
      return;
  }
  // The head's orientation when the left picture was taken (the pair shares its stamp).
  const auto capture = captures_.find(left_.stamp);
  if (capture == captures_.end()) return;
  const Eigen::Quaterniond display =
      reproject_ && !hmd_->empty() ? hmd_->predict(now + display_latency_s_ - hmd_->last_time())
                                   : capture->second;
  last_display_ = display;
  const Time shown = context().now();
  publish_view_frames(display, shown);  // first, so that a viewer can place the views it gets
  auto capture_msg = std::make_unique<mavi_msgs::msg::ViewCapture>();
  stamp(capture_msg->header(), shown, description_.root_frame());
  capture_msg->capture_stamp(left_.capture);
  view_capture_->publish(std::move(capture_msg));  // before the views, so that it is there first
  for (const bool right : {false, true}) {
    if (!(right ? right_watched : left_watched)) continue;
    const Picture& p = right ? right_ : left_;
    auto m = std::make_unique<sensor_msgs::msg::Image>();
    std::vector<std::uint8_t> out;
    double uncovered = 1;
    try {
      uncovered = reproject(p.rgb, *camera_, capture->second, display, view_, out);
    } catch (const std::invalid_argument& e) {
      // What came from the network does not add up (an orientation that is no rotation, say):
      // no view this cycle, never a crash.
      log().warn(std::string("no view: ") + e.what());
      return;
    }
    if (!right || !left_watched) uncovered_ = uncovered;  // the left eye's, else the right's
    stamp(m->header(), shown, right ? "headset_right" : "headset_left");
    m->width(static_cast<std::uint32_t>(view_.width));
    m->height(static_cast<std::uint32_t>(view_.height));
    m->encoding("rgb8");
    m->step(static_cast<std::uint32_t>(view_.width * 3));
    if (!right && !snapshot_request_.empty()) {
      cv::Mat rgb(view_.height, view_.width, CV_8UC3, out.data()), bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      if (cv::imwrite(snapshot_request_, bgr)) {
        log().info("headset view: " + snapshot_request_);
      } else {
        log().error("cannot write " + snapshot_request_);
      }
      snapshot_request_.clear();
    }
    m->data(std::move(out));
    (right ? right_out_ : left_out_)->publish(std::move(m));
  }
  ++shown_;
  context().diagnostics().set_value("uncovered_share", uncovered_);
  context().diagnostics().set_value("reprojected_deg",
                                    capture->second.angularDistance(display) * 180 / M_PI);
}

void HeadsetViewComponent::publish_view_frames(const Eigen::Quaterniond& display, Time t) {
  const PtruAngles a = angles_of(display);
  const auto at_display = [&a](const std::string& joint) {
    return joint == "ptru_pan"    ? a.pan
           : joint == "ptru_tilt" ? a.tilt
           : joint == "ptru_roll" ? a.roll
                                  : 0.0;
  };
  auto tf = std::make_unique<tf2_msgs::msg::TFMessage>();
  for (const bool right : {false, true}) {
    const Picture& p = right ? right_ : left_;
    if (!description_.has_frame(p.frame)) {
      if (unknown_frames_.insert(p.frame).second)
        log().warn("the pictures' frame '" + p.frame + "' is not in " + description_.source() +
                   ": its view has no place on tf");
      continue;
    }
    const Eigen::Isometry3d pose = description_.transform(p.frame, at_display);
    geometry_msgs::msg::TransformStamped f;
    stamp(f.header(), t, description_.root_frame());
    f.child_frame_id(right ? "headset_right" : "headset_left");
    f.transform().translation().x(pose.translation().x());
    f.transform().translation().y(pose.translation().y());
    f.transform().translation().z(pose.translation().z());
    const Eigen::Quaterniond q(pose.linear());
    f.transform().rotation().w(q.w());
    f.transform().rotation().x(q.x());
    f.transform().rotation().y(q.y());
    f.transform().rotation().z(q.z());
    tf->transforms().push_back(f);
  }
  if (!tf->transforms().empty()) tf_->publish(std::move(tf));
}

static const RegisterComponent<HeadsetViewComponent> kRegistration{"mavi::HeadsetView"};

}  // namespace mavi::ptru
