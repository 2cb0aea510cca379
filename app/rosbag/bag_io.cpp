#include "app/rosbag/bag_io.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>

namespace valvesim::bag {
namespace {

ros::Time Stamp(double t_s) { return ros::Time(t_s); }
// The record's time: rosbag refuses anything before ros::TIME_MIN (1 ns).
ros::Time RecordTime(double t_s) { return std::max(ros::Time(t_s), ros::TIME_MIN); }

geometry_msgs::Pose PoseOf(const Transform& x) {
  geometry_msgs::Pose pose;
  pose.position.x = x.p_m[0];
  pose.position.y = x.p_m[1];
  pose.position.z = x.p_m[2];
  pose.orientation.x = x.q_xyzw[0];
  pose.orientation.y = x.q_xyzw[1];
  pose.orientation.z = x.q_xyzw[2];
  pose.orientation.w = x.q_xyzw[3];
  return pose;
}

}  // namespace

struct Writer::Impl {
  rosbag::Bag bag;
  bool failed = false;

  template <class Message>
  void Write(const std::string& topic, double t_s, const Message& message) {
    if (failed) throw BagError("a write after a failed one");
    try {
      bag.write(topic, RecordTime(t_s), message);
    } catch (const std::exception& e) {
      failed = true;
      throw BagError(e.what());
    }
  }
};

Writer::Writer(const std::string& path) : impl_(std::make_unique<Impl>()) {
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    throw BagError(e.what());
  }
}

Writer::~Writer() {
  if (impl_ && impl_->failed) (void)impl_.release();  // see the header: abandoned, not closed
}

void Writer::Tf(double t_s, const std::vector<Transform>& transforms) {
  tf2_msgs::TFMessage message;
  for (const Transform& x : transforms) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = Stamp(t_s);
    t.header.frame_id = x.parent;
    t.child_frame_id = x.child;
    t.transform.translation.x = x.p_m[0];
    t.transform.translation.y = x.p_m[1];
    t.transform.translation.z = x.p_m[2];
    t.transform.rotation.x = x.q_xyzw[0];
    t.transform.rotation.y = x.q_xyzw[1];
    t.transform.rotation.z = x.q_xyzw[2];
    t.transform.rotation.w = x.q_xyzw[3];
    message.transforms.push_back(t);
  }
  impl_->Write("/tf", t_s, message);
}

void Writer::Pose(const std::string& topic, double t_s, const Transform& pose) {
  geometry_msgs::PoseStamped message;
  message.header.stamp = Stamp(t_s);
  message.header.frame_id = pose.parent;
  message.pose = PoseOf(pose);
  impl_->Write(topic, t_s, message);
}

void Writer::Joints(const std::string& topic, double t_s, const std::vector<std::string>& names,
                    const std::vector<double>& q_rad) {
  sensor_msgs::JointState message;
  message.header.stamp = Stamp(t_s);
  message.name = names;
  message.position = q_rad;
  impl_->Write(topic, t_s, message);
}

void Writer::Efforts(const std::string& topic, double t_s, const std::vector<std::string>& names,
                     const std::vector<double>& effort) {
  sensor_msgs::JointState message;
  message.header.stamp = Stamp(t_s);
  message.name = names;
  message.effort = effort;
  impl_->Write(topic, t_s, message);
}

void Writer::Camera(const std::string& topic, double t_s, const std::string& frame_id,
                    const CameraIntrinsics& k, const std::uint8_t* bgr, std::size_t step_bytes) {
  sensor_msgs::Image image;
  image.header.stamp = Stamp(t_s);
  image.header.frame_id = frame_id;
  image.height = static_cast<std::uint32_t>(k.height_px);
  image.width = static_cast<std::uint32_t>(k.width_px);
  image.encoding = "bgr8";
  image.is_bigendian = 0;
  image.step = static_cast<std::uint32_t>(step_bytes);
  image.data.assign(bgr, bgr + step_bytes * static_cast<std::size_t>(k.height_px));
  impl_->Write(topic + "/image_raw", t_s, image);
  sensor_msgs::CameraInfo info;
  info.header = image.header;
  info.height = image.height;
  info.width = image.width;
  info.distortion_model = "plumb_bob";
  info.D = {0.0, 0.0, 0.0, 0.0, 0.0};
  info.K = {k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0};
  info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  info.P = {k.fx_px, 0.0, k.cx_px, 0.0, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 0.0, 1.0, 0.0};
  impl_->Write(topic + "/camera_info", t_s, info);
}

void Writer::Text(const std::string& topic, double t_s, const std::string& text) {
  std_msgs::String message;
  message.data = text;
  impl_->Write(topic, t_s, message);
}

void Writer::Close() {
  if (impl_->failed) throw BagError("closing a bag whose write failed");
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    impl_->failed = true;
    throw BagError(e.what());
  }
}

std::vector<StampedPose> ReadPoses(const std::string& path, const std::string& topic) {
  std::vector<StampedPose> poses;
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    rosbag::View all(bag);
    std::string topics, type;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      if (c->topic == topic) type = c->datatype;
      topics += (topics.empty() ? "" : ", ") + c->topic + " (" + c->datatype + ")";
    }
    if (type.empty()) {
      throw BagError("no topic " + topic + " in it (it has " +
                     (topics.empty() ? std::string("none") : topics) + ")");
    }
    if (type != "geometry_msgs/PoseStamped") {
      throw BagError("topic " + topic + " holds " + type + ", not geometry_msgs/PoseStamped");
    }
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      const auto message = m.instantiate<geometry_msgs::PoseStamped>();
      const auto& p = message->pose.position;
      const auto& q = message->pose.orientation;
      poses.push_back({message->header.stamp.toSec(),
                       message->header.frame_id,
                       {p.x, p.y, p.z},
                       {q.x, q.y, q.z, q.w}});
    }
  } catch (const BagError&) {
    throw;
  } catch (const std::exception& e) {
    throw BagError(e.what());
  }
  return poses;
}

}  // namespace valvesim::bag
