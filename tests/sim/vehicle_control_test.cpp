// The velocity PID and the station keeping closing the loop through allocation and the
// simulated vehicle (true state fed back).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/velocity_controller.hpp"
#include "physics_test_support.hpp"
#include "sim/world.hpp"

namespace valvesim {
namespace {

BodyVelocity Measured(const VehicleState& v) {
  const Vec3 vb = v.v_WB_B();
  return BodyVelocity(vb.x(), vb.y(), vb.z(), v.w_WB_B().z());
}

// Steps the world, running the controllers every `period` steps (20 Hz at 1 ms).
template <class Command>
void Loop(World* w, VelocityController* vc, double seconds, Command command) {
  const double dt = 0.001;
  const int period = 50;
  const auto n = static_cast<int>(std::llround(seconds / dt));
  for (int i = 0; i < n; ++i) {
    if (i % period == 0) {
      const VehicleState v = w->vehicle();
      w->RequestBodyWrench(vc->Update(command(v), Measured(v), period * dt));
    }
    w->Step();
  }
}

TEST(VehicleControl, VelocityPidHoldsTheCommandedSurge) {
  const Scenario s = testing::OpenWaterScenario();
  World w(s);
  VelocityController vc(s.vehicle_control.velocity, s.vehicle);
  const BodyVelocity cmd(0.3, 0.0, 0.0, 0.0);
  Loop(&w, &vc, 20.0, [&](const VehicleState&) { return cmd; });
  const BodyVelocity nu = Measured(w.vehicle());
  std::printf("[ measured ] velocity PID at 20 s: u %.4f v %.4f w %.4f r %.4f\n", nu[0], nu[1],
              nu[2], nu[3]);
  EXPECT_NEAR(nu[0], 0.3, 0.005);
  EXPECT_NEAR(nu[1], 0.0, 0.005);
  EXPECT_NEAR(nu[2], 0.0, 0.005);
  EXPECT_NEAR(nu[3], 0.0, 0.005);
}

TEST(VehicleControl, StationKeepingRecoversFromASwayPush) {
  Scenario s = testing::OpenWaterScenario();
  PushParams push;
  push.start_s = 1.0;
  push.duration_s = 2.0;
  push.force_N = Vec3(0.0, 80.0, 0.0);
  push.frame = "body";
  s.perturbations.push_back(push);
  World w(s);
  VelocityController vc(s.vehicle_control.velocity, s.vehicle);
  const StationKeepingController sk(s.vehicle_control.station_keeping);
  const Vec3 hold = w.vehicle().X_WB.translation();
  double worst = 0.0;
  Loop(&w, &vc, 40.0, [&](const VehicleState& v) {
    worst = std::max(worst, (v.X_WB.translation() - hold).norm());
    return sk.Update(v.X_WB, hold, 0.0);
  });
  const double final_error = (w.vehicle().X_WB.translation() - hold).norm();
  std::printf("[ measured ] station keeping: excursion %.3f m, error after 40 s %.4f m\n", worst,
              final_error);
  EXPECT_GT(worst, 0.05);  // the push did move the vehicle
  EXPECT_LT(final_error, 0.01);
  EXPECT_LT(std::abs(RpyFromRotation(w.vehicle().X_WB.linear()).z()), 0.01);
}

}  // namespace
}  // namespace valvesim
