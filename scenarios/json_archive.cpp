#include "scenarios/json_archive.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

namespace valvesim {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string EscapePointerToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

// Thrown from the parser callback to stop at the nesting limit.
struct TooDeep {};

// Tracks where the parser is (a JSON pointer) and the keys seen in each open object.
class DuplicateKeyFinder {
 public:
  explicit DuplicateKeyFinder(std::vector<LoadError>* errors) : errors_(errors) {}

  bool operator()(int depth, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        if (depth >= kMaxJsonDepth) throw TooDeep{};
        stack_.push_back({event == E::array_start, 0, "", {}});
        break;
      case E::key: {
        Frame& top = stack_.back();
        top.key = parsed.get<std::string>();
        if (std::find(top.keys.begin(), top.keys.end(), top.key) != top.keys.end()) {
          errors_->push_back({Pointer(), "duplicate key \"" + top.key +
                                             "\": expected each key once in an object (a "
                                             "second value would silently replace the first)"});
        } else {
          top.keys.push_back(top.key);
        }
        break;
      }
      case E::object_end:
      case E::array_end:
        stack_.pop_back();
        Advance();
        break;
      case E::value:
        Advance();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    std::size_t index;
    std::string key;
    std::vector<std::string> keys;
  };
  void Advance() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
  }
  std::string Pointer() const {
    std::string p;
    for (const Frame& f : stack_) {
      p += "/" + (f.array ? std::to_string(f.index) : EscapePointerToken(f.key));
    }
    return p;
  }

  std::vector<LoadError>* errors_;
  std::vector<Frame> stack_;
};

// nlohmann's message reads "[json.exception.parse_error.101] parse error at line 3, ...".
std::string WithoutPrefix(const std::string& what) {
  const auto pos = what.find("] ");
  return what.substr(pos == std::string::npos ? 0 : pos + 2);
}

}  // namespace

std::optional<Json> ParseJsonStrict(std::string_view text, std::vector<LoadError>* errors) {
  const std::size_t before = errors->size();
  DuplicateKeyFinder finder(errors);
  Json j;
  try {
    j = Json::parse(text.begin(), text.end(), std::ref(finder));
  } catch (const TooDeep&) {
    errors->push_back({"", "expected a document nested at most " + std::to_string(kMaxJsonDepth) +
                               " levels deep, got a deeper one"});
  } catch (const Json::out_of_range& e) {
    // 406: a number literal beyond a double's range, e.g. 1e999.
    errors->push_back({"", "expected numbers within a double's range (about +-1.8e308): " +
                               WithoutPrefix(e.what())});
  } catch (const Json::exception& e) {
    errors->push_back({"", "invalid JSON: " + WithoutPrefix(e.what())});
  }
  if (errors->size() != before) return std::nullopt;
  return j;
}

std::string Describe(const Json& j) {
  std::string text;
  if (j.is_null()) {
    text = "null";
  } else if (j.is_object()) {
    text = "an object";
  } else if (j.is_array()) {
    text = "an array of " + std::to_string(j.size());
  } else if (j.is_string()) {
    text = "the string " + j.dump(-1, ' ', false, Json::error_handler_t::replace);
  } else if (j.is_boolean()) {
    text = j.dump();
  } else {
    text = j.dump();
  }
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

std::string ExpectedNumber(const FieldInfo& info, bool integer) {
  std::string s = integer ? "an integer" : "a number";
  s += " in " + std::string(info.lower_exclusive() ? "(" : "[") + Num(info.lower()) + ", " +
       Num(info.upper()) + (info.upper_exclusive() ? ")" : "]");
  return s;
}

std::string InputFileProblem(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec == std::errc::too_many_symbolic_link_levels) {
    return "expected a readable file, got a symbolic link loop: " + path.string();
  }
  if (st.type() == fs::file_type::not_found || ec == std::errc::no_such_file_or_directory ||
      ec == std::errc::not_a_directory) {
    return "file not found: " + path.string();
  }
  if (ec) return "cannot read " + path.string() + ": " + ec.message();
  if (st.type() == fs::file_type::directory) {
    return "expected a file, got a folder: " + path.string();
  }
  if (st.type() != fs::file_type::regular) {
    return "expected a regular file, got a device, pipe or socket: " + path.string();
  }
  return "";
}

std::string ClosestName(const std::string& name, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = 4;
  for (const auto& k : known) {
    const std::size_t d = EditDistance(name, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

bool JsonReader::CheckNumber(const std::string& p, double v, const FieldInfo& info, bool integer,
                             const Json& j) {
  if (!info.Accepts(v)) {
    Error(p, "expected " + ExpectedNumber(info, integer) + ", got " + Describe(j));
    return false;
  }
  return true;
}

bool JsonReader::CheckCount(const Json& j, const std::string& p, const FieldInfo& info) {
  if (!info.max_items || j.size() <= *info.max_items) return true;
  Error(p, "expected at most " + std::to_string(*info.max_items) + " entries, got " +
               std::to_string(j.size()));
  return false;
}

void JsonReader::ReadValue(const Json& j, const std::string& p, double* v, const FieldInfo& info) {
  if (!j.is_number()) {
    Error(p, "expected " + ExpectedNumber(info, false) + ", got " + Describe(j));
    return;
  }
  const double x = j.get<double>();
  if (CheckNumber(p, x, info, false, j)) *v = x;
}

void JsonReader::ReadValue(const Json& j, const std::string& p, int* v, const FieldInfo& info) {
  if (!j.is_number_integer() || j.get<std::int64_t>() > std::numeric_limits<int>::max() ||
      j.get<std::int64_t>() < std::numeric_limits<int>::min()) {
    Error(p, "expected " + ExpectedNumber(info, true) + ", got " + Describe(j));
    return;
  }
  const int x = j.get<int>();
  if (CheckNumber(p, x, info, true, j)) *v = x;
}

void JsonReader::ReadValue(const Json& j, const std::string& p, std::uint64_t* v,
                           const FieldInfo&) {
  if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<std::int64_t>() >= 0)) {
    Error(p, "expected a non-negative integer, got " + Describe(j));
    return;
  }
  *v = j.get<std::uint64_t>();
}

void JsonReader::ReadValue(const Json& j, const std::string& p, bool* v, const FieldInfo&) {
  if (!j.is_boolean()) {
    Error(p, "expected true or false, got " + Describe(j));
    return;
  }
  *v = j.get<bool>();
}

void JsonReader::ReadValue(const Json& j, const std::string& p, std::string* v,
                           const FieldInfo& info) {
  if (!j.is_string()) {
    Error(p, "expected a string, got " + Describe(j));
    return;
  }
  std::string s = j.get<std::string>();
  if (!info.one_of.empty() &&
      std::find(info.one_of.begin(), info.one_of.end(), s) == info.one_of.end()) {
    std::string options;
    for (const auto& o : info.one_of) options += (options.empty() ? "\"" : ", \"") + o + "\"";
    Error(p, "expected one of " + options + ", got " + Describe(j));
    return;
  }
  if (info.is_path && !s.empty()) {  // an empty path names no file
    std::filesystem::path path(s);
    if (path.is_relative()) path = base_dir_ / path;
    path = path.lexically_normal();
    if (const std::string problem = InputFileProblem(path); !problem.empty()) {
      Error(p, problem);
      return;
    }
    s = path.string();
  }
  *v = std::move(s);
}

bool JsonReader::ReadFixedArray(const Json& j, const std::string& p, double* out, int n,
                                const FieldInfo& info) {
  if (!j.is_array() || static_cast<int>(j.size()) != n) {
    Error(p, "expected an array of " + std::to_string(n) + " numbers, got " + Describe(j));
    return false;
  }
  bool ok = true;
  for (int i = 0; i < n; ++i) {
    const Json& e = j[static_cast<std::size_t>(i)];
    const std::string ep = p + "/" + std::to_string(i);
    if (!e.is_number()) {
      Error(ep, "expected " + ExpectedNumber(info, false) + ", got " + Describe(e));
      ok = false;
    } else if (!CheckNumber(ep, e.get<double>(), info, false, e)) {
      ok = false;
    } else {
      out[i] = e.get<double>();
    }
  }
  return ok;
}

void JsonReader::ReadValue(const Json& j, const std::string& p, Eigen::Vector3d* v,
                           const FieldInfo& info) {
  double tmp[3];
  if (ReadFixedArray(j, p, tmp, 3, info)) *v = Eigen::Vector3d(tmp[0], tmp[1], tmp[2]);
}

void JsonReader::ReadValue(const Json& j, const std::string& p, Eigen::Vector2d* v,
                           const FieldInfo& info) {
  double tmp[2];
  if (ReadFixedArray(j, p, tmp, 2, info)) *v = Eigen::Vector2d(tmp[0], tmp[1]);
}

void JsonReader::ReadValue(const Json& j, const std::string& p, std::vector<double>* v,
                           const FieldInfo& info) {
  if (!j.is_array()) {
    Error(p, "expected an array of numbers, got " + Describe(j));
    return;
  }
  if (!CheckCount(j, p, info)) return;
  const int n = static_cast<int>(j.size());
  if (info.fixed_size && n != static_cast<int>(v->size())) {
    Error(p, "expected an array of " + std::to_string(v->size()) + " numbers, got " + Describe(j));
    return;
  }
  std::vector<double> out(static_cast<std::size_t>(n));
  if (ReadFixedArray(j, p, out.data(), n, info)) *v = std::move(out);
}

void JsonReader::ReadValue(const Json& j, const std::string& p, std::vector<std::string>* v,
                           const FieldInfo& info) {
  if (!j.is_array()) {
    Error(p, "expected an array of strings, got " + Describe(j));
    return;
  }
  if (!CheckCount(j, p, info)) return;
  std::vector<std::string> out(j.size());
  bool ok = true;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::size_t before = errors_->size();
    ReadValue(j[i], p + "/" + std::to_string(i), &out[i], info);
    ok = ok && errors_->size() == before;
  }
  if (ok) *v = std::move(out);
}

Json SchemaWriter::NumberSchema(const FieldInfo& info, const char* type) {
  Json s = {{"type", type}};
  s[info.lower_exclusive() ? "exclusiveMinimum" : "minimum"] = info.lower();
  s[info.upper_exclusive() ? "exclusiveMaximum" : "maximum"] = info.upper();
  return s;
}

Json SchemaWriter::FieldSchema(const std::string&, const FieldInfo& info) {
  Json s = {{"type", "string"}};
  if (!info.one_of.empty()) s["enum"] = info.one_of;
  return s;
}

Json SchemaWriter::ArraySchema(Json items, int size, std::optional<std::size_t> max_items) {
  Json s = {{"type", "array"}, {"items", std::move(items)}};
  if (size >= 0) {
    s["minItems"] = size;
    s["maxItems"] = size;
  } else if (max_items) {
    s["maxItems"] = *max_items;
  }
  return s;
}

}  // namespace valvesim
