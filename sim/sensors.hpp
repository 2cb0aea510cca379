#pragma once
// The navigation sensors, sampling the true vehicle state with seeded noise
// (core/sensor_model.hpp): IMU (orientation and body angular rate), DVL (body velocity over
// the ground, optional dropouts) and depth. Each sensor has its own period in physics steps
// and its own random stream (Rng(seed, "imu"), "dvl", "depth"), so changing one sensor never
// shifts another's noise. Everything sits at the B origin (no lever arms, no biases).
#include <cstdint>

#include "core/rng.hpp"
#include "core/scenario.hpp"
#include "core/sensor_model.hpp"
#include "sim/world.hpp"

namespace valvesim {

/// Three independent N(0, stddev^2) draws, x then y then z (the order keeps streams portable).
Vec3 NormalVec3(Rng& rng, double stddev);

/// The navigation filter's initial state and its source (a position fix at the start).
struct InitialFix {
  double t_s = 0.0;
  Vec3 p_WB_W = Vec3::Zero();
  Vec3 v_WB_W = Vec3::Zero();
};

class Sensors {
 public:
  /// Rates must divide the physics rate (ValidateScenario); copies what it needs.
  explicit Sensors(const Scenario& scenario);

  /// Samples every sensor due at `step`, the index of the physics state `truth` describes
  /// (time stamp step * physics_dt_s): a sensor is due when step % its period == 0. Fills
  /// `out` with the fresh samples and clears the others. Allocation free.
  void Sample(std::int64_t step, const VehicleState& truth, SensorReadings* out);

  /// The start fix: the truth plus noise of navigation.initial_position_std_m and
  /// initial_velocity_std_m_s, from its own stream Rng(seed, "initial_fix"); the filter's
  /// initial covariance is built from the same stds, so it is consistent by construction.
  InitialFix MakeInitialFix(std::int64_t step, const VehicleState& truth);

  std::int64_t imu_period() const { return imu_period_; }
  std::int64_t dvl_period() const { return dvl_period_; }
  std::int64_t depth_period() const { return depth_period_; }

 private:
  ImuSample SampleImu(double t_s, const VehicleState& truth);
  SensorParams params_;
  double dt_s_;
  double initial_position_std_m_;
  double initial_velocity_std_m_s_;
  std::int64_t imu_period_;
  std::int64_t dvl_period_;
  std::int64_t depth_period_;
  Rng imu_rng_;
  Rng dvl_rng_;
  Rng depth_rng_;
  Rng fix_rng_;
};

/// exp([rotation_vector]x): the rotation by |v| about v / |v| (identity for v = 0).
Mat3 RotationFromVector(const Vec3& rotation_vector);

}  // namespace valvesim
