#pragma once
// Navigation sensors and their noise. Rates must divide the physics rate exactly.
#include "core/serialize.hpp"

namespace valvesim {

struct ImuParams {
  double rate_hz = 100.0;
  double orientation_noise_deg = 0.1;     // per-axis white noise on roll, pitch, yaw
  double angular_rate_noise_deg_s = 0.05;

  template <class A>
  void Serialize(A* a) {
    a->Visit("rate_hz", &rate_hz, {.doc = "sample rate, Hz", .min = 0.0, .exclusive_min = true});
    a->Visit("orientation_noise_deg", &orientation_noise_deg,
             {.doc = "orientation noise std per axis, deg", .min = 0.0});
    a->Visit("angular_rate_noise_deg_s", &angular_rate_noise_deg_s,
             {.doc = "angular rate noise std, deg/s", .min = 0.0});
  }
};

struct DvlParams {
  double rate_hz = 5.0;
  double velocity_noise_m_s = 0.01;     // per-axis std of the body velocity
  double dropout_probability = 0.0;     // chance a sample is missing

  template <class A>
  void Serialize(A* a) {
    a->Visit("rate_hz", &rate_hz, {.doc = "sample rate, Hz", .min = 0.0, .exclusive_min = true});
    a->Visit("velocity_noise_m_s", &velocity_noise_m_s,
             {.doc = "body-velocity noise std per axis, m/s", .min = 0.0});
    a->Visit("dropout_probability", &dropout_probability,
             {.doc = "probability a sample is missing", .min = 0.0, .max = 1.0});
  }
};

struct DepthParams {
  double rate_hz = 10.0;
  double noise_m = 0.02;

  template <class A>
  void Serialize(A* a) {
    a->Visit("rate_hz", &rate_hz, {.doc = "sample rate, Hz", .min = 0.0, .exclusive_min = true});
    a->Visit("noise_m", &noise_m, {.doc = "depth noise std, m", .min = 0.0});
  }
};

struct SensorParams {
  ImuParams imu;
  DvlParams dvl;
  DepthParams depth;

  template <class A>
  void Serialize(A* a) {
    a->Visit("imu", &imu, {.doc = "orientation and angular rate (used directly)"});
    a->Visit("dvl", &dvl, {.doc = "Doppler velocity log: body velocity"});
    a->Visit("depth", &depth, {.doc = "pressure depth"});
  }
};

}  // namespace valvesim
