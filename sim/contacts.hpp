#pragma once
// Private to sim/world*: contact bookkeeping after each Bullet step. For every pair (moving
// part: vehicle or an arm link; fixed part: the panel or a valve) it sums the normal impulses
// of the pair's contact points in the step. A pair whose step impulse exceeds
// contacts.event_impulse_Ns starts a "contact" event (parts, impulse); once it has stayed
// below for kContactQuiet_s (so that a bouncing or chattering contact is one episode),
// "contact_end" reports the peak and the duration. The largest step impulse of the run is
// ContactStats::max_impulse_Ns (the summary's max_contact_impulse_Ns).
#include <string>
#include <vector>

#include "sim/bullet_world.hpp"
#include "sim/run_observer.hpp"
#include "sim/world.hpp"

namespace valvesim {

inline constexpr double kContactQuiet_s = 0.1;

/// Name of a body part for events ("vehicle", "arm_wrist", "panel", "valve_2", ...).
std::string BodyPartName(int part);

class ContactMonitor {
 public:
  ContactMonitor(double event_impulse_Ns, int num_valves);

  /// Reads the manifolds of the step that ended at t_s.
  void Scan(btCollisionDispatcher* dispatcher, double t_s, std::vector<Event>* events);
  const ContactStats& stats() const { return stats_; }

 private:
  int Index(int robot_part, int fixed_slot) const { return robot_part * num_fixed_ + fixed_slot; }
  void UpdatePair(int robot_part, int fixed_slot, double t_s, std::vector<Event>* events);

  double threshold_Ns_;
  int num_fixed_;  // panel + valves
  std::vector<double> step_impulse_Ns_;
  std::vector<double> peak_Ns_;
  std::vector<double> start_s_;
  std::vector<double> last_above_s_;
  std::vector<char> active_;
  ContactStats stats_;
};

}  // namespace valvesim
