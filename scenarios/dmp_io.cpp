#include "scenarios/dmp_io.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "scenarios/demonstration_io.hpp"
#include "scenarios/scenario_io.hpp"

namespace valvesim {
namespace {

constexpr std::size_t kMaxBasis = 1000;    // as DmpParamIssues bounds params/num_basis
constexpr std::size_t kMaxPoses = 100000;  // ... and params/num_samples
constexpr std::size_t kMaxDemos = 100000;

Json PoseJson(const Vec6& x) {
  Json a = Json::array();
  for (int i = 0; i < 6; ++i) a.push_back(x[i]);
  return a;
}

Json PosesJson(const std::vector<Vec6>& xs) {
  Json a = Json::array();
  for (const Vec6& x : xs) a.push_back(PoseJson(x));
  return a;
}

Json MatrixJson(const Mat6& m) {
  Json rows = Json::array();
  for (int r = 0; r < 6; ++r) rows.push_back(PoseJson(m.row(r).transpose()));
  return rows;
}

bool IsScalar(const Json& j) { return !j.is_array() && !j.is_object(); }

// Like dump(2), but an array of scalars stays on one line (a pose, a matrix row).
void Dump(const Json& j, int indent, std::string* out) {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  if (j.is_object() && !j.empty()) {
    *out += "{\n";
    bool first = true;
    for (const auto& item : j.items()) {
      *out += (first ? "" : ",\n") + pad + Json(item.key()).dump() + ": ";
      Dump(item.value(), indent + 2, out);
      first = false;
    }
    *out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "}";
  } else if (j.is_array() && !j.empty() && !std::all_of(j.begin(), j.end(), IsScalar)) {
    *out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      *out += (i == 0 ? "" : ",\n") + pad;
      Dump(j[i], indent + 2, out);
    }
    *out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "]";
  } else if (j.is_array()) {
    *out += "[";
    for (std::size_t i = 0; i < j.size(); ++i) *out += (i == 0 ? "" : ", ") + j[i].dump();
    *out += "]";
  } else {
    *out += j.dump();
  }
}

// Strict, collecting reader of the document's parts. Every method reports a problem with its
// JSON pointer and returns false.
class ModelReader {
 public:
  explicit ModelReader(std::vector<LoadError>* errors) : errors_(errors) {}

  void Error(const std::string& p, const std::string& message) { errors_->push_back({p, message}); }

  // `j` is an object holding every `required` key, optionally `optional` ones, nothing else.
  bool Object(const Json& j, const std::string& p, const std::vector<std::string>& required,
              const std::vector<std::string>& optional = {}) {
    if (!j.is_object()) {
      Error(p, "expected an object, got " + Describe(j));
      return false;
    }
    for (const auto& key : required) {
      if (!j.contains(key)) Error(p + "/" + key, "missing (a required key)");
    }
    std::vector<std::string> known = required;
    known.insert(known.end(), optional.begin(), optional.end());
    for (const auto& item : j.items()) {
      if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
      std::string msg = "unknown key \"" + item.key() + "\"";
      const std::string hint = ClosestName(item.key(), known);
      if (!hint.empty()) msg += " (did you mean \"" + hint + "\"?)";
      Error(p + "/" + item.key(), msg);
    }
    return true;
  }

  bool Number(const Json& j, const std::string& p, double* v) {
    if (!j.is_number() || !std::isfinite(j.get<double>())) {
      Error(p, "expected a finite number, got " + Describe(j));
      return false;
    }
    *v = j.get<double>();
    return true;
  }

  bool String(const Json& j, const std::string& p, std::string* v) {
    if (!j.is_string()) {
      Error(p, "expected a string, got " + Describe(j));
      return false;
    }
    *v = j.get<std::string>();
    return true;
  }

  bool Pose(const Json& j, const std::string& p, Vec6* v) {
    if (!j.is_array() || j.size() != 6) {
      Error(p, "expected an array of 6 numbers, got " + Describe(j));
      return false;
    }
    bool ok = true;
    for (int i = 0; i < 6; ++i)
      ok = Number(j[static_cast<std::size_t>(i)], p + "/" + std::to_string(i), &(*v)[i]) && ok;
    return ok;
  }

  bool Matrix(const Json& j, const std::string& p, Mat6* m) {
    if (!j.is_array() || j.size() != 6) {
      Error(p, "expected a 6x6 matrix as 6 rows of 6 numbers, got " + Describe(j));
      return false;
    }
    bool ok = true;
    for (int r = 0; r < 6; ++r) {
      Vec6 row;
      if (Pose(j[static_cast<std::size_t>(r)], p + "/" + std::to_string(r), &row)) {
        m->row(r) = row.transpose();
      } else {
        ok = false;
      }
    }
    if (ok &&
        ((*m - m->transpose()).norm() > 1e-9 * m->norm() || m->llt().info() != Eigen::Success)) {
      Error(p, "expected a symmetric positive definite stiffness matrix, got one that is not");
      ok = false;
    }
    return ok;
  }

  // An array of at most `max_size` elements, each read by `read(element, pointer, &out)`.
  template <class T, class F>
  bool Array(const Json& j, const std::string& p, std::vector<T>* out, F read,
             std::size_t max_size) {
    if (!j.is_array()) {
      Error(p, "expected an array, got " + Describe(j));
      return false;
    }
    if (j.size() > max_size) {
      Error(p, "expected at most " + std::to_string(max_size) + " entries, got " +
                   std::to_string(j.size()));
      return false;
    }
    std::vector<T> values(j.size());
    bool ok = true;
    for (std::size_t i = 0; i < j.size(); ++i) {
      ok = read(j[i], p + "/" + std::to_string(i), &values[i]) && ok;
    }
    if (ok) *out = std::move(values);
    return ok;
  }

  void Size(const std::string& p, std::size_t got, std::size_t expected, const char* why) {
    if (got != expected) {
      Error(p, "expected " + std::to_string(expected) + " entries (" + why + "), got " +
                   std::to_string(got));
    }
  }

 private:
  std::vector<LoadError>* errors_;
};

// DmpParams through the scenario archive, so the field list, ranges and options are the
// scenario's; wrapped so that the pointers read "/params/...".
struct ParamsHolder {
  DmpParams params;
  template <class A>
  void Serialize(A* a) {
    a->Visit("params", &params, {});
  }
};

// True when the parameters were read and are valid.
bool ReadParams(const Json& doc, ModelReader* r, std::vector<LoadError>* errors, DmpParams* out) {
  const Json& j = doc.at("params");
  if (!j.is_object()) {
    r->Error("/params", "expected an object, got " + Describe(j));
    return false;
  }
  const std::size_t before = errors->size();
  const Json all_params = JsonWriter::Write(DmpParams{});
  for (const auto& item : all_params.items()) {
    if (!j.contains(item.key())) r->Error("/params/" + item.key(), "missing (a required key)");
  }
  ParamsHolder holder;
  JsonReader reader("", errors);
  reader.Read(Json{{"params", j}}, &holder);
  if (errors->size() != before) return false;
  for (const auto& issue : DmpParamIssues(holder.params)) {
    r->Error("/params/" + issue.field, issue.message);
  }
  *out = holder.params;
  return errors->size() == before;
}

void ReadDemonstrations(const Json& j, ModelReader* r, DmpModel* m) {
  const std::string p = "/demonstrations";
  if (!r->Object(j, p, {"count", "origin", "durations_s", "sources"})) return;
  if (j.contains("origin")) r->String(j.at("origin"), p + "/origin", &m->demo_origin);
  if (!j.contains("count") || !j.contains("durations_s") || !j.contains("sources")) return;
  const Json& count = j.at("count");
  if (!count.is_number_integer() || count.get<std::int64_t>() < 0 ||
      count.get<std::int64_t>() > static_cast<std::int64_t>(kMaxDemos)) {
    r->Error(p + "/count", "expected an integer in [0, " + std::to_string(kMaxDemos) + "], got " +
                               Describe(count));
    return;
  }
  auto number = [r](const Json& e, const std::string& q, double* v) { return r->Number(e, q, v); };
  auto text = [r](const Json& e, const std::string& q, std::string* v) {
    return r->String(e, q, v);
  };
  const auto n = static_cast<std::size_t>(count.get<std::int64_t>());
  if (r->Array(j.at("durations_s"), p + "/durations_s", &m->demo_durations_s, number, kMaxDemos)) {
    r->Size(p + "/durations_s", m->demo_durations_s.size(), n, "demonstrations/count");
  }
  if (r->Array(j.at("sources"), p + "/sources", &m->demo_sources, text, kMaxDemos)) {
    r->Size(p + "/sources", m->demo_sources.size(), n, "demonstrations/count");
  }
}

void ReadBody(const Json& j, ModelReader* r, std::vector<LoadError>* errors, DmpModel* m) {
  const bool params_ok = j.contains("params") && ReadParams(j, r, errors, &m->params);
  auto pose = [r](const Json& e, const std::string& q, Vec6* v) { return r->Pose(e, q, v); };
  auto matrix = [r](const Json& e, const std::string& q, Mat6* v) { return r->Matrix(e, q, v); };
  auto number = [r](const Json& e, const std::string& q, double* v) { return r->Number(e, q, v); };
  const auto K = static_cast<std::size_t>(std::max(m->params.num_basis, 0));
  // Counts are checked against params/num_basis only when the parameters could be read.
  auto size = [&](const char* p, std::size_t got) {
    if (params_ok) r->Size(p, got, K, "params/num_basis");
  };
  if (j.contains("duration_s") && r->Number(j["duration_s"], "/duration_s", &m->duration_s) &&
      !(m->duration_s > 0.0)) {
    r->Error("/duration_s", "expected a number > 0, got " + Describe(j["duration_s"]));
  }
  if (j.contains("variance_s2") && r->Number(j["variance_s2"], "/variance_s2", &m->variance_s2) &&
      !(m->variance_s2 > 0.0)) {
    r->Error("/variance_s2", "expected a number > 0, got " + Describe(j["variance_s2"]));
  }
  if (j.contains("kv") && r->Number(j["kv"], "/kv", &m->kv) && m->kv < 0.0) {
    r->Error("/kv", "expected a number >= 0, got " + Describe(j["kv"]));
  }
  if (j.contains("centers_s") &&
      r->Array(j["centers_s"], "/centers_s", &m->centers_s, number, kMaxBasis)) {
    size("/centers_s", m->centers_s.size());
  }
  if (j.contains("attractors") &&
      r->Array(j["attractors"], "/attractors", &m->attractors, pose, kMaxBasis)) {
    size("/attractors", m->attractors.size());
  }
  if (j.contains("stiffness") &&
      r->Array(j["stiffness"], "/stiffness", &m->stiffness, matrix, kMaxBasis)) {
    size("/stiffness", m->stiffness.size());
  }
  if (j.contains("start")) r->Pose(j["start"], "/start", &m->start);
  if (j.contains("goal")) r->Pose(j["goal"], "/goal", &m->goal);
  if (j.contains("demonstrations")) ReadDemonstrations(j["demonstrations"], r, m);
  if (j.contains("mean_pose") &&
      r->Array(j["mean_pose"], "/mean_pose", &m->mean_pose, pose, kMaxPoses) &&
      m->mean_pose.size() < 2) {
    r->Error("/mean_pose", "expected at least 2 poses, got " + std::to_string(m->mean_pose.size()));
  }
}

}  // namespace

Json DmpModelToJson(const DmpModel& m, const std::string& comment) {
  Json j = Json::object();
  j["format"] = kDmpFormatName;
  j["version"] = kDmpFormatVersion;
  if (!comment.empty()) j["comment"] = comment;
  j["params"] = JsonWriter::Write(m.params);
  j["duration_s"] = m.duration_s;
  j["variance_s2"] = m.variance_s2;
  j["kv"] = m.kv;
  j["centers_s"] = m.centers_s;
  j["attractors"] = PosesJson(m.attractors);
  Json stiffness = Json::array();
  for (const Mat6& K : m.stiffness) stiffness.push_back(MatrixJson(K));
  j["stiffness"] = std::move(stiffness);
  j["start"] = PoseJson(m.start);
  j["goal"] = PoseJson(m.goal);
  j["demonstrations"] = {{"count", m.demo_durations_s.size()},
                         {"origin", m.demo_origin},
                         {"durations_s", m.demo_durations_s},
                         {"sources", m.demo_sources}};
  j["mean_pose"] = PosesJson(m.mean_pose);
  return j;
}

std::string DmpModelText(const DmpModel& model, const std::string& comment) {
  std::string text;
  Dump(DmpModelToJson(model, comment), 0, &text);
  return text + "\n";
}

DmpModel DmpModelFromJson(const Json& j, const std::string& source) {
  std::vector<LoadError> errors;
  ModelReader r(&errors);
  if (!j.is_object())
    throw ScenarioError(source, {{"", "expected a JSON object, got " + Describe(j)}});
  // A file of another kind or version: say so, and nothing else.
  const Json format = j.value("format", Json());
  if (format != kDmpFormatName) {
    throw ScenarioError(
        source, {{"/format", std::string("expected \"") + kDmpFormatName +
                                 "\" (a valvesim DMP model), got " +
                                 (j.contains("format") ? Describe(format) : "no format key")}});
  }
  const Json version = j.value("version", Json());
  if (!version.is_number_integer() || version.get<std::int64_t>() != kDmpFormatVersion) {
    const bool older = version.is_number_integer() && version.get<std::int64_t>() >= 1 &&
                       version.get<std::int64_t>() < kDmpFormatVersion;
    throw ScenarioError(
        source, {{"/version", "expected " + std::to_string(kDmpFormatVersion) +
                                  " (the version this build reads), got " + Describe(version) +
                                  (older ? " (a model of an older valvesim: learn it again with "
                                           "valvesim learn)"
                                         : "")}});
  }
  r.Object(j, "",
           {"format", "version", "params", "duration_s", "variance_s2", "kv", "centers_s",
            "attractors", "stiffness", "start", "goal", "demonstrations", "mean_pose"},
           {"comment"});
  DmpModel m;
  if (j.contains("comment")) {
    std::string comment;
    r.String(j["comment"], "/comment", &comment);
  }
  ReadBody(j, &r, &errors, &m);
  if (errors.empty()) {
    std::string field;
    const std::string problem = DmpModelProblem(m, &field);
    if (!problem.empty()) errors.push_back({"/" + field, "inconsistent model: " + problem});
  }
  if (!errors.empty()) throw ScenarioError(source, std::move(errors));
  return m;
}

Json DmpReportToJson(const DmpModel& model, const DmpReport& r) {
  static const char* const kColumns[6] = {"x_VE_V_m",    "y_VE_V_m",     "z_VE_V_m",
                                          "roll_VE_rad", "pitch_VE_rad", "yaw_VE_rad"};
  Json fit = Json::object();
  for (std::size_t a = 0; a < 6; ++a) fit[kColumns[a]] = r.fit_rms[a];
  const std::string problem = DmpReportProblem(model, r);
  Json j = Json::object();
  j["format"] = "valvesim-dmp-report";
  j["version"] = 1;
  j["verdict"] = problem.empty() ? "ok" : problem;
  j["duration_s"] = model.duration_s;
  j["orientation"] = model.params.orientation;
  j["stiffness"] = model.params.stiffness;
  j["dt_s"] = r.dt_s;
  j["size_m"] = r.size_m;
  j["size_deg"] = r.size_deg;
  j["fit_rms"] = std::move(fit);
  j["fit_rms_m"] = r.fit_rms_m;
  j["fit_max_m"] = r.fit_max_m;
  j["fit_rms_deg"] = r.fit_rms_deg;
  j["fit_max_deg"] = r.fit_max_deg;
  j["end_error_m"] = r.end_error_m;
  j["end_error_deg"] = r.end_error_deg;
  j["end_speed_m_s"] = r.end_speed_m_s;
  j["condition_number"] = r.condition_number;
  j["max_attractor_distance_m"] = r.max_attractor_distance_m;
  j["max_attractor_distance_deg"] = r.max_attractor_distance_deg;
  j["rollout_duration_s"] = 2.0 * model.duration_s;
  j["post_end_deviation_m"] = r.post_end_deviation_m;
  j["post_end_deviation_deg"] = r.post_end_deviation_deg;
  j["post_end_worst_t_s"] = r.post_end_worst_t_s;
  return j;
}

std::filesystem::path DmpReportPath(const std::filesystem::path& model_file) {
  std::filesystem::path p = model_file;
  return p.replace_extension(".report.json");
}

void SaveDmpModel(const std::filesystem::path& file, const DmpModel& model,
                  const std::string& comment) {
  WriteTextFileAtomic(file, DmpModelText(model, comment));
}

DmpModel LoadDmpModel(const std::filesystem::path& file) {
  const std::string text = ReadTextFile(file);
  std::vector<LoadError> errors;  // strict: also 1e999, duplicate keys, excessive nesting
  const std::optional<Json> j = ParseJsonStrict(text, &errors);
  if (!j) throw ScenarioError(file.string(), std::move(errors));
  return DmpModelFromJson(*j, file.string());
}

}  // namespace valvesim
