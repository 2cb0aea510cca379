#include "scenarios/scenario_io.hpp"

#include <fstream>
#include <sstream>

namespace valvesim {
namespace {

namespace fs = std::filesystem;

std::string JoinErrors(const std::string& source, const std::vector<LoadError>& errors) {
  std::string text;
  for (const auto& e : errors) {
    if (!text.empty()) text += "\n";
    text += source + ": " + (e.pointer.empty() ? "" : e.pointer + ": ") + e.message;
  }
  return text;
}

// Resolves path fields still holding their (relative) defaults against the data folder and
// checks that every referenced file exists.
class PathResolver {
 public:
  PathResolver(fs::path data_dir, std::vector<LoadError>* errors)
      : data_dir_(std::move(data_dir)), errors_(errors) {}

  template <class T>
  void Visit(const char* name, T* value, const FieldInfo& info) {
    const std::string saved = path_;
    path_ += std::string("/") + name;
    Handle(value, info);
    path_ = saved;
  }

 private:
  void Resolve(std::string* s) {
    if (s->empty()) return;
    fs::path p(*s);
    if (p.is_relative()) p = (data_dir_ / p).lexically_normal();
    if (!fs::is_regular_file(p)) errors_->push_back({path_, "file not found: " + p.string()});
    *s = p.string();
  }
  void Handle(std::string* s, const FieldInfo& info) {
    if (info.is_path) Resolve(s);
  }
  void Handle(std::vector<std::string>* v, const FieldInfo& info) {
    if (!info.is_path) return;
    for (auto& s : *v) Resolve(&s);
  }
  template <class T>
  void Handle(T* v, const FieldInfo&) {
    if constexpr (Serializable<T, PathResolver>) v->Serialize(this);
  }
  template <class T>
  void Handle(std::vector<T>* v, const FieldInfo&) {
    if constexpr (Serializable<T, PathResolver>) {
      const std::string saved = path_;
      for (std::size_t i = 0; i < v->size(); ++i) {
        path_ = saved + "/" + std::to_string(i);
        (*v)[i].Serialize(this);
      }
      path_ = saved;
    }
  }

  fs::path data_dir_;
  std::vector<LoadError>* errors_;
  std::string path_;
};

Json ParseJson(const std::string& text, const std::string& source) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line 3, ...".
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw ScenarioError(source, {{"", "invalid JSON: " + what.substr(pos == std::string::npos ? 0 : pos + 2)}});
  }
}

Scenario ReadStrict(const Json& j, const std::string& source, const fs::path& base_dir,
                    const fs::path& data_dir) {
  std::vector<LoadError> errors;
  Scenario s;
  JsonReader reader(base_dir, &errors);
  reader.Read(j, &s);
  PathResolver resolver(data_dir, &errors);
  s.Serialize(&resolver);
  // Cross-field checks run even after field errors: a rejected field keeps its default, so
  // the remaining constraints are still meaningful and the user sees every problem at once.
  for (auto& issue : ValidateScenario(s)) errors.push_back({issue.path, issue.message});
  if (!errors.empty()) throw ScenarioError(source, std::move(errors));
  return s;
}

void ApplyOverride(Json* resolved, const std::string& assignment) {
  const std::string source = "--set " + assignment;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError(source, {{"", "expected path=value, e.g. vehicle/mass_kg=100"}});
  }
  std::string pointer = assignment.substr(0, eq);
  if (pointer.front() != '/') pointer = "/" + pointer;
  const std::string text = assignment.substr(eq + 1);
  Json value;
  try {
    value = Json::parse(text);
  } catch (const Json::parse_error&) {
    value = text;  // a bare word is a string: --set camera/mode=model
  }
  Json::json_pointer ptr;
  try {
    ptr = Json::json_pointer(pointer);
  } catch (const Json::exception&) {
    throw ScenarioError(source, {{pointer, "not a valid JSON pointer"}});
  }
  if (!resolved->contains(ptr)) {
    throw ScenarioError(source, {{pointer, "no such field in the scenario"}});
  }
  (*resolved)[ptr] = std::move(value);
}

}  // namespace

ScenarioError::ScenarioError(std::string source, std::vector<LoadError> errors)
    : std::runtime_error(JoinErrors(source, errors)),
      source_(std::move(source)),
      errors_(std::move(errors)) {}

std::string ReadTextFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in || fs::is_directory(file)) {
    throw ScenarioError(file.string(), {{"", "cannot read the file (missing or not readable)"}});
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Scenario LoadScenarioJson(const Json& j, const std::string& source, const fs::path& base_dir,
                          const LoadOptions& options) {
  Scenario s = ReadStrict(j, source, base_dir, options.data_dir);
  if (!options.overrides.empty()) {
    Json resolved = ScenarioToJson(s);
    for (const auto& o : options.overrides) ApplyOverride(&resolved, o);
    s = ReadStrict(resolved, source + " (with --set)", base_dir, options.data_dir);
  }
  if (options.override_seed) s.seed = options.seed;
  return s;
}

Scenario LoadScenarioFile(const fs::path& file, const LoadOptions& options) {
  const std::string text = ReadTextFile(file);
  const Json j = ParseJson(text, file.string());
  // Relative paths in the file are relative to its folder, wherever the process runs.
  return LoadScenarioJson(j, file.string(), fs::absolute(file).parent_path(), options);
}

Json ScenarioToJson(const Scenario& s) { return JsonWriter::Write(s); }

Json ScenarioJsonSchema() {
  Json schema = SchemaWriter::Write(Scenario{}, "valvesim scenario");
  return schema;
}

}  // namespace valvesim
