// samples.csv rows: the metric layout, full-precision formatting and parsing (docs/sweeps.md).
#include "quadsmc/sweep/results.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "quadsmc/common/types.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/metrics/metric_names.hpp"
#include "quadsmc/scenario/names.hpp"
#include "quadsmc/simulation/registry.hpp"

namespace quadsmc::sweep {
namespace {

constexpr std::size_t kPerWindow =
    kNumAxes * kAxisMetricNames.size() + kInputNames.size() * kInputMetricNames.size();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

template <class E>
E EnumCell(std::string_view cell, std::string_view column) {
  if (auto e = scenario::EnumFromName<E>(cell)) return *e;
  throw std::invalid_argument("column " + std::string(column) + ": '" + std::string(cell) +
                              "' is not one of " + scenario::EnumAllowed<E>());
}

std::uint64_t ParseUnsigned(std::string_view cell, std::string_view column) {
  std::uint64_t v = 0;
  const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (cell.empty() || res.ec != std::errc() || res.ptr != cell.data() + cell.size())
    throw std::invalid_argument("column " + std::string(column) + ": '" + std::string(cell) +
                                "' is not an unsigned integer");
  return v;
}

}  // namespace

MetricLayout MetricLayout::ForSimulation(const SimulationConfig& config) {
  MetricLayout l;
  for (const MetricWindow& w : config.EffectiveMetricWindows()) l.windows.push_back(w.name);
  l.z_step = config.EffectiveStepSpec().enabled;
  auto name = [](std::string_view window, std::string_view channel, std::string_view metric) {
    std::string n(window);
    if (!channel.empty()) (n += '.') += channel;
    return (n += '.') += metric;
  };
  for (const std::string& w : l.windows) {
    for (const char* axis : kAxisNames)
      for (const AxisMetricName& m : kAxisMetricNames) l.names.push_back(name(w, axis, m.name));
    for (const std::string_view input : kInputNames)
      for (const InputMetricName& m : kInputMetricNames) l.names.push_back(name(w, input, m.name));
  }
  if (l.z_step) {
    l.names.push_back(name(kStepMetricsName, "", kStepSettlingTime));
    l.names.push_back(name(kStepMetricsName, "", kStepOvershoot));
  }
  l.rotor_saturation = PlantReportsRotorSaturation(config.plant_model);
  if (l.rotor_saturation)
    for (const char* w : {"w1", "w2", "w3", "w4"})
      l.names.push_back(name(kRotorSaturationName, w, kSaturatedFraction));
  return l;
}

void MetricLayout::Extract(const Metrics& metrics, double* out) const {
  for (std::size_t wi = 0; wi < windows.size(); ++wi) {
    double* o = out + wi * kPerWindow;
    const WindowMetrics* found = nullptr;
    for (const WindowMetrics& w : metrics.windows)
      if (w.window.name == windows[wi]) found = &w;
    if (found == nullptr) {
      for (std::size_t i = 0; i < kPerWindow; ++i) o[i] = kNan;
      continue;
    }
    for (const AxisMetrics& a : found->axes)
      for (const AxisMetricName& m : kAxisMetricNames) *o++ = a.*m.member;
    for (const InputMetrics& u : found->inputs)
      for (const InputMetricName& m : kInputMetricNames) *o++ = u.*m.member;
  }
  if (z_step) {
    double* o = out + windows.size() * kPerWindow;
    const StepMetrics& s = metrics.z_step;
    o[0] = s.applicable && s.settled ? s.settling_time : kNan;
    o[1] = s.applicable ? s.overshoot_percent : kNan;
  }
  if (rotor_saturation) {
    double* o = out + windows.size() * kPerWindow + (z_step ? 2 : 0);
    for (std::size_t i = 0; i < 4; ++i)
      o[i] = i < metrics.rotor_saturation.size() ? metrics.rotor_saturation[i] : kNan;
  }
}

std::vector<std::string> TableLayout::ColumnNames() const {
  std::vector<std::string> c = {"sample", "seed"};
  c.insert(c.end(), drawn_columns.begin(), drawn_columns.end());
  for (const std::string& ctrl : controllers) {
    c.push_back(ctrl + ".status");
    c.push_back(ctrl + ".reason");
    c.push_back(ctrl + ".end_time");
    for (const std::string& m : metrics.names) c.push_back(ctrl + "." + m);
  }
  return c;
}

std::string TableLayout::Header() const {
  std::string out;
  for (const std::string& c : ColumnNames()) out += (out.empty() ? "" : ",") + CsvCell(c);
  return out;
}

std::string TableLayout::FormatRow(const SampleResult& r) const {
  std::string out = std::to_string(r.index) + "," + std::to_string(r.seed);
  for (const std::string& d : r.drawn) out += "," + CsvCell(d);
  for (const RunOutcome& run : r.runs) {
    out += ",";
    out += scenario::EnumName(run.status);
    out += ",";
    out += scenario::EnumName(run.reason);
    out += "," + NumberText(run.end_time);
    const bool values = run.completed();
    for (std::size_t i = 0; i < metrics.names.size(); ++i) {
      out += ",";
      if (values) out += NumberText(run.metrics[i]);
    }
  }
  return out;
}

SampleResult TableLayout::ParseRow(std::string_view line) const {
  const std::vector<std::string> cells = SplitCsvLine(line);
  const std::size_t per_controller = 3 + metrics.names.size();
  const std::size_t expected = 2 + drawn_columns.size() + controllers.size() * per_controller;
  if (cells.size() != expected)
    throw std::invalid_argument(std::to_string(cells.size()) + " cells, expected " +
                                std::to_string(expected));
  SampleResult r;
  r.index = ParseUnsigned(cells[0], "sample");
  r.seed = ParseUnsigned(cells[1], "seed");
  std::size_t c = 2;
  for (std::size_t i = 0; i < drawn_columns.size(); ++i) r.drawn.push_back(cells[c++]);
  for (const std::string& ctrl : controllers) {
    RunOutcome run;
    run.status = EnumCell<RunStatus>(cells[c++], ctrl + ".status");
    run.reason = EnumCell<DivergenceReason>(cells[c++], ctrl + ".reason");
    run.end_time = ParseNumber(cells[c++]);
    run.metrics.assign(metrics.names.size(), kNan);
    for (std::size_t i = 0; i < metrics.names.size(); ++i, ++c) {
      if (!run.completed()) {
        if (!cells[c].empty())
          throw std::invalid_argument("column " + ctrl + "." + metrics.names[i] +
                                      ": a diverged run has no metric values");
        continue;
      }
      run.metrics[i] = ParseNumber(cells[c]);
    }
    r.runs.push_back(std::move(run));
  }
  return r;
}

std::string SamplesCsv(const TableLayout& layout, const std::vector<SampleResult>& results) {
  std::string out = layout.Header() + "\n";
  for (const SampleResult& r : results) out += layout.FormatRow(r) + "\n";
  return out;
}

std::vector<SampleResult> ParseSamplesCsv(const TableLayout& layout, std::string_view text) {
  std::vector<SampleResult> out;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos)
      throw std::invalid_argument("line " + std::to_string(line_no + 1) +
                                  ": the file does not end with a newline (truncated?)");
    const std::string_view line = text.substr(pos, end - pos);
    ++line_no;
    pos = end + 1;
    if (line_no == 1) {
      if (line != layout.Header())
        throw std::invalid_argument("line 1: the header is not this sweep's columns");
      continue;
    }
    try {
      out.push_back(layout.ParseRow(line));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("line " + std::to_string(line_no) + ": " + e.what());
    }
  }
  if (line_no == 0) throw std::invalid_argument("line 1: empty file (no header)");
  return out;
}

std::string NumberText(double v) { return FormatDouble(v); }

std::string TomlFloatText(double v) {
  std::string s = FormatDouble(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

double ParseNumber(std::string_view text) {
  if (text == "nan") return kNan;
  if (text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  double v = 0.0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || res.ec != std::errc() || res.ptr != text.data() + text.size())
    throw std::invalid_argument("'" + std::string(text) + "' is not a number");
  return v;
}

std::vector<std::string> SplitCsvLine(std::string_view line) {
  std::vector<std::string> cells;
  std::string cell;
  std::size_t i = 0;
  while (true) {
    cell.clear();
    if (i < line.size() && line[i] == '"') {
      ++i;
      while (true) {
        if (i >= line.size()) throw std::invalid_argument("unterminated quoted cell");
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cell += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        cell += line[i++];
      }
      if (i < line.size() && line[i] != ',')
        throw std::invalid_argument("text after a closing quote");
    } else {
      while (i < line.size() && line[i] != ',') cell += line[i++];
    }
    cells.push_back(cell);
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return cells;
}

std::string CsvCell(std::string_view text) {
  const bool quote = text.find_first_of(",\"") != std::string_view::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!quote) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string JsonString(std::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\u00";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

}  // namespace quadsmc::sweep
