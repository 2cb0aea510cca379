#pragma once
// ROS 1 bag files (format 2.0), written and read through Debian's librosbag_storage. Debian's
// generated ROS 1 message headers need C++17 (std::allocator<void>::rebind), so they stay in
// bag_io.cpp, a library of its own compiled as C++17; this header speaks std types only.
//
// Stamps are simulated time: header.stamp = t_s exactly. The bag's own record time is the
// same but at least 1 ns (rosbag refuses a record at time 0, the first row of a run). Frames
// and units are the project's (core/frames.hpp): positions in m, quaternions (x, y, z, w).
// Every failure of the library or the file system is a BagError with the library's message.
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace valvesim::bag {

class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The pose of `child` in `parent` (X_parent_child): p in m, q = (x, y, z, w).
struct Transform {
  std::string parent, child;
  std::array<double, 3> p_m{};
  std::array<double, 4> q_xyzw{0.0, 0.0, 0.0, 1.0};
};

struct CameraIntrinsics {
  int width_px = 0, height_px = 0;
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
};

class Writer {
 public:
  /// Creates (or truncates) `path`. Throws BagError.
  explicit Writer(const std::string& path);
  /// Closes a bag Close() did not. After a failed write the library's close would fail (and
  /// throw) again, so the failed bag is abandoned: its file stays for the owner to remove.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// tf2_msgs/TFMessage on "/tf", one geometry_msgs/TransformStamped each.
  void Tf(double t_s, const std::vector<Transform>& transforms);
  /// geometry_msgs/PoseStamped: frame_id = pose.parent, the pose of pose.child.
  void Pose(const std::string& topic, double t_s, const Transform& pose);
  /// sensor_msgs/JointState: positions in rad.
  void Joints(const std::string& topic, double t_s, const std::vector<std::string>& names,
              const std::vector<double>& q_rad);
  /// sensor_msgs/JointState with efforts only (e.g. thrusts in N), no positions.
  void Efforts(const std::string& topic, double t_s, const std::vector<std::string>& names,
               const std::vector<double>& effort);
  /// sensor_msgs/Image "bgr8" and its sensor_msgs/CameraInfo (pinhole, no distortion) on
  /// `topic` + "/image_raw" and `topic` + "/camera_info". `bgr` holds height x step bytes.
  void Camera(const std::string& topic, double t_s, const std::string& frame_id,
              const CameraIntrinsics& k, const std::uint8_t* bgr, std::size_t step_bytes);
  /// std_msgs/String.
  void Text(const std::string& topic, double t_s, const std::string& text);
  /// Writes the index and closes. Throws BagError.
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A pose of a geometry_msgs/PoseStamped topic: header.stamp (s), header.frame_id, p and q.
struct StampedPose {
  double t_s = 0.0;
  std::string frame_id;
  std::array<double, 3> p_m{};
  std::array<double, 4> q_xyzw{};
};

/// Every message of `topic` in `path`, in the bag's time order. Throws BagError when the file
/// is not a readable bag, or the topic is absent or not geometry_msgs/PoseStamped (the message
/// lists the bag's topics and types).
std::vector<StampedPose> ReadPoses(const std::string& path, const std::string& topic);

}  // namespace valvesim::bag
