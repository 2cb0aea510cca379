#include "app/bag_export.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "app/rosbag/bag_io.hpp"
#include "core/frames.hpp"
#include "core/navigator.hpp"
#include "scenarios/output_files.hpp"

namespace valvesim {
namespace {

// The trajectory columns the bag is made of, in this order (OnColumns finds each).
constexpr const char* kColumns[] = {
    "t_s",          "x_WB_m",          "y_WB_m",           "z_WB_m",
    "roll_WB_rad",  "pitch_WB_rad",    "yaw_WB_rad",       "x_WB_est_m",
    "y_WB_est_m",   "z_WB_est_m",      "yaw_WB_est_rad",   "x_VE_V_m",
    "y_VE_V_m",     "z_VE_V_m",        "roll_VE_rad",      "pitch_VE_rad",
    "yaw_VE_rad",   "q_slew_rad",      "q_elevation_rad",  "q_elbow_rad",
    "q_roll_rad",   "valve_angle_rad", "x_VE_V_des_m",     "y_VE_V_des_m",
    "z_VE_V_des_m", "roll_VE_des_rad", "pitch_VE_des_rad", "yaw_VE_des_rad",
    "x_WP_est_m",   "y_WP_est_m",      "z_WP_est_m",       "heading_WP_est_rad"};
enum Column {
  kT,
  kPoseWB = 1,
  kPoseWBEst = 7,
  kPoseVE = 11,
  kJoints = 17,
  kValveAngle = 21,
  kPoseVEDes = 22,
  kPanelEst = 28,
};

bool AllFinite(const double* v, int n) {
  return std::all_of(v, v + n, [](double x) { return std::isfinite(x); });
}

bag::Transform TransformOf(const char* parent, const char* child, const Pose3& X) {
  const Eigen::Quaterniond q(X.rotation());
  return {parent,
          child,
          {X.translation().x(), X.translation().y(), X.translation().z()},
          {q.x(), q.y(), q.z(), q.w()}};
}

Pose3 PoseFromRow(std::span<const double> v) {  // x, y, z, roll, pitch, yaw
  return MakePose(RotationFromRpy(v[3], v[4], v[5]), Vec3(v[0], v[1], v[2]));
}

}  // namespace

BagExport::BagExport(std::filesystem::path destination, const Scenario& scenario, RunObserver* next)
    : destination_(std::move(destination)),
      temporary_(TemporaryPathFor(destination_)),
      scenario_(scenario),
      next_(next) {
  CheckOutputFile(destination_, "the bag");
  try {
    writer_ = std::make_unique<bag::Writer>(temporary_.string());
  } catch (const bag::BagError& e) {
    throw OutputError("cannot write " + destination_.string() + " (creating its temporary " +
                      temporary_.filename().string() + "): " + e.what());
  }
}

BagExport::~BagExport() {
  writer_.reset();
  if (!published_) ::unlink(temporary_.c_str());
}

void BagExport::Fail(const std::string& what) const {
  // The library says what it could not write, not why: the file system's errno, when it has one.
  const int error_number = errno;
  std::string reason = what;
  if (error_number == ENOSPC || error_number == EFBIG || error_number == EDQUOT ||
      error_number == EIO) {
    reason += " (" + DescribeErrno(error_number) + ")";
  }
  throw OutputError("cannot write " + destination_.string() + ": " + reason);
}

void BagExport::OnColumns(const std::vector<std::string>& columns) {
  column_.clear();
  for (const char* name : kColumns) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) {
      std::fprintf(stderr, "valvesim: internal error: no trajectory column %s for the bag\n", name);
      std::abort();
    }
    column_.push_back(static_cast<int>(it - columns.begin()));
  }
  // The thrusters' columns, whatever the vehicle's thrusters are named: thrust_<name>_N.
  thrust_column_.clear();
  thruster_names_.clear();
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const std::string& c = columns[k];
    if (c.size() > 9 && c.rfind("thrust_", 0) == 0 && c.compare(c.size() - 2, 2, "_N") == 0) {
      thrust_column_.push_back(static_cast<int>(k));
      thruster_names_.push_back(c.substr(7, c.size() - 9));
    }
  }
  thrust_N_.resize(thrust_column_.size());
  if (next_) next_->OnColumns(columns);
}

void BagExport::OnRow(std::span<const double> row) {
  if (next_) next_->OnRow(row);
  double v[std::size(kColumns)];
  for (std::size_t k = 0; k < column_.size(); ++k) v[k] = row[column_[k]];
  const double t_s = v[kT];
  const Pose3 X_WB = PoseFromRow({v + kPoseWB, 6});
  const Pose3 X_WB_est = MakePose(RotationFromRpy(0.0, 0.0, v[kPoseWBEst + 3]),
                                  Vec3(v[kPoseWBEst], v[kPoseWBEst + 1], v[kPoseWBEst + 2]));
  const Pose3 X_VE = PoseFromRow({v + kPoseVE, 6});
  const Pose3 X_PV = scenario_.panel.X_PV(scenario_.task.valve_index, v[kValveAngle]);
  try {
    writer_->Tf(t_s, {TransformOf("W", "B", X_WB), TransformOf("W", "P", scenario_.panel.X_WP()),
                      TransformOf("P", "V", X_PV), TransformOf("V", "E", X_VE),
                      TransformOf("B", "C", scenario_.camera.X_BC())});
    writer_->Pose("/vehicle/pose", t_s, TransformOf("W", "B", X_WB));
    writer_->Pose("/vehicle/pose_est", t_s, TransformOf("W", "B", X_WB_est));
    writer_->Pose("/end_effector/pose", t_s, TransformOf("V", "E", X_VE));
    writer_->Joints("/joint_states", t_s, {"slew", "elevation", "elbow", "roll"},
                    {v[kJoints], v[kJoints + 1], v[kJoints + 2], v[kJoints + 3]});
    if (AllFinite(v + kPoseVEDes, 6)) {  // while the reach has a desired pose
      writer_->Pose("/end_effector/pose_desired", t_s,
                    TransformOf("V", "E_desired", PoseFromRow({v + kPoseVEDes, 6})));
    }
    if (AllFinite(v + kPanelEst, 4)) {  // once navigation has the panel landmark
      const Pose3 X_WP_est = MakePose(PanelRotation(v[kPanelEst + 3]),
                                      Vec3(v[kPanelEst], v[kPanelEst + 1], v[kPanelEst + 2]));
      writer_->Pose("/panel/pose_est", t_s, TransformOf("W", "P", X_WP_est));
    }
    for (std::size_t k = 0; k < thrust_column_.size(); ++k) thrust_N_[k] = row[thrust_column_[k]];
    writer_->Efforts("/thrusters", t_s, thruster_names_, thrust_N_);
  } catch (const bag::BagError& e) {
    Fail(e.what());
  }
}

void BagExport::OnEvent(const Event& event) {
  if (next_) next_->OnEvent(event);
  nlohmann::ordered_json j;
  j["t_s"] = event.t_s;
  j["type"] = event.type;
  for (const auto& [key, value] : event.data) {
    std::visit([&, &k = key](const auto& x) { j[k] = x; }, value);
  }
  try {
    writer_->Text("/events", event.t_s, j.dump());
  } catch (const bag::BagError& e) {
    Fail(e.what());
  }
}

void BagExport::AfterStep(RenderedPerception* camera, double t_s) {
  if (camera->frames() == frames_seen_) return;  // no camera frame in this step
  frames_seen_ = camera->frames();
  const cv::Mat& frame = camera->frame();
  const CameraParams& c = scenario_.camera;
  try {
    writer_->Camera("/camera", t_s, "C",
                    {c.width_px, c.height_px, c.fx_px, c.fy_px, c.cx_px, c.cy_px}, frame.data,
                    frame.step[0]);
  } catch (const bag::BagError& e) {
    Fail(e.what());
  }
}

void BagExport::Finish() {
  try {
    writer_->Close();
  } catch (const bag::BagError& e) {
    Fail(e.what());
  }
  const int fd = ::open(temporary_.c_str(), O_RDONLY | O_CLOEXEC);
  int error_number = fd < 0 ? errno : 0;
  if (fd >= 0 && ::fsync(fd) != 0) error_number = errno;
  if (fd >= 0) ::close(fd);
  if (error_number != 0) {
    throw OutputError("cannot write " + destination_.string() + ": " + DescribeErrno(error_number));
  }
}

void BagExport::Publish() {
  if (::rename(temporary_.c_str(), destination_.c_str()) != 0) {
    throw OutputError("cannot write " + destination_.string() + ": " + DescribeErrno(errno));
  }
  published_ = true;
}

}  // namespace valvesim
