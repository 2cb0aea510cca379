#include "scenarios/demonstration_io.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "scenarios/output_files.hpp"
#include "scenarios/scenario_io.hpp"

namespace valvesim {
namespace {

constexpr int kColumns = 7;
constexpr std::array<std::string_view, kColumns> kNames = {
    "t_s", "x_VE_V_m", "y_VE_V_m", "z_VE_V_m", "roll_VE_rad", "pitch_VE_rad", "yaw_VE_rad"};
constexpr std::size_t kMaxErrors = 20;

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(
        Trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

std::string Quote(std::string_view s) {
  std::string q = "\"";
  q += s.size() > 80 ? std::string(s.substr(0, 77)) + "..." : std::string(s);
  return q + "\"";
}

std::string Where(int line, int column) {
  std::string w = "line " + std::to_string(line);
  if (column > 0) {
    w += ", column " + std::to_string(column) + " (" +
         std::string(kNames[static_cast<std::size_t>(column - 1)]) + ")";
  }
  return w;
}

std::string ShortestDecimal(double v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, result.ptr);
}

class CsvParser {
 public:
  explicit CsvParser(std::string source) : source_(std::move(source)) {}

  Demonstration Parse(std::string_view text) {
    Demonstration d;
    d.source = source_;
    int line_no = 0;
    bool have_header = false;
    std::size_t pos = 0;
    while (pos <= text.size() && errors_.size() < kMaxErrors) {
      const auto end = text.find('\n', pos);
      std::string_view line = text.substr(pos, end == text.npos ? text.npos : end - pos);
      pos = end == text.npos ? text.size() + 1 : end + 1;
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      const std::string_view trimmed = Trim(line);
      if (trimmed.empty() || trimmed.front() == '#') continue;
      if (!have_header) {
        Header(line, line_no);
        have_header = true;
      } else {
        Row(line, line_no, &d);
      }
    }
    if (!have_header) {
      Error("", "expected the header " + Quote(kDemonstrationCsvHeader) + ", got no data lines");
    } else if (errors_.empty() && d.t_s.size() < 2) {
      Error("",
            "expected at least 2 data rows after the header, got " + std::to_string(d.t_s.size()));
    }
    if (!errors_.empty()) throw ScenarioError(source_, std::move(errors_));
    return d;
  }

 private:
  void Error(std::string where, std::string message) {
    errors_.push_back({std::move(where), std::move(message)});
  }

  void Header(std::string_view line, int line_no) {
    const auto fields = SplitFields(line);
    double number = 0.0;
    const std::string_view first = fields.front();
    if (std::from_chars(first.data(), first.data() + first.size(), number).ec == std::errc()) {
      Error(Where(line_no, 0), "expected the header " + Quote(kDemonstrationCsvHeader) +
                                   " before the data, got a data row");
      return;
    }
    if (fields.size() != kColumns) {
      Error(Where(line_no, 0), "expected the header " + Quote(kDemonstrationCsvHeader) +
                                   " (7 columns), got " + std::to_string(fields.size()) +
                                   " columns: " + Quote(Trim(line)));
      return;
    }
    for (int c = 0; c < kColumns; ++c) {
      if (fields[static_cast<std::size_t>(c)] != kNames[static_cast<std::size_t>(c)]) {
        Error(Where(line_no, c + 1), "expected the header name " +
                                         Quote(kNames[static_cast<std::size_t>(c)]) + ", got " +
                                         Quote(fields[static_cast<std::size_t>(c)]));
      }
    }
  }

  void Row(std::string_view line, int line_no, Demonstration* d) {
    const auto fields = SplitFields(line);
    if (fields.size() != kColumns) {
      Error(Where(line_no, 0),
            "expected 7 comma-separated numbers, got " + std::to_string(fields.size()) + " fields");
      return;
    }
    std::array<double, kColumns> v{};
    bool ok = true;
    for (int c = 0; c < kColumns; ++c) {
      const std::string_view f = fields[static_cast<std::size_t>(c)];
      double x = 0.0;
      const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), x);
      const double limit = c == 0   ? kMaxDemonstrationTime_s
                           : c <= 3 ? kMaxDemonstrationPosition_m
                                    : kMaxDemonstrationAngle_rad;
      if (f.empty() || ec != std::errc() || ptr != f.data() + f.size() || !std::isfinite(x)) {
        Error(Where(line_no, c + 1), "expected a finite number, got " + Quote(f));
        ok = false;
      } else if (std::abs(x) > limit) {
        Error(Where(line_no, c + 1), "expected a number in [-" + ShortestDecimal(limit) + ", " +
                                         ShortestDecimal(limit) + "], got " + Quote(f));
        ok = false;
      }
      v[static_cast<std::size_t>(c)] = x;
    }
    if (!ok) return;
    if (!d->t_s.empty() && !(v[0] > d->t_s.back())) {
      Error(Where(line_no, 1), "expected a time > " + ShortestDecimal(d->t_s.back()) +
                                   " (time must increase strictly), got " + ShortestDecimal(v[0]));
      return;
    }
    if (!d->t_s.empty() && v[0] - d->t_s.front() > kMaxDemonstrationDuration_s) {
      Error(Where(line_no, 1),
            "expected a demonstration of at most " + ShortestDecimal(kMaxDemonstrationDuration_s) +
                " s, got a time " + ShortestDecimal(v[0] - d->t_s.front()) + " s after the first");
      return;
    }
    d->t_s.push_back(v[0]);
    d->p_VE_V_m.emplace_back(v[1], v[2], v[3]);
    d->rpy_VE_rad.emplace_back(v[4], v[5], v[6]);
  }

  std::string source_;
  std::vector<LoadError> errors_;
};

}  // namespace

Demonstration ParseDemonstrationCsv(std::string_view text, const std::string& source) {
  return CsvParser(source).Parse(text);
}

Demonstration ReadDemonstrationCsv(const std::filesystem::path& file) {
  return ParseDemonstrationCsv(ReadTextFile(file), file.string());
}

std::string DemonstrationCsvText(const Demonstration& d) {
  const std::string problem = DemonstrationProblem(d);
  if (!problem.empty()) {
    throw std::invalid_argument("cannot write demonstration " + Quote(d.source) + ": " + problem);
  }
  std::string text = "# valvesim demonstration: pose of E in the valve frame V ";
  text += "(docs/demonstration_format.md)\n";
  if (!d.source.empty()) {
    std::string source = d.source;
    for (char& ch : source) {
      if (ch == '\n' || ch == '\r') ch = ' ';
    }
    text += "# source: " + source + "\n";
  }
  text += kDemonstrationCsvHeader;
  text += "\n";
  for (std::size_t k = 0; k < d.size(); ++k) {
    text += ShortestDecimal(d.t_s[k]);
    for (int a = 0; a < 6; ++a) {
      text += ',';
      text += ShortestDecimal(a < 3 ? d.p_VE_V_m[k][a] : d.rpy_VE_rad[k][a - 3]);
    }
    text += "\n";
  }
  return text;
}

void WriteDemonstrationCsv(const std::filesystem::path& file, const Demonstration& d) {
  WriteTextFileAtomic(file, DemonstrationCsvText(d));
}

void WriteTextFileAtomic(const std::filesystem::path& file, std::string_view text) {
  WriteFileAtomically(file, text);
}

}  // namespace valvesim
