// End-to-end navigation: a vehicle trajectory sampled by Sensors and the no-camera
// DetectionModel, estimated by the Navigator (EKF-SLAM). Two truths:
//  - kinematic: a double integrator driven by a known commanded acceleration plus white
//    acceleration noise of exactly the filter's PSD, so NEES must be chi-square (consistency);
//  - dynamic: the Bullet World, pushed by external forces (a station-keeping law on the
//    estimate plus a disturbance) that the filter does not know (accuracy, outage, recovery).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/navigator.hpp"
#include "core/rng.hpp"
#include "sim/detection_model.hpp"
#include "sim/sensors.hpp"
#include "sim/world.hpp"

namespace valvesim {
namespace {

constexpr double kDt = 0.001;

// Test geometry pinned here, not taken from the (evolving) defaults: vehicle at (0, 0, 5)
// facing north, panel 1.45 m ahead, 0.55 m below, PANDORA camera mount, model detections.
Scenario NavScenario(std::uint64_t seed) {
  Scenario s;
  s.seed = seed;
  s.sim.physics_dt_s = kDt;
  s.panel.position_W_m = Vec3(1.45, 0.0, 5.55);
  s.panel.heading_deg = 0.0;
  s.panel.valves = DefaultValves();
  s.camera = CameraParams{};
  s.camera.mode = "model";
  s.camera.mount_position_B_m = Vec3(0.6, 0.0, 0.2);
  s.camera.tilt_down_deg = 15.0;
  s.vehicle.initial_position_W_m = Vec3(0.0, 0.0, 5.0);
  s.vehicle.initial_rpy_deg = Vec3::Zero();
  // The constant-velocity filter: these loops give it their known acceleration themselves
  // (RunOptions::known_acceleration), not the vehicle model's.
  s.navigation.model_aided = false;
  return s;
}

// Station keeping around a slowly moving set point, as an acceleration command from the
// estimate, saturated at 0.3 m/s^2 per axis.
Vec3 StationKeeping(double t, const Navigator& nav) {
  const Vec3 p_sp(0.15 * std::sin(0.2 * t), 0.15 * std::sin(0.13 * t),
                  5.0 + 0.05 * std::sin(0.3 * t));
  const Vec3 v_sp(0.03 * std::cos(0.2 * t), 0.0195 * std::cos(0.13 * t), 0.015 * std::cos(0.3 * t));
  const Vec3 a = 1.0 * (p_sp - nav.ekf().p_WB_W()) + 1.5 * (v_sp - nav.ekf().v_WB_W());
  return a.cwiseMax(-0.3).cwiseMin(0.3);
}

// Yaw: 50 deg (panel out of view) for 1 s, turning to 0 by 3 s, then a slow oscillation.
double Yaw(double t) {
  if (t < 1.0) return DegToRad(50.0);
  if (t < 3.0) return DegToRad(50.0) * (3.0 - t) / 2.0;
  return 0.1 * std::sin(0.3 * (t - 3.0));
}

struct KinematicTruth {
  Vec3 p = Vec3(0.0, 0.0, 5.0);
  Vec3 v = Vec3::Zero();
  double accel_psd;
  Rng rng;
  KinematicTruth(std::uint64_t seed, double psd) : accel_psd(psd), rng(seed, "truth") {}

  // Exact integration over dt of a_cmd plus white noise held over the step (variance psd/dt).
  void Step(double dt, const Vec3& a_cmd) {
    const double sd = std::sqrt(accel_psd / dt);
    const double wx = rng.Normal(0.0, sd), wy = rng.Normal(0.0, sd), wz = rng.Normal(0.0, sd);
    const Vec3 a = a_cmd + Vec3(wx, wy, wz);
    p += dt * v + 0.5 * dt * dt * a;
    v += dt * a;
  }
  static Mat3 Orientation(double t) {
    return RotationFromRpy(0.02 * std::sin(0.5 * t), 0.03 * std::sin(0.4 * t), Yaw(t));
  }
  VehicleState State(double t) const {
    VehicleState s;
    s.X_WB = MakePose(Orientation(t), p);
    s.v_WB_W = v;
    // The angular velocity that goes with the orientation (the IMU's gyro reads it; the
    // attitude filter integrates it): the rotation over a short central interval, in W.
    constexpr double h = 1e-5;
    const Eigen::AngleAxisd turn(Mat3(Orientation(t + h) * Orientation(t - h).transpose()));
    s.w_WB_W = turn.angle() / (2.0 * h) * turn.axis();
    return s;
  }
};

struct Trace {
  std::vector<double> t_s;          // per camera tick, once the landmark exists
  std::vector<double> error_m;      // |p_est - p_true|
  std::vector<double> nees_p;       // vehicle position NEES (3 dof)
  std::vector<double> nees_l;       // landmark NEES (4 dof)
  std::vector<double> std_trace_m;  // sqrt(trace P_pp)
  int reacquired = 0;               // DVL, depth and detection updates re-acquired
  int first_detection_tick = -1;
  int init_tick = -1;
  bool landmark_before_detection = false;
  int outliers = 0, outliers_rejected = 0, inliers_rejected = 0;
  int lost_events = 0, regained_events = 0;
  double lost_at_s = -1.0, regained_at_s = -1.0;
};

struct RunOptions {
  double duration_s = 30.0;
  double outage_start_s = 1e9, outage_end_s = 1e9;   // camera detections suppressed
  bool known_acceleration = true;                    // kinematic truth only
  double push_start_s = 1e9, push_duration_s = 0.0;  // dynamic truth only: an unforeseen push
  Vec3 push_force_W_N = Vec3::Zero();
};

// One camera tick: detect (unless in the outage), update, and record.
void CameraTick(double t, int tick, const VehicleState& truth, const Scenario& s,
                const RunOptions& o, DetectionModel* dm, Navigator* nav, PanelDetection* d,
                Trace* tr) {
  const std::vector<double> angles(s.panel.valves.size(), 0.0);
  const bool in_outage = t >= o.outage_start_s - 1e-9 && t < o.outage_end_s - 1e-9;
  const bool detected = dm->Detect(truth.X_WB, angles, d) && !in_outage;
  if (nav->ekf().has_landmark(0) && tr->first_detection_tick < 0) {
    tr->landmark_before_detection = true;
  }
  if (detected && tr->first_detection_tick < 0) tr->first_detection_tick = tick;
  const CameraTickResult r = nav->OnCamera(t, detected ? d : nullptr);
  if (r.update == UpdateResult::kInitialized) tr->init_tick = tick;
  tr->reacquired += r.update == UpdateResult::kReacquired;
  if (detected && dm->last_was_outlier()) {
    ++tr->outliers;
    tr->outliers_rejected += r.update == UpdateResult::kRejected;
  } else if (detected) {
    tr->inliers_rejected += r.update == UpdateResult::kRejected;
  }
  if (r.transition == DetectionTransition::kLost && tr->lost_at_s < 0) tr->lost_at_s = t;
  if (r.transition == DetectionTransition::kRegained && tr->regained_at_s < 0)
    tr->regained_at_s = t;
  tr->lost_events += r.transition == DetectionTransition::kLost;
  tr->regained_events += r.transition == DetectionTransition::kRegained;
  if (!nav->ekf().has_landmark(0)) return;
  const EkfSlam& ekf = nav->ekf();
  tr->t_s.push_back(t);
  tr->error_m.push_back((ekf.p_WB_W() - truth.X_WB.translation()).norm());
  tr->nees_p.push_back(ekf.NeesPosition(truth.X_WB.translation()));
  tr->nees_l.push_back(ekf.NeesLandmark(0, s.panel.position_W_m, DegToRad(s.panel.heading_deg)));
  tr->std_trace_m.push_back(std::sqrt(ekf.cov_p_WB().trace()));
}

// The loop the integrator runs, with a kinematic or a dynamic truth behind `advance`.
template <class TruthAt, class Advance>
Trace RunLoop(const Scenario& s, const RunOptions& o, TruthAt truth_at, Advance advance) {
  Sensors sensors(s);
  DetectionModel dm(s);
  Navigator nav(s);
  SensorReadings readings;
  PanelDetection detection;
  Trace tr;
  const std::int64_t camera_period = StepsPerPeriod(kDt, s.camera.rate_hz);
  const std::int64_t control_period = StepsPerPeriod(kDt, s.sim.control_rate_hz);
  const std::int64_t steps = std::llround(o.duration_s / kDt);
  Vec3 a_cmd = Vec3::Zero();
  for (std::int64_t step = 0; step <= steps; ++step) {
    const double t = static_cast<double>(step) * kDt;
    const VehicleState truth = truth_at(t);
    if (step == 0) {
      const InitialFix fix = sensors.MakeInitialFix(0, truth);
      nav.Start(fix.t_s, fix.p_WB_W, fix.v_WB_W);
    }
    sensors.Sample(step, truth, &readings);
    const SensorUpdateResult u = nav.OnSensors(readings);
    tr.reacquired += (u.dvl == UpdateResult::kReacquired) + (u.depth == UpdateResult::kReacquired);
    if (step % camera_period == 0) {
      CameraTick(t, static_cast<int>(step / camera_period), truth, s, o, &dm, &nav, &detection,
                 &tr);
    }
    if (step % control_period == 0) {
      a_cmd = StationKeeping(t, nav);
      if (o.known_acceleration) nav.SetAccelerationInput(a_cmd);
    }
    advance(a_cmd);
  }
  return tr;
}

Trace RunKinematic(const Scenario& s, const RunOptions& o) {
  KinematicTruth truth(s.seed, s.navigation.accel_psd_m2_s3);
  return RunLoop(
      s, o, [&](double t) { return truth.State(t); },
      [&](const Vec3& a_cmd) { truth.Step(kDt, a_cmd); });
}

// The dynamic truth: World, yaw left free (the test's forces act at the B origin).
Trace RunWorld(const Scenario& s, const RunOptions& o, double mass_kg) {
  World world(s);
  double t_now = 0.0;
  return RunLoop(
      s, o,
      [&](double t) {
        t_now = t;
        return world.vehicle();
      },
      [&](const Vec3& a_cmd) {
        const Vec3 disturbance(8.0 * std::sin(0.5 * t_now), 6.0 * std::sin(0.37 * t_now + 1.0),
                               4.0 * std::sin(0.23 * t_now));
        // The command plus the damping it has to overcome, so the loop tracks the set point.
        const Vec3 v = world.vehicle().v_WB_W;
        const Vec3 drag = 148.0 * v.cwiseAbs().cwiseProduct(v);
        const bool pushed = t_now >= o.push_start_s && t_now < o.push_start_s + o.push_duration_s;
        world.AddExternalForce_W(mass_kg * a_cmd + drag + disturbance +
                                 (pushed ? o.push_force_W_N : Vec3::Zero()));
        world.Step();
      });
}

double Mean(const std::vector<double>& v, std::size_t from = 0) {
  double sum = 0.0;
  for (std::size_t i = from; i < v.size(); ++i) sum += v[i];
  return sum / static_cast<double>(v.size() - from);
}

TEST(Navigation, NeesIsConsistentOverFiftySeededRunsAndTheLandmarkWaitsForItsDetection) {
  constexpr int kRuns = 50;
  std::vector<Trace> traces;
  for (int run = 0; run < kRuns; ++run) {
    const Scenario s = NavScenario(1000 + run);
    traces.push_back(RunKinematic(s, RunOptions{}));
    const Trace& tr = traces.back();
    ASSERT_GT(tr.first_detection_tick, 5) << "the panel must start out of view";
    // Added once landmark_init_detections detections in a row agree: here the first ones.
    EXPECT_EQ(tr.init_tick, tr.first_detection_tick + s.navigation.landmark_init_detections - 1)
        << "run " << run;
    EXPECT_FALSE(tr.landmark_before_detection) << "run " << run;
  }
  // Per camera tick, the NEES averaged over the runs; ticks counted from the end so every run
  // contributes (the landmark starts at slightly different ticks).
  std::size_t n = traces[0].nees_p.size();
  for (const Trace& tr : traces) n = std::min(n, tr.nees_p.size());
  const double lo = ChiSquareQuantile(0.025, 3 * kRuns) / kRuns;
  const double hi = ChiSquareQuantile(0.975, 3 * kRuns) / kRuns;
  const double lo4 = ChiSquareQuantile(0.025, 4 * kRuns) / kRuns;
  const double hi4 = ChiSquareQuantile(0.975, 4 * kRuns) / kRuns;
  double sum_p = 0.0, sum_l = 0.0;
  int inside = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double anees = 0.0, anees_l = 0.0;
    for (const Trace& tr : traces) {
      anees += tr.nees_p[tr.nees_p.size() - n + i] / kRuns;
      anees_l += tr.nees_l[tr.nees_l.size() - n + i] / kRuns;
    }
    sum_p += anees;
    sum_l += anees_l;
    inside += anees >= lo && anees <= hi;
  }
  const double anees_p = sum_p / n, anees_l = sum_l / n, frac = double(inside) / n;
  std::printf(
      "vehicle position ANEES %.3f (95%% band for %d runs: [%.3f, %.3f]); %.1f%% of %zu "
      "ticks inside\nlandmark ANEES %.3f (band [%.3f, %.3f])\n",
      anees_p, kRuns, lo, hi, 100.0 * frac, n, anees_l, lo4, hi4);
  EXPECT_GE(anees_p, lo);
  EXPECT_LE(anees_p, hi);
  EXPECT_GE(frac, 0.85);
  EXPECT_GE(anees_l, lo4);
  EXPECT_LE(anees_l, hi4);
}

TEST(Navigation, InjectedFalseDetectionsAreRejectedByTheGate) {
  Scenario s = NavScenario(77);
  s.sensors.detection_model.outlier_probability = 0.1;
  RunOptions o;
  o.duration_s = 40.0;
  const Trace tr = RunKinematic(s, o);
  std::printf("outliers %d, rejected %d; inliers rejected %d; error RMS %.4f m\n", tr.outliers,
              tr.outliers_rejected, tr.inliers_rejected, std::sqrt(Mean([&] {
                auto e = tr.error_m;
                for (double& x : e) x *= x;
                return e;
              }())));
  ASSERT_GT(tr.outliers, 15);
  // The very first detection initialises without a gate; every later outlier must be caught.
  EXPECT_GE(tr.outliers_rejected, tr.outliers - 1);
  EXPECT_LE(tr.inliers_rejected, 5);
  for (double e : tr.error_m) ASSERT_LT(e, 0.1);
}

struct OutageStats {
  double rms_in_view = 0.0, max_outage = 0.0, error_outage_start = 0.0, error_outage_end = 0.0;
  double std_before = 0.0, std_outage_end = 0.0, std_after = 0.0, rms_recovered = 0.0;
};

OutageStats Summarise(const Trace& tr) {
  OutageStats st;
  double sum2 = 0.0, sum2_rec = 0.0;
  int n = 0, n_rec = 0;
  for (std::size_t i = 0; i < tr.t_s.size(); ++i) {
    const double t = tr.t_s[i], e = tr.error_m[i];
    if ((t >= 4.0 && t < 15.0) || t >= 30.0) {
      sum2 += e * e;
      ++n;
    }
    if (t >= 15.0 && t < 25.0) st.max_outage = std::max(st.max_outage, e);
    if (t >= 27.0) {
      sum2_rec += e * e;
      ++n_rec;
    }
    if (std::abs(t - 14.9) < 1e-6) st.std_before = tr.std_trace_m[i], st.error_outage_start = e;
    if (std::abs(t - 24.9) < 1e-6) st.std_outage_end = tr.std_trace_m[i], st.error_outage_end = e;
    if (std::abs(t - 29.9) < 1e-6) st.std_after = tr.std_trace_m[i];
  }
  st.rms_in_view = std::sqrt(sum2 / n);
  st.rms_recovered = std::sqrt(sum2_rec / n_rec);
  return st;
}

TEST(Navigation, DynamicVehicleAccuracyOutageAndRecovery) {
  RunOptions o;
  o.duration_s = 40.0;
  o.outage_start_s = 15.0;
  o.outage_end_s = 25.0;
  o.known_acceleration = false;  // the filter does not know the forces
  double sum2_in_view = 0.0, max_outage = 0.0, growth = 0.0, sum_nees = 0.0;
  const int kRuns = 4;
  for (int run = 0; run < kRuns; ++run) {
    Scenario s = NavScenario(500 + run);
    s.sensors.dvl.dropout_probability = 0.1;
    const double mass = s.vehicle.mass_kg + s.vehicle.added_mass_kg.x();
    const Trace tr = RunWorld(s, o, mass);
    ASSERT_GE(tr.first_detection_tick, 0);
    const OutageStats st = Summarise(tr);
    std::printf(
        "run %d: RMS in view %.4f m, outage max %.4f m (from %.4f to %.4f), std %.4f -> "
        "%.4f -> %.4f m, recovered RMS %.4f m, lost at %.1f s, regained at %.1f s, "
        "mean NEES %.2f\n",
        run, st.rms_in_view, st.max_outage, st.error_outage_start, st.error_outage_end,
        st.std_before, st.std_outage_end, st.std_after, st.rms_recovered, tr.lost_at_s,
        tr.regained_at_s, Mean(tr.nees_p));
    EXPECT_LE(st.max_outage, 0.15);
    EXPECT_GT(st.std_outage_end, 2.0 * st.std_before) << "uncertainty grows without the panel";
    EXPECT_LT(st.std_after, 1.5 * st.std_before) << "and shrinks once it is seen again";
    EXPECT_LE(st.rms_recovered, 0.03);
    EXPECT_EQ(tr.lost_events, 1);
    EXPECT_EQ(tr.regained_events, 1);
    EXPECT_NEAR(tr.lost_at_s, 15.0 + 0.1 * (s.navigation.lost_after_missed_ticks - 1), 1e-9);
    EXPECT_NEAR(tr.regained_at_s, 25.0, 1e-9);
    sum2_in_view += st.rms_in_view * st.rms_in_view;
    max_outage = std::max(max_outage, st.max_outage);
    growth += (st.error_outage_end - st.error_outage_start) / kRuns;
    sum_nees += Mean(tr.nees_p) / kRuns;
  }
  const double rms = std::sqrt(sum2_in_view / kRuns);
  std::printf(
      "dynamic: position RMS in view %.4f m, max during the 10 s outage %.4f m, mean "
      "error growth over the outage %.4f m, mean NEES %.2f (3 dof)\n",
      rms, max_outage, growth, sum_nees);
  EXPECT_LE(rms, 0.03);
}

}  // namespace
}  // namespace valvesim

namespace valvesim {
namespace {

// A 0.25 s, 240 N sideways push (60 N s: about 0.4 m/s on 147 kg) at t = 10 s. The DVL sees
// a velocity the constant-velocity model cannot explain; re-acquisition must take it in.
TEST(Navigation, RecoversFromAnUnforeseenPush) {
  RunOptions o;
  o.duration_s = 20.0;
  o.known_acceleration = false;
  o.push_start_s = 10.0;
  o.push_duration_s = 0.25;
  o.push_force_W_N = Vec3(0.0, 240.0, 0.0);
  const auto max_error_after = [](const Trace& tr, double from_s, double to_s) {
    double m = 0.0;
    for (std::size_t i = 0; i < tr.t_s.size(); ++i)
      if (tr.t_s[i] >= from_s && tr.t_s[i] < to_s) m = std::max(m, tr.error_m[i]);
    return m;
  };
  Scenario s = NavScenario(900);
  const double mass = s.vehicle.mass_kg + s.vehicle.added_mass_kg.x();
  const Trace tr = RunWorld(s, o, mass);
  const double during = max_error_after(tr, 10.0, 13.0), after = max_error_after(tr, 13.0, 20.0);
  s.navigation.dvl_reacquire_after_rejections = 0;  // a pure gate, for comparison
  s.navigation.detection_reacquire_after_rejections = 0;
  const Trace gated = RunWorld(s, o, mass);
  const double gated_after = max_error_after(gated, 13.0, 20.0);
  std::printf(
      "push: max error %.4f m in the 3 s after it, %.4f m later (%d re-acquisitions); "
      "a pure gate: %.4f m later\n",
      during, after, tr.reacquired, gated_after);
  EXPECT_GE(tr.reacquired, 1);
  EXPECT_LE(during, 0.15);
  EXPECT_LE(after, 0.03);
  EXPECT_GT(gated_after, 3.0 * after) << "without re-acquisition the push is never taken in";
}

}  // namespace
}  // namespace valvesim
