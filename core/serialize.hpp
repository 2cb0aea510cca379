#pragma once
// Field metadata and consistency rules for the scenario's plain structs. A struct describes its
// fields once, in a member template, and states the rules that relate them right after:
//
//   template <class Archive> void Serialize(Archive* a) {
//     a->Visit("min_m", &min_m, {.doc = "lower bound, m", .min = 0.0});
//     a->Visit("max_m", &max_m, {.doc = "upper bound, m", .min = 0.0});
//     a->Check(min_m <= max_m, "max_m", "max_m >= min_m", [&] { return Got(max_m, min_m); });
//   }
//
// Every reader of the format (the strict JSON loader, the resolved-scenario writer, the JSON
// Schema generator, all in scenarios/; the in-memory checker below) walks that one list, so the
// format, its defaults, its limits, its rules and its documentation cannot drift apart.
//   Visit(name, &field, info)   a field; info gives its documentation and bounds;
//   Check(holds, field, rule, got)
//                               a rule over fields already visited (or, at the scenario level,
//                               over whole sections): `field` is the path, relative to the
//                               struct, the problem is reported at ("max_m", "valves/2/x");
//                               `rule` says what must hold, without values (it is also the
//                               schema's documentation of the rule); `got()` is called only
//                               when the rule fails and says what was found (when it says
//                               nothing, `rule` is taken as the whole message: checks whose
//                               own messages say both, such as DmpParamIssues).
// A loader reads every field, then evaluates the rules on what it read (a field that failed to
// load keeps its default), so a user sees every problem of a file at once.
// Nothing here knows about JSON.
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace valvesim {

/// Every number without an explicit bound is limited to +-kDefaultMagnitude: no input then
/// overflows the physics, the renderer or the outputs (a value of 1e300 squares to infinity).
/// Fields that need more say so with their own min/max.
inline constexpr double kDefaultMagnitude = 1e6;

struct FieldInfo {
  const char* doc = "";         // one line: what the field is, frame and unit
  std::optional<double> min{};  // numeric lower bound (inclusive unless exclusive_min)
  std::optional<double> max{};  // numeric upper bound (inclusive unless exclusive_max)
  bool exclusive_min = false;
  bool exclusive_max = false;
  std::vector<std::string> one_of{};  // for strings: the accepted values
  bool is_path = false;               // a file path, resolved relative to the scenario file
  bool fixed_size = false;            // for std::vector<double>: the default's size is required
  std::optional<std::size_t> max_items{};  // for arrays: the most elements accepted

  /// The bounds every reader applies: the explicit ones, else +-kDefaultMagnitude.
  double lower() const { return min.value_or(-kDefaultMagnitude); }
  double upper() const { return max.value_or(kDefaultMagnitude); }
  bool lower_exclusive() const { return min && exclusive_min; }
  bool upper_exclusive() const { return max && exclusive_max; }
  /// True when v is finite and within the bounds.
  bool Accepts(double v) const {
    if (!std::isfinite(v)) return false;
    if (lower_exclusive() ? v <= lower() : v < lower()) return false;
    return upper_exclusive() ? v < upper() : v <= upper();
  }
};

/// Shortest round-trip-ish text of a number for messages ("0.03", "1e+06").
inline std::string FormatNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

/// The parts appended into one string (text for messages).
template <class... T>
std::string Cat(const T&... parts) {
  std::string s;
  ((s += parts), ...);
  return s;
}

/// "[1, 2, 3]" for a message.
template <class V>
std::string VectorText(const V& v) {
  std::string s = "[";
  for (int i = 0; i < static_cast<int>(v.size()); ++i) {
    if (i > 0) s += ", ";
    s += FormatNumber(v[i]);
  }
  s += "]";
  return s;
}

/// "a = 1 < b = 2"-style text for a failed rule's `got`.
inline std::string Got(const char* a_name, double a, const char* relation, const char* b_name,
                       double b) {
  return Cat(a_name, " = ", FormatNumber(a), " ", relation, " ", b_name, " = ", FormatNumber(b));
}

/// The message of a failed rule: "expected <rule>, got <got>" (or `rule` alone, see above).
inline std::string RuleMessage(const std::string& rule, const std::string& got) {
  return got.empty() ? rule : "expected " + rule + ", got " + got;
}

/// A violated bound or rule found by FieldChecker: where (JSON pointer) and what.
struct FieldIssue {
  std::string path;     // e.g. "/pilot/speed_max_m_s"
  std::string message;  // "expected ..., got ..."
};

/// An archive that checks a struct built in memory against its own field list: every bound
/// of every numeric field, every one_of, every rule. The loader checks the same things on the
/// JSON it reads (scenarios/json_archive.hpp); this serves structs built in code.
class FieldChecker {
 public:
  template <class T>
  static std::vector<FieldIssue> Check(T& value) {
    FieldChecker c;
    value.Serialize(&c);
    return std::move(c.issues_);
  }

  template <class T>
  void Visit(const char* name, T* value, const FieldInfo& info) {
    const std::string saved = path_;
    path_ += std::string("/") + name;
    Field(value, info);
    path_ = saved;
  }

  template <class F>
  void Check(bool holds, const std::string& field, const std::string& rule, F&& got) {
    if (holds) return;
    const std::string what = got();
    issues_.push_back({path_ + "/" + field, RuleMessage(rule, what)});
  }

 private:
  void Number(double v, const FieldInfo& info) {
    if (info.Accepts(v)) return;
    issues_.push_back({path_, "expected a number within the field's bounds [" +
                                  FormatNumber(info.lower()) + ", " + FormatNumber(info.upper()) +
                                  "], got " + FormatNumber(v)});
  }
  void Field(double* v, const FieldInfo& info) { Number(*v, info); }
  void Field(int* v, const FieldInfo& info) { Number(*v, info); }
  void Field(std::uint64_t*, const FieldInfo&) {}
  void Field(bool*, const FieldInfo&) {}
  void Field(std::string* v, const FieldInfo& info) {
    if (info.one_of.empty()) return;
    std::string options;
    for (const auto& o : info.one_of) {
      if (*v == o) return;
      options += (options.empty() ? "\"" : ", \"") + o + "\"";
    }
    issues_.push_back({path_, "expected one of " + options + ", got \"" + *v + "\""});
  }
  void Field(std::vector<std::string>* v, const FieldInfo& info) {
    if (info.max_items && v->size() > *info.max_items) TooMany(v->size(), info);
  }
  void Field(std::vector<double>* v, const FieldInfo& info) {
    if (info.max_items && v->size() > *info.max_items) TooMany(v->size(), info);
    const std::string saved = path_;
    for (std::size_t i = 0; i < v->size(); ++i) {
      path_ = saved + "/" + std::to_string(i);
      Number((*v)[i], info);
    }
    path_ = saved;
  }
  template <class T>
  requires requires(T t) {
    t.size();
    t[0];
  }
  void Field(T* v, const FieldInfo& info) {  // Eigen vectors
    const std::string saved = path_;
    for (int i = 0; i < static_cast<int>(v->size()); ++i) {
      path_ = saved + "/" + std::to_string(i);
      Number((*v)[i], info);
    }
    path_ = saved;
  }
  template <class T>
  requires requires(T t, FieldChecker* c) { t.Serialize(c); }
  void Field(T* v, const FieldInfo&) { v->Serialize(this); }
  template <class T>
  requires requires(T t, FieldChecker* c) { t.Serialize(c); }
  void Field(std::vector<T>* v, const FieldInfo& info) {
    if (info.max_items && v->size() > *info.max_items) TooMany(v->size(), info);
    const std::string saved = path_;
    for (std::size_t i = 0; i < v->size(); ++i) {
      path_ = saved + "/" + std::to_string(i);
      (*v)[i].Serialize(this);
    }
    path_ = saved;
  }
  void TooMany(std::size_t n, const FieldInfo& info) {
    issues_.push_back({path_, "expected at most " + std::to_string(*info.max_items) +
                                  " entries, got " + std::to_string(n)});
  }

  std::string path_;
  std::vector<FieldIssue> issues_;
};

}  // namespace valvesim
