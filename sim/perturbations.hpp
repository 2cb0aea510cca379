#pragma once
// The scheduled disturbances of core/perturbation_model.hpp, turned into a force on the vehicle
// and a water current, step by step.
//
// Timing: physics step n covers [n dt, (n+1) dt). A force push acts on the steps n with
// round(start/dt) <= n < round((start+duration)/dt) (at least one step); an impulse J acts on
// the single step round(start/dt) as the force J/dt. Pushes act at the B origin, in W axes or
// in B axes (then they turn with the vehicle). Events: "perturbation_start" (index, kind =
// force/impulse, frame, the vector) on the first step,
// "perturbation_end" on the first step without the push; "current_start" at t = 0 for any
// current model but "none", "current_step" when a step current changes.
//
// Camera occlusions act on the steps n with round(start/dt) <= n < round((start+duration)/dt)
// (at least one), like a force push: CameraOccludedAt(n) is true on them (the camera of step n
// looks before the step is prepared), and
// the events are "camera_occlusion_start" (index, duration_s) and "camera_occlusion_end" (index).
// A thruster failure acts from step round(start/dt) to the end: thrust_factors() holds, per
// thruster, the product of the thrust_factor of every failure of it that has started (1 for a
// healthy one); event "thruster_failure" (index, thruster, name, thrust_factor) when it starts.
//
// Current: constant, step, or first-order Gauss-Markov per axis about velocity_W_m_s with
// correlation time T and stationary std sigma, discretised exactly:
// x <- mean + phi (x - mean) + sigma sqrt(1 - phi^2) n, phi = exp(-dt/T), n ~ N(0, 1) from the
// stream "current"; it starts from a draw of the stationary distribution.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/frames.hpp"
#include "core/rng.hpp"
#include "core/scenario.hpp"
#include "sim/run_observer.hpp"

namespace valvesim {

class Perturbations {
 public:
  explicit Perturbations(const Scenario& scenario);

  /// Prepares physics step `step` for a vehicle at attitude R_WB: force and current for it.
  void Update(std::int64_t step, const Mat3& R_WB, std::vector<Event>* events);

  /// Sum of the pushes acting during the prepared step, W axes, at the B origin, N.
  const Vec3& force_W() const { return force_W_; }
  /// Water velocity during the prepared step, W, m/s.
  const Vec3& current_W() const { return current_W_; }
  /// Whether the camera sees nothing on step n (at t_n).
  bool CameraOccludedAt(std::int64_t step) const;
  /// Per thruster (vehicle.thrusters order), the fraction of its thrust it gives in the
  /// prepared step.
  std::span<const double> thrust_factors() const { return thrust_factors_; }

 private:
  struct Push {
    PushParams params;
    bool body_frame = true;
    std::int64_t first = 0;     // first step it acts on
    std::int64_t end = 0;       // first step it no longer acts on
    Vec3 force = Vec3::Zero();  // N, in params.frame axes
  };
  struct Window {  // a camera occlusion: the steps [first, end)
    std::int64_t first = 0;
    std::int64_t end = 0;
  };
  struct Failure {
    ThrusterFailureParams params;
    std::int64_t first = 0;  // first step it acts on
  };
  enum class CurrentModel { kNone, kConstant, kStep, kGaussMarkov };
  void StartEvent(std::size_t i, double t_s, std::vector<Event>* events) const;
  void UpdateCurrent(std::int64_t step, std::vector<Event>* events);
  void UpdateCamera(std::int64_t step, std::vector<Event>* events);
  void UpdateThrusters(std::int64_t step, std::vector<Event>* events);

  double dt_s_;
  std::vector<Push> pushes_;
  std::vector<Window> occlusions_;
  std::vector<Failure> failures_;
  std::vector<std::string> thruster_names_;
  CurrentParams current_;
  CurrentModel model_ = CurrentModel::kNone;
  std::int64_t current_step_index_ = 0;
  double phi_ = 0.0;
  Rng rng_;
  Vec3 gm_state_ = Vec3::Zero();
  Vec3 force_W_ = Vec3::Zero();
  Vec3 current_W_ = Vec3::Zero();
  std::vector<double> thrust_factors_;
};

}  // namespace valvesim
