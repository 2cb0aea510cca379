#pragma once
// Helpers for the physics tests: scenarios built in C++ and stepping a World.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "sim/world.hpp"

namespace valvesim::testing {

/// Default scenario (Girona500 + ECA 5E, trimmed, neutral) with the panel moved far away so
/// that nothing touches it.
inline Scenario OpenWaterScenario() {
  Scenario s;
  s.panel.position_W_m = Vec3(50.0, 0.0, 5.0);
  return s;
}

/// Steps the world for `seconds` of simulated time.
inline void RunFor(World* world, double seconds, double dt_s) {
  const auto n = static_cast<std::int64_t>(std::llround(seconds / dt_s));
  for (std::int64_t i = 0; i < n; ++i) world->Step();
}

/// Events of a type drained from the world so far (appends to `all` as well).
inline std::vector<Event> EventsOfType(const std::vector<Event>& all, const std::string& type) {
  std::vector<Event> out;
  for (const Event& e : all) {
    if (e.type == type) out.push_back(e);
  }
  return out;
}

/// The value of an event field, or a default when absent / of another type.
template <class T>
T EventField(const Event& e, const std::string& key, T fallback = T{}) {
  for (const auto& [k, v] : e.data) {
    if (k == key && std::holds_alternative<T>(v)) return std::get<T>(v);
  }
  return fallback;
}

}  // namespace valvesim::testing
