#pragma once
// Field metadata for the scenario's plain structs. A struct describes its
// fields once, in a member template
//
//   template <class Archive> void Serialize(Archive* a) {
//     a->Visit("mass_kg", &mass_kg, {.doc = "dry mass", .min = 0.0, .exclusive_min = true});
//   }
//
// and every reader of the format (the strict JSON loader, the resolved-scenario
// writer, the JSON Schema generator, all in scenarios/) walks that one list, so
// the format, its defaults and its documentation cannot drift apart.
// Nothing here knows about JSON.
#include <optional>
#include <string>
#include <vector>

namespace valvesim {

struct FieldInfo {
  const char* doc = "";               // one line: what the field is, frame and unit
  std::optional<double> min{};        // numeric lower bound (inclusive unless exclusive_min)
  std::optional<double> max{};        // numeric upper bound (inclusive unless exclusive_max)
  bool exclusive_min = false;
  bool exclusive_max = false;
  std::vector<std::string> one_of{};  // for strings: the accepted values
  bool is_path = false;               // a file path, resolved relative to the scenario file
  bool fixed_size = false;            // for std::vector<double>: the default's size is required
};

}  // namespace valvesim
