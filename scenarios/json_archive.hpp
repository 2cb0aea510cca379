#pragma once
// Archives that walk a struct's Serialize() field list (core/serialize.hpp) against JSON:
//   JsonReader   strict loading: wrong types, out-of-range values, unknown keys and missing
//                files are collected as errors with their JSON pointer, never thrown one by one;
//   JsonWriter   the fully resolved struct as JSON, fields in declaration order;
//   SchemaWriter a JSON Schema (draft 2020-12) of the struct, with defaults and documentation.
// Supported field types: double, int, std::uint64_t, bool, std::string, Eigen::Vector2d/3d,
// std::vector<double>, std::vector<std::string>, nested structs and std::vector of structs.
// The struct's rules (Check in core/serialize.hpp) are evaluated by the reader on what it read,
// and written into the schema as the annotation "x-valvesim-rules" of their object.
#include <Eigen/Core>
#include <algorithm>
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/serialize.hpp"

namespace valvesim {

using Json = nlohmann::ordered_json;

struct LoadError {
  std::string pointer;  // JSON pointer of the offending value, "" for the document
  std::string message;  // what was expected and what was found
};

/// Hard limits of every JSON document valvesim reads (scenario, --set value, camera file,
/// model file). The deepest shipped document nests 5 levels; 64 leaves room and keeps every
/// recursive walk of a document far from the stack's end.
inline constexpr int kMaxJsonDepth = 64;

/// Parses `text` strictly. Syntax errors, numbers beyond a double's range (1e999), duplicate
/// keys in an object (nlohmann would keep the last) and nesting deeper than kMaxJsonDepth are
/// appended to `errors` (duplicates with their JSON pointer). Returns the document only when
/// there was no error. Never throws for any input.
std::optional<Json> ParseJsonStrict(std::string_view text, std::vector<LoadError>* errors);

template <class T, class A>
concept Serializable = requires(T t, A* a) {
  t.Serialize(a);
};

/// Short, single-line rendering of a JSON value for error messages.
std::string Describe(const Json& j);
/// "a number in [0, 1e+06]", "an integer in [1, 10]", ... from a field's effective bounds.
std::string ExpectedNumber(const FieldInfo& info, bool integer);
/// Why `path` cannot be read as an input file ("file not found: ...", "... a folder", "... a
/// symbolic link loop", a device or pipe), or "" when it is a regular file.
std::string InputFileProblem(const std::filesystem::path& path);
/// The known name closest to `name` (edit distance <= 3), or "".
std::string ClosestName(const std::string& name, const std::vector<std::string>& known);

class JsonReader {
 public:
  /// Relative paths found in the document resolve against `base_dir`.
  JsonReader(std::filesystem::path base_dir, std::vector<LoadError>* errors)
      : base_dir_(std::move(base_dir)), errors_(errors) {}

  template <class T>
  void Read(const Json& j, T* value) {
    ReadValue(j, "", value, FieldInfo{});
  }

  template <class T>
  void Visit(const char* name, T* value, const FieldInfo& info) {
    visited_.back().push_back(name);
    const auto it = current_->find(name);
    if (it == current_->end()) return;  // absent: the default stands
    ReadValue(*it, path_ + "/" + name, value, info);
  }

  template <class F>
  void Check(bool holds, const std::string& field, const std::string& rule, F&& got) {
    if (holds) return;
    const std::string what = got();
    Error(path_ + "/" + field, RuleMessage(rule, what));
  }

 private:
  void Error(const std::string& pointer, std::string message) {
    errors_->push_back({pointer, std::move(message)});
  }
  bool CheckNumber(const std::string& p, double v, const FieldInfo& info, bool integer,
                   const Json& j);
  bool CheckCount(const Json& j, const std::string& p, const FieldInfo& info);

  void ReadValue(const Json& j, const std::string& p, double* v, const FieldInfo& info);
  void ReadValue(const Json& j, const std::string& p, int* v, const FieldInfo& info);
  void ReadValue(const Json& j, const std::string& p, std::uint64_t* v, const FieldInfo& info);
  void ReadValue(const Json& j, const std::string& p, bool* v, const FieldInfo& info);
  void ReadValue(const Json& j, const std::string& p, std::string* v, const FieldInfo& info);
  void ReadValue(const Json& j, const std::string& p, Eigen::Vector3d* v, const FieldInfo& info);
  void ReadValue(const Json& j, const std::string& p, Eigen::Vector2d* v, const FieldInfo& info);
  void ReadValue(const Json& j, const std::string& p, std::vector<double>* v,
                 const FieldInfo& info);
  void ReadValue(const Json& j, const std::string& p, std::vector<std::string>* v,
                 const FieldInfo& info);
  bool ReadFixedArray(const Json& j, const std::string& p, double* out, int n,
                      const FieldInfo& info);

  template <class T>
  requires Serializable<T, JsonReader>
  void ReadValue(const Json& j, const std::string& p, T* v, const FieldInfo&) {
    if (!j.is_object()) {
      Error(p, "expected an object, got " + Describe(j));
      return;
    }
    const Json* saved = current_;
    const std::string saved_path = path_;
    current_ = &j;
    path_ = p;
    visited_.emplace_back();
    v->Serialize(this);
    for (const auto& item : j.items()) {
      const auto& known = visited_.back();
      if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
      std::string msg = "unknown key \"" + item.key() + "\"";
      const std::string hint = ClosestName(item.key(), known);
      if (!hint.empty()) msg += " (did you mean \"" + hint + "\"?)";
      Error(p + "/" + item.key(), msg);
    }
    visited_.pop_back();
    current_ = saved;
    path_ = saved_path;
  }

  template <class T>
  requires Serializable<T, JsonReader>
  void ReadValue(const Json& j, const std::string& p, std::vector<T>* v, const FieldInfo& info) {
    if (!j.is_array()) {
      Error(p, "expected an array, got " + Describe(j));
      return;
    }
    if (!CheckCount(j, p, info)) return;
    std::vector<T> out(j.size());
    for (std::size_t i = 0; i < j.size(); ++i) {
      ReadValue(j[i], p + "/" + std::to_string(i), &out[i], info);
    }
    *v = std::move(out);
  }

  std::filesystem::path base_dir_;
  std::vector<LoadError>* errors_;
  const Json* current_ = nullptr;
  std::string path_;
  std::vector<std::vector<std::string>> visited_;
};

class JsonWriter {
 public:
  template <class T>
  static Json Write(const T& value) {
    return ToJson(value);
  }

  template <class T>
  void Visit(const char* name, T* value, const FieldInfo&) {
    out_[name] = ToJson(*value);
  }
  template <class F>
  void Check(bool, const std::string&, const std::string&, F&&) {}

 private:
  static Json ToJson(double v) { return v; }
  static Json ToJson(int v) { return v; }
  static Json ToJson(std::uint64_t v) { return v; }
  static Json ToJson(bool v) { return v; }
  static Json ToJson(const std::string& v) { return v; }
  static Json ToJson(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }
  static Json ToJson(const Eigen::Vector2d& v) { return Json::array({v.x(), v.y()}); }
  static Json ToJson(const std::vector<double>& v) { return Json(v); }
  static Json ToJson(const std::vector<std::string>& v) { return Json(v); }
  template <class T>
  requires Serializable<T, JsonWriter>
  static Json ToJson(const T& value) {
    JsonWriter w;
    w.out_ = Json::object();
    const_cast<T&>(value).Serialize(&w);  // Serialize only reads through the writer
    return w.out_;
  }
  template <class T>
  requires Serializable<T, JsonWriter>
  static Json ToJson(const std::vector<T>& v) {
    Json arr = Json::array();
    for (const T& item : v) arr.push_back(ToJson(item));
    return arr;
  }

  Json out_;
  friend class SchemaWriter;
};

class SchemaWriter {
 public:
  /// The schema of T, with the defaults of a default-constructed T.
  template <class T>
  static Json Write(const T& defaults, const std::string& title) {
    Json s = ObjectSchema(defaults);
    Json root = Json::object();
    root["$schema"] = "https://json-schema.org/draft/2020-12/schema";
    root["title"] = title;
    for (auto& item : s.items()) root[item.key()] = item.value();
    return root;
  }

  template <class T>
  void Visit(const char* name, T* value, const FieldInfo& info) {
    Json field = FieldSchema(*value, info);
    if (info.doc[0] != '\0') field["description"] = info.doc;
    Json default_value = JsonWriter::ToJson(*value);
    // Leaf defaults only: an object's defaults are its properties' defaults.
    const bool composite =
        default_value.is_object() ||
        (default_value.is_array() && !default_value.empty() && default_value.front().is_object());
    if (!composite) field["default"] = std::move(default_value);
    properties_[name] = std::move(field);
  }
  /// A rule is documented on its object whatever the defaults make of it.
  template <class F>
  void Check(bool, const std::string& field, const std::string& rule, F&&) {
    rules_.push_back({{"field", field}, {"rule", rule}});
  }

 private:
  static Json NumberSchema(const FieldInfo& info, const char* type);
  static Json FieldSchema(double, const FieldInfo& info) { return NumberSchema(info, "number"); }
  static Json FieldSchema(int, const FieldInfo& info) { return NumberSchema(info, "integer"); }
  static Json FieldSchema(std::uint64_t, const FieldInfo&) {
    return {{"type", "integer"}, {"minimum", 0}};
  }
  static Json FieldSchema(bool, const FieldInfo&) { return {{"type", "boolean"}}; }
  static Json FieldSchema(const std::string&, const FieldInfo& info);
  static Json FieldSchema(const Eigen::Vector3d&, const FieldInfo& info) {
    return ArraySchema(NumberSchema(info, "number"), 3);
  }
  static Json FieldSchema(const Eigen::Vector2d&, const FieldInfo& info) {
    return ArraySchema(NumberSchema(info, "number"), 2);
  }
  static Json FieldSchema(const std::vector<double>& v, const FieldInfo& info) {
    return ArraySchema(NumberSchema(info, "number"),
                       info.fixed_size ? static_cast<int>(v.size()) : -1, info.max_items);
  }
  static Json FieldSchema(const std::vector<std::string>&, const FieldInfo& info) {
    return ArraySchema({{"type", "string"}}, -1, info.max_items);
  }
  static Json ArraySchema(Json items, int size, std::optional<std::size_t> max_items = {});

  template <class T>
  requires Serializable<T, SchemaWriter>
  static Json ObjectSchema(const T& value) {
    SchemaWriter w;
    w.properties_ = Json::object();
    const_cast<T&>(value).Serialize(&w);
    Json s = {{"type", "object"}, {"additionalProperties", false}, {"properties", w.properties_}};
    if (!w.rules_.empty()) s["x-valvesim-rules"] = std::move(w.rules_);
    return s;
  }
  template <class T>
  requires Serializable<T, SchemaWriter>
  static Json FieldSchema(const T& value, const FieldInfo&) { return ObjectSchema(value); }
  template <class T>
  requires Serializable<T, SchemaWriter>
  static Json FieldSchema(const std::vector<T>&, const FieldInfo& info) {
    return ArraySchema(ObjectSchema(T{}), -1, info.max_items);
  }

  Json properties_;
  Json rules_ = Json::array();
};

}  // namespace valvesim
