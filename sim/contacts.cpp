#include "sim/contacts.hpp"

#include <algorithm>

namespace valvesim {

std::string BodyPartName(int part) {
  switch (part) {
    case kVehiclePart:
      return "vehicle";
    case kArmSlewPart:
      return "arm_slew";
    case kArmUpperPart:
      return "arm_upper";
    case kArmForearmPart:
      return "arm_forearm";
    case kArmWristPart:
      return "arm_wrist";
    case kPanelPart:
      return "panel";
    default:
      break;
  }
  if (part > kPanelPart) return "valve_" + std::to_string(part - kPanelPart - 1);
  return "part_" + std::to_string(part);
}

ContactMonitor::ContactMonitor(double event_impulse_Ns, int num_valves)
    : threshold_Ns_(event_impulse_Ns), num_fixed_(1 + num_valves) {
  const auto n = static_cast<std::size_t>(kNumRobotParts) * static_cast<std::size_t>(num_fixed_);
  step_impulse_Ns_.assign(n, 0.0);
  peak_Ns_.assign(n, 0.0);
  start_s_.assign(n, 0.0);
  last_above_s_.assign(n, 0.0);
  active_.assign(n, 0);
}

void ContactMonitor::Scan(btCollisionDispatcher* dispatcher, double t_s,
                          std::vector<Event>* events) {
  std::fill(step_impulse_Ns_.begin(), step_impulse_Ns_.end(), 0.0);
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
    int a = m->getBody0()->getUserIndex();
    int b = m->getBody1()->getUserIndex();
    if (a >= kPanelPart) std::swap(a, b);
    if (a < 0 || a >= kNumRobotParts || b < kPanelPart || b - kPanelPart >= num_fixed_) continue;
    double impulse = 0.0;
    for (int j = 0; j < m->getNumContacts(); ++j)
      impulse += m->getContactPoint(j).getAppliedImpulse();
    step_impulse_Ns_[static_cast<std::size_t>(Index(a, b - kPanelPart))] += impulse;
  }
  stats_.last_step_max_impulse_Ns = 0.0;
  stats_.pairs_in_contact = 0;
  for (int a = 0; a < kNumRobotParts; ++a) {
    for (int f = 0; f < num_fixed_; ++f) UpdatePair(a, f, t_s, events);
  }
  stats_.max_impulse_Ns = std::max(stats_.max_impulse_Ns, stats_.last_step_max_impulse_Ns);
}

void ContactMonitor::UpdatePair(int a, int f, double t_s, std::vector<Event>* events) {
  const auto k = static_cast<std::size_t>(Index(a, f));
  const double j = step_impulse_Ns_[k];
  if (j > 0.0) ++stats_.pairs_in_contact;
  stats_.last_step_max_impulse_Ns = std::max(stats_.last_step_max_impulse_Ns, j);
  if (j > threshold_Ns_) {
    last_above_s_[k] = t_s;
    if (!active_[k]) {
      active_[k] = 1;
      peak_Ns_[k] = j;
      start_s_[k] = t_s;
      ++stats_.events;
      events->push_back(
          {t_s,
           "contact",
           {{"part", BodyPartName(a)}, {"with", BodyPartName(kPanelPart + f)}, {"impulse_Ns", j}}});
    }
    peak_Ns_[k] = std::max(peak_Ns_[k], j);
  } else if (active_[k] && t_s - last_above_s_[k] >= kContactQuiet_s) {
    active_[k] = 0;
    events->push_back({t_s,
                       "contact_end",
                       {{"part", BodyPartName(a)},
                        {"with", BodyPartName(kPanelPart + f)},
                        {"peak_impulse_Ns", peak_Ns_[k]},
                        {"duration_s", last_above_s_[k] - start_s_[k]}}});
  }
}

}  // namespace valvesim
