#include "plot_step.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <ostream>
#include <vector>

#include "build_info.hpp"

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

}  // namespace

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
                        bool quiet) {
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
  std::vector<std::string> args = {o.python, script, outdir.string()};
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
  // A run folder gets a report as well; a sweep folder (samples.csv, summary.json) figures only.
  std::error_code ec;
  const bool report = std::filesystem::exists(outdir / "report.md", ec);
  if (o.exit_code == 0) {
    o.status = PlotOutcome::Status::kWritten;
    o.message = "figures " + std::string(report ? "and report " : "") + "written to " +
                (outdir / "figures").string() +
                (report ? " and " + (outdir / "report.html").string() : std::string());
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

void AddPlotOptions(CLI::App& command, bool& no_plot, std::string& python) {
  command.add_flag("--no-plot", no_plot, "do not draw figures");
  command.add_option("--python", python, "Python interpreter for the figures");
}

std::string PlotOutputFolder(const std::filesystem::path& outdir, bool enabled,
                             const std::string& python_option, bool quiet, bool json,
                             std::ostream& err) {
  if (!enabled) return "disabled";
  const PlotOutcome p = RunPlotStep(outdir, python_option, quiet || json);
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
