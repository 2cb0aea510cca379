#include "scenarios/scenario_io.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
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
  template <class F>
  void Check(bool, const std::string&, const std::string&, F&&) {}

 private:
  void Resolve(std::string* s, const std::string& pointer) {
    if (s->empty()) return;
    fs::path p(*s);
    if (p.is_relative()) p = (data_dir_ / p).lexically_normal();
    if (const std::string problem = InputFileProblem(p); !problem.empty()) {
      errors_->push_back({pointer, problem});
    }
    *s = p.string();
  }
  void Handle(std::string* s, const FieldInfo& info) {
    if (info.is_path) Resolve(s, path_);
  }
  void Handle(std::vector<std::string>* v, const FieldInfo& info) {
    if (!info.is_path) return;
    for (std::size_t i = 0; i < v->size(); ++i) Resolve(&(*v)[i], path_ + "/" + std::to_string(i));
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
  std::vector<LoadError> errors;
  std::optional<Json> j = ParseJsonStrict(text, &errors);
  if (!j) throw ScenarioError(source, std::move(errors));
  return std::move(*j);
}

// Whether `ref` starts with a URI scheme ("https:", "file:"): RFC 3986's ALPHA *( ALPHA /
// DIGIT / "+" / "-" / "." ) ":".
bool HasUriScheme(const std::string& ref) {
  const auto colon = ref.find(':');
  if (colon == std::string::npos || colon == 0) return false;
  const auto is_alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (!is_alpha(ref[0])) return false;
  for (std::size_t i = 1; i < colon; ++i) {
    const char c = ref[i];
    if (!is_alpha(c) && !(c >= '0' && c <= '9') && c != '+' && c != '-' && c != '.') return false;
  }
  return true;
}

// "$schema": a relative reference resolves against the file's folder (as a URI reference
// resolves against its document), so it still names the schema from scenario.resolved.json
// in another folder; absent, the shipped schema of the data folder. Never an error: the run
// does not read the schema.
void ResolveSchemaReference(std::string* schema, const fs::path& base_dir,
                            const fs::path& data_dir) {
  if (schema->empty()) {
    if (!data_dir.empty()) {
      *schema = (data_dir / "scenarios" / kScenarioSchemaFileName).lexically_normal().string();
    }
  } else if (!HasUriScheme(*schema) && fs::path(*schema).is_relative()) {
    *schema = (base_dir / *schema).lexically_normal().string();
  }
}

Scenario ReadStrict(const Json& j, const std::string& source, const fs::path& base_dir,
                    const fs::path& data_dir) {
  std::vector<LoadError> errors;
  Scenario s;
  JsonReader reader(base_dir, &errors);
  reader.Read(j, &s);
  // The reader has evaluated every rule of the field lists too (core/serialize.hpp): a rejected
  // field keeps its default, so the rules stay meaningful and the user sees every problem.
  PathResolver resolver(data_dir, &errors);
  s.Serialize(&resolver);
  ResolveSchemaReference(&s.schema, base_dir, data_dir);
  if (!errors.empty()) throw ScenarioError(source, std::move(errors));
  return s;
}

// A value meant as JSON (a number, an array, an object, a quoted string) rather than a bare word.
bool LooksLikeJson(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return false;
  const char c = text[first];
  return c == '[' || c == '{' || c == '"' || c == '-' || c == '+' || c == '.' ||
         (c >= '0' && c <= '9');
}

// Applies one --set; false when its pointer names no field of `resolved` (nothing changed).
bool TryOverride(Json* resolved, const std::string& assignment) {
  const std::string source = "--set " + assignment;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError(source, {{"", "expected path=value, e.g. vehicle/mass_kg=100"}});
  }
  std::string pointer = assignment.substr(0, eq);
  if (pointer.front() != '/') pointer = "/" + pointer;
  const std::string text = assignment.substr(eq + 1);
  Json value;
  std::vector<LoadError> errors;
  if (std::optional<Json> parsed = ParseJsonStrict(text, &errors)) {
    value = std::move(*parsed);
  } else if (LooksLikeJson(text)) {
    for (auto& e : errors) e.pointer = pointer + e.pointer;
    throw ScenarioError(source, std::move(errors));
  } else {
    value = text;  // a bare word is a string: --set camera/mode=model
    try {
      (void)value.dump();  // every string of a scenario is written out again, as UTF-8
    } catch (const Json::exception&) {
      throw ScenarioError(source, {{pointer, "expected UTF-8 text, got invalid bytes"}});
    }
  }
  Json::json_pointer ptr;
  try {
    ptr = Json::json_pointer(pointer);
  } catch (const Json::exception&) {
    throw ScenarioError(source, {{pointer, "not a valid JSON pointer"}});
  }
  bool exists = false;
  try {
    exists = resolved->contains(ptr);
  } catch (const Json::exception&) {
    exists = false;  // e.g. an array index with a leading zero
  }
  if (!exists) return false;
  (*resolved)[ptr] = std::move(value);
  return true;
}

// `j` with every field an earlier --set left out at its default (the items of an array it
// set, say), so that a later --set can name them; unchanged when `j` does not read cleanly
// (the final read reports its problems, and no rejected value may turn into a default).
Json WithDefaults(const Json& j, const fs::path& base_dir) {
  std::vector<LoadError> errors;
  Scenario s;
  JsonReader reader(base_dir, &errors);
  reader.Read(j, &s);
  return errors.empty() ? ScenarioToJson(s) : j;
}

void ApplyOverride(Json* resolved, const std::string& assignment, const fs::path& base_dir) {
  if (TryOverride(resolved, assignment)) return;
  *resolved = WithDefaults(*resolved, base_dir);
  if (TryOverride(resolved, assignment)) return;
  std::string pointer = assignment.substr(0, assignment.find('='));
  if (!pointer.starts_with('/')) pointer = "/" + pointer;
  throw ScenarioError("--set " + assignment, {{pointer, "no such field in the scenario"}});
}

// A demonstration "file" that is the scenario itself parses as neither.
void RejectSelfReferences(const Scenario& s, const fs::path& file) {
  std::vector<LoadError> errors;
  for (std::size_t i = 0; i < s.demonstrations.files.size(); ++i) {
    std::error_code ec;
    if (fs::equivalent(s.demonstrations.files[i], file, ec)) {
      errors.push_back({"/demonstrations/files/" + std::to_string(i),
                        "expected a demonstration CSV file, got the scenario file itself"});
    }
  }
  std::error_code ec;
  if (fs::equivalent(s.panel.template_image, file, ec)) {
    errors.push_back(
        {"/panel/template_image", "expected a PNG image, got the scenario file itself"});
  }
  if (!errors.empty()) throw ScenarioError(file.string(), std::move(errors));
}

}  // namespace

ScenarioError::ScenarioError(std::string source, std::vector<LoadError> errors)
    : std::runtime_error(JoinErrors(source, errors)),
      source_(std::move(source)),
      errors_(std::move(errors)) {}

std::string ReadTextFile(const fs::path& file, std::size_t max_bytes) {
  if (const std::string problem = InputFileProblem(file); !problem.empty()) {
    throw ScenarioError(file.string(), {{"", problem}});
  }
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (!ec && size > max_bytes) {
    throw ScenarioError(file.string(),
                        {{"", "expected a file of at most " + std::to_string(max_bytes >> 20) +
                                  " MiB, got " + std::to_string(size >> 20) + " MiB"}});
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw ScenarioError(file.string(),
                        {{"", "cannot read the file: " + std::string(std::strerror(errno))}});
  }
  std::string text;
  text.resize(static_cast<std::size_t>(ec ? 0 : size));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad() || static_cast<std::size_t>(in.gcount()) != text.size()) {
    throw ScenarioError(file.string(), {{"",
                                         "cannot read the file (it changed or failed while "
                                         "being read)"}});
  }
  return text;
}

Scenario LoadScenarioJson(const Json& j, const std::string& source, const fs::path& base_dir,
                          const LoadOptions& options) {
  Scenario s = ReadStrict(j, source, base_dir, options.data_dir);
  if (!options.overrides.empty()) {
    Json resolved = ScenarioToJson(s);
    for (const auto& o : options.overrides) ApplyOverride(&resolved, o, base_dir);
    s = ReadStrict(resolved, source + " (with --set)", base_dir, options.data_dir);
  }
  if (options.override_seed) s.seed = options.seed;
  return s;
}

Scenario LoadScenarioText(const std::string& text, const std::string& source,
                          const fs::path& base_dir, const LoadOptions& options) {
  return LoadScenarioJson(ParseJson(text, source), source, base_dir, options);
}

Scenario LoadScenarioFile(const fs::path& file, const LoadOptions& options) {
  const std::string text = ReadTextFile(file);
  // Relative paths in the file are relative to its folder, wherever the process runs.
  Scenario s = LoadScenarioText(text, file.string(), fs::absolute(file).parent_path(), options);
  RejectSelfReferences(s, file);
  return s;
}

Json ScenarioToJson(const Scenario& s) { return JsonWriter::Write(s); }

Json ScenarioJsonSchema() {
  Json schema = SchemaWriter::Write(Scenario{}, "valvesim scenario");
  return schema;
}

}  // namespace valvesim
