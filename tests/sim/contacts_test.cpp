// Collisions of the robot with the panel: the vehicle cannot pass through it, and hard contacts
// are events and metrics.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "physics_test_support.hpp"
#include "sim/world.hpp"

namespace valvesim {
namespace {

using testing::EventField;
using testing::EventsOfType;

TEST(Contacts, DrivingIntoThePanelStopsTheRobotWithContactEvents) {
  Scenario s;             // panel face 1.27 m ahead of the B origin, arm in its ready pose
  s.panel.width_m = 3.0;  // a wall: the vehicle cannot slide around it
  s.panel.height_m = 3.0;
  PushParams push;
  push.start_s = 0.0;
  push.duration_s = 6.0;
  push.force_N = Vec3(120.0, 0.0, 0.0);  // toward the panel (it faces north)
  push.frame = "world";
  s.perturbations.push_back(push);
  World w(s);
  EXPECT_EQ(w.contact_stats().max_impulse_Ns, 0.0);
  const double face_x = s.panel.position_W_m.x();
  // The hull capsules' segment ends (B): a capsule of radius r penetrates the face when such an
  // end comes closer than r to it.
  const VehicleParams& v = s.vehicle;
  const double half = v.hull_length_m / 2 - v.hull_radius_m;
  std::vector<Vec3> ends_B;
  for (const Vec3& c :
       {Vec3(0, -v.hull_lateral_m, -v.hull_vertical_m),
        Vec3(0, v.hull_lateral_m, -v.hull_vertical_m), Vec3(0, 0, v.hull_vertical_m)}) {
    ends_B.push_back(c + Vec3(half, 0, 0));
    ends_B.push_back(c - Vec3(half, 0, 0));
  }
  double closest = 1e9;  // smallest gap between a hull surface and the face
  double max_x = -1e9;
  for (int i = 0; i < 9000; ++i) {
    w.Step();
    const Pose3 X_WB = w.vehicle().X_WB;
    max_x = std::max(max_x, X_WB.translation().x());
    for (const Vec3& e : ends_B)
      closest = std::min(closest, face_x - (X_WB * e).x() - v.hull_radius_m);
  }
  std::vector<Event> events;
  w.DrainEvents(&events);
  const auto contacts = EventsOfType(events, "contact");
  const ContactStats& stats = w.contact_stats();
  std::printf(
      "[ measured ] into the panel: %zu contact events, max impulse %.3f N s, hull gap to the face "
      "%.4f m\n",
      contacts.size(), stats.max_impulse_Ns, closest);
  ASSERT_FALSE(contacts.empty());
  EXPECT_EQ(EventField<std::string>(contacts[0], "with"), "panel");
  EXPECT_GT(stats.max_impulse_Ns, s.contacts.event_impulse_Ns);
  EXPECT_GT(EventField<double>(contacts[0], "impulse_Ns"), s.contacts.event_impulse_Ns);
  // The vehicle reached the face (the arm, hit first, folded and turned it) but its hulls did
  // not sink into it.
  EXPECT_LT(closest, 0.01);
  EXPECT_GT(closest, -0.01);
  EXPECT_LT(max_x, face_x);
  // Pushed away afterwards, the contact ends.
  EXPECT_FALSE(EventsOfType(events, "contact_end").empty());
}

TEST(Contacts, NoContactInOpenWater) {
  const Scenario s = testing::OpenWaterScenario();
  World w(s);
  testing::RunFor(&w, 1.0, s.sim.physics_dt_s);
  EXPECT_EQ(w.contact_stats().max_impulse_Ns, 0.0);
  EXPECT_EQ(w.contact_stats().pairs_in_contact, 0);
}

}  // namespace
}  // namespace valvesim
