#pragma once
// run --bag FILE: the run as a ROS 1 bag (app/rosbag/bag_io.hpp), stamped with simulated time.
// A RunObserver placed in front of the run's recorder (every row and event is passed on to it),
// writing at the log rate (trajectory.csv's rows):
//   /tf                  tf2_msgs/TFMessage: W->B (true), W->P, P->V (the task's valve at its
//                        true angle), V->E (true), B->C (the camera mount)
//   /vehicle/pose        geometry_msgs/PoseStamped, frame W: X_WB, true
//   /vehicle/pose_est    geometry_msgs/PoseStamped, frame W: X_WB as navigation estimates it
//                        (position and yaw; roll and pitch are measured, shown as 0)
//   /end_effector/pose   geometry_msgs/PoseStamped, frame V: X_VE, true (a demonstration's pose)
//   /joint_states        sensor_msgs/JointState: slew, elevation, elbow, roll (rad)
//   /end_effector/pose_desired  geometry_msgs/PoseStamped, frame V: the DMP's desired X_VE
//                        (rows of the reach only)
//   /panel/pose_est      geometry_msgs/PoseStamped, frame W: the panel landmark X_WP as
//                        navigation estimates it from the detections (once it exists)
//   /thrusters           sensor_msgs/JointState, efforts only: each thruster's thrust (N),
//                        named as in vehicle.thrusters
//   /events              std_msgs/String: each event as its events.jsonl line
// and, after every step that took a rendered frame (AfterStep), /camera/image_raw (bgr8, frame
// C) and /camera/camera_info. Like every output the bag appears whole or not at all: it is
// written to a hidden temporary beside FILE, closed and synced by Finish() and renamed by
// Publish(); one never published is removed. It builds its messages on the heap at every row
// (the log rate, not the physics step): an export, outside the loop's allocation-free path.
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "app/rendered_perception.hpp"
#include "core/scenario.hpp"
#include "sim/run_observer.hpp"

namespace valvesim {

namespace bag {
class Writer;
}

class BagExport final : public RunObserver {
 public:
  /// Throws OutputError when `destination` cannot be written. `next` receives every row and
  /// event too; `scenario` must outlive this object.
  BagExport(std::filesystem::path destination, const Scenario& scenario, RunObserver* next);
  ~BagExport() override;

  void OnColumns(const std::vector<std::string>& columns) override;
  void OnRow(std::span<const double> row) override;
  void OnEvent(const Event& event) override;
  /// After every Simulation::Step: a frame `camera` took in that step goes to /camera.
  void AfterStep(RenderedPerception* camera, double t_s);

  /// Closes and syncs the bag. Throws OutputError.
  void Finish();
  /// Renames the finished bag into place. Throws OutputError.
  void Publish();

 private:
  [[noreturn]] void Fail(const std::string& what) const;

  std::filesystem::path destination_;
  std::filesystem::path temporary_;
  const Scenario& scenario_;
  RunObserver* next_;
  std::unique_ptr<bag::Writer> writer_;
  std::vector<int> column_;         // index in the row of each field read, in kColumns' order
  std::vector<int> thrust_column_;  // index of each thrust_<name>_N column
  std::vector<std::string> thruster_names_;  // ... and its <name>
  std::vector<double> thrust_N_;             // one row's thrusts (reused)
  std::int64_t frames_seen_ = 0;
  bool published_ = false;
};

}  // namespace valvesim
