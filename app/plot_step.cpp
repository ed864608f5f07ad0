#include "plot_step.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <sstream>
#include <thread>
#include <vector>

#include "build_info.hpp"
#include "quadsmc/scenario/scenario.hpp"

extern char** environ;

namespace quadsmc::cli {
namespace {

// The script's exit code when matplotlib cannot be imported (tools/plot/quadsmc_plot.py).
constexpr int kScriptNoMatplotlib = 4;

std::string SkipHint(const std::filesystem::path& outdir) {
  return "to get them: apt-get install python3-matplotlib, then quadsmc plot " + outdir.string() +
         " (or quadsmc plot " + outdir.string() + " --python /path/to/python3)";
}

bool Executable(const std::string& path) {
  if (path.find('/') != std::string::npos) return ::access(path.c_str(), X_OK) == 0;
  const char* env_path = std::getenv("PATH");
  std::string dirs = env_path != nullptr ? env_path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    if (!dir.empty() && ::access((dir + "/" + path).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

namespace fs = std::filesystem;

// A CSV of numbers with a header row (a run's <controller>.csv, docs/outputs.md) as row-major
// doubles; false when a row is not `columns` numbers (the script's own reader then reports it).
bool ParseNumericCsv(const std::string& text, std::size_t& columns, std::vector<double>& values) {
  const std::size_t header_end = text.find('\n');
  if (header_end == std::string::npos) return false;
  columns = 1;
  for (std::size_t i = 0; i < header_end; ++i) columns += text[i] == ',' ? 1 : 0;
  values.clear();
  values.reserve((text.size() / 12) + columns);
  const char* p = text.data() + header_end + 1;
  const char* const end = text.data() + text.size();
  while (p < end) {
    for (std::size_t c = 0; c < columns; ++c) {
      double v = 0.0;
      const auto [next, ec] = std::from_chars(p, end, v);
      if (ec != std::errc()) return false;
      values.push_back(v);
      p = next;
      const char want = c + 1 < columns ? ',' : '\n';
      if (p < end && *p == '\r' && want == '\n') ++p;
      if (p == end && want == '\n') break;
      if (p == end || *p != want) return false;
      ++p;
    }
  }
  return true;
}

// numpy's .npy format, version 1.0: magic, a header dict padded to a multiple of 64 bytes, then
// the little-endian float64 data in C order.
bool WriteNpy(const fs::path& path, std::size_t columns, const std::vector<double>& values) {
  static_assert(std::endian::native == std::endian::little, "the header says '<f8'");
  std::ostringstream dict;
  dict << "{'descr': '<f8', 'fortran_order': False, 'shape': (" << values.size() / columns << ", "
       << columns << "), }";
  std::string header = dict.str();
  const std::size_t preamble = 10;  // magic (6), version (2), header length (2)
  header.append(64 - ((preamble + header.size() + 1) % 64), ' ');
  header.push_back('\n');
  std::ofstream f(path, std::ios::binary);
  f.write("\x93NUMPY\x01\x00", 8);
  const auto length = static_cast<std::uint16_t>(header.size());
  const char length_le[2] = {static_cast<char>(length & 0xff), static_cast<char>(length >> 8)};
  f.write(length_le, 2);
  f.write(header.data(), static_cast<std::streamsize>(header.size()));
  f.write(reinterpret_cast<const char*>(values.data()),
          static_cast<std::streamsize>(values.size() * sizeof(double)));
  f.close();
  return static_cast<bool>(f);
}

// The .npy copies of a run folder's CSV files, in a temporary folder removed on destruction.
class SeriesCache {
 public:
  explicit SeriesCache(const fs::path& outdir) {
    std::error_code ec;
    if (!fs::exists(outdir / "metrics.json", ec)) return;  // a sweep folder: nothing to convert
    dir_ = fs::temp_directory_path(ec) / ("quadsmc-series-" + std::to_string(::getpid()));
    if (ec || !fs::create_directories(dir_, ec)) {
      dir_.clear();
      return;
    }
    std::vector<fs::path> csvs;
    for (const fs::directory_entry& e : fs::directory_iterator(outdir, ec))
      if (e.is_regular_file(ec) && e.path().extension() == ".csv") csvs.push_back(e.path());
    // One thread per file: the conversion is the step's largest cost after numpy's import.
    std::vector<std::thread> threads;
    threads.reserve(csvs.size());
    for (const fs::path& csv : csvs)
      threads.emplace_back([this, csv] { Convert(csv, dir_ / (csv.stem().string() + ".npy")); });
    for (std::thread& t : threads) t.join();
  }
  ~SeriesCache() {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  SeriesCache(const SeriesCache&) = delete;
  SeriesCache& operator=(const SeriesCache&) = delete;
  const fs::path& dir() const { return dir_; }

 private:
  // Any failure (an unreadable file, no memory) leaves no .npy: the script then reads the text.
  static void Convert(const fs::path& csv, const fs::path& npy) noexcept {
    try {
      std::error_code ec;
      std::string text(static_cast<std::size_t>(fs::file_size(csv, ec)), '\0');
      if (ec) return;
      std::ifstream in(csv, std::ios::binary);
      in.read(text.data(), static_cast<std::streamsize>(text.size()));
      std::size_t columns = 0;
      std::vector<double> values;
      if (in && ParseNumericCsv(text, columns, values) && values.size() % columns == 0 &&
          !WriteNpy(npy, columns, values))
        fs::remove(npy, ec);  // a short write (disk full): better no copy than a truncated one
    } catch (...) {
      std::error_code ec;
      fs::remove(npy, ec);
    }
  }

  fs::path dir_;
};

std::string& FormatsStorage() {
  static std::string formats;
  return formats;
}

}  // namespace

std::string CheckFigureFormats(const std::string& text) {
  if (scenario::IsFigureFormatList(text)) return "";
  return "'" + text + "': expected " + scenario::kFigureFormatsAllowed;
}

std::string PlotPython(const std::string& python_option) {
  if (!python_option.empty()) return python_option;
  if (const char* env = std::getenv("QUADSMC_PYTHON"); env != nullptr && *env != '\0') return env;
  return build::kPlotPython;
}

std::string PlotScript() {
  if (const char* env = std::getenv("QUADSMC_PLOT_SCRIPT"); env != nullptr && *env != '\0')
    return env;
  return build::kPlotScript;
}

PlotOutcome RunPlotStep(const std::filesystem::path& outdir, const std::string& python_option,
                        bool quiet, const std::string& formats) {
  PlotOutcome o;
  o.python = PlotPython(python_option);
  const std::string script = PlotScript();
  if (o.python.empty() || !Executable(o.python)) {
    o.status = PlotOutcome::Status::kNoInterpreter;
    o.message = "figures skipped: " +
                (o.python.empty() ? std::string("no Python with matplotlib was found at build time")
                                  : "Python interpreter '" + o.python + "' not found") +
                "; " + SkipHint(outdir);
    return o;
  }
  if (::access(script.c_str(), R_OK) != 0) {
    o.status = PlotOutcome::Status::kNoInterpreter;
    o.message = "figures skipped: plotting script " + script + " not found";
    return o;
  }
  const SeriesCache cache(outdir);
  std::vector<std::string> args = {o.python, script, outdir.string()};
  if (!formats.empty()) args.insert(args.end(), {"--formats", formats});
  if (!cache.dir().empty()) args.insert(args.end(), {"--series-cache", cache.dir().string()});
  if (quiet) args.emplace_back("--quiet");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, o.python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) {
    o.status = PlotOutcome::Status::kNoInterpreter;
    o.message = "figures skipped: cannot start '" + o.python + "'; " + SkipHint(outdir);
    return o;
  }
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0) {
    if (errno != EINTR) break;
  }
  o.exit_code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
  // Every folder (run, sweep, tune) gets report.md and report.html; figures only when asked.
  std::error_code ec;
  const bool report = std::filesystem::exists(outdir / "report.md", ec);
  const bool figures = !report || (!formats.empty() && formats != "none");
  if (o.exit_code == 0) {
    o.status = PlotOutcome::Status::kWritten;
    if (report)
      o.message = "report written to " + (outdir / "report.html").string() +
                  (figures ? ", figures (" + formats + ") to " + (outdir / "figures").string()
                           : std::string());
    else
      o.message = "figures written to " + (outdir / "figures").string();
  } else if (o.exit_code == kScriptNoMatplotlib) {
    o.status = PlotOutcome::Status::kNoMatplotlib;
    o.message = "figures skipped: '" + o.python + "' cannot import matplotlib" +
                (report ? " (report.md written without figures)" : "") + "; " + SkipHint(outdir);
  } else {
    o.status = PlotOutcome::Status::kFailed;
    o.message = "plotting failed: '" + o.python + " " + script + " " + outdir.string() +
                "' exited with code " + std::to_string(o.exit_code);
  }
  return o;
}

void AddFormatsOption(CLI::App& command) {
  command
      .add_option("--formats", FormatsStorage(),
                  "static figures besides report.html: png, pdf, svg, a comma-separated list "
                  "of them, or none (default: [output] formats, none, for a run; none for a "
                  "sweep or tune folder)")
      ->check(CLI::Validator(CheckFigureFormats, "FORMATS", "figure formats"))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

const std::string& PlotFormatsOption() { return FormatsStorage(); }

void AddPlotOptions(CLI::App& command, bool& no_plot, std::string& python) {
  command.add_flag("--no-plot", no_plot, "write neither report.html nor figures");
  command.add_option("--python", python, "Python interpreter for the report and the figures");
  AddFormatsOption(command);
}

std::string PlotOutputFolder(const std::filesystem::path& outdir, bool enabled,
                             const std::string& python_option, bool quiet, bool json,
                             std::ostream& err, const std::string& scenario_formats) {
  if (!enabled) return "disabled";
  const std::string& formats = PlotFormatsOption().empty() ? scenario_formats : PlotFormatsOption();
  const PlotOutcome p = RunPlotStep(outdir, python_option, quiet || json, formats);
  if (!quiet || p.status == PlotOutcome::Status::kFailed) err << "quadsmc: " << p.message << "\n";
  switch (p.status) {
    case PlotOutcome::Status::kWritten:
      return "written";
    case PlotOutcome::Status::kFailed:
      return "failed";
    default:
      return "skipped";
  }
}

}  // namespace quadsmc::cli
