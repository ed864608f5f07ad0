// What the Slurm job writers share: the job folder's checks, the cost per flight, sbatch.
#include "slurm_job.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ostream>
#include <string_view>

#include "output_writers.hpp"
#include "quadsmc/common/validation.hpp"

namespace quadsmc::cli {
namespace {

namespace fs = std::filesystem;

/// The executable `name` on $PATH, or nullopt.
std::optional<fs::path> OnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::string_view rest(path);
  while (true) {
    const std::size_t colon = rest.find(':');
    const std::string_view entry = rest.substr(0, colon);
    if (!entry.empty()) {
      const fs::path candidate = fs::path(entry) / name;
      if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate))
        return candidate;
    }
    if (colon == std::string_view::npos) return std::nullopt;
    rest.remove_prefix(colon + 1);
  }
}

/// Peak resident memory of this process so far (getrusage reports KiB on Linux).
std::uint64_t PeakMemoryBytes() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<std::uint64_t>(u.ru_maxrss) * 1024;
}

}  // namespace

SlurmJobSetup CheckSlurmJob(const std::string& dir, const sweep::SlurmJob& job, bool dry_run,
                            const std::string& command) {
  SlurmJobSetup s;
  const auto fail = [&s, &command](const std::string& message, int code) {
    s.problem = command + ": " + message;
    s.code = code;
    return s;
  };
  s.paths.dir = fs::absolute(dir).lexically_normal();
  if (!s.paths.dir.has_filename()) s.paths.dir = s.paths.dir.parent_path();  // "DIR/"
  if (const std::string p = sweep::SlurmPathProblem(s.paths.dir); !p.empty())
    return fail("DIR: " + p, 2);
  if (auto problem = OutputFolderProblem(s.paths.dir)) return fail(*problem, 2);
  if (const std::string p = sweep::SlurmJobFolderProblem(s.paths.dir, job); !p.empty())
    return fail(p, 2);
  s.sbatch = OnPath("sbatch");
  if (!dry_run && !s.sbatch)
    return fail(
        "sbatch is not on PATH (no Slurm client here): nothing written; --dry-run writes the "
        "scripts and prints the commands to submit them where Slurm is",
        2);
  std::error_code ec;
  s.paths.quadsmc = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return fail("cannot find this quadsmc binary (/proc/self/exe): " + ec.message(), 1);
  return s;
}

std::string FlightSecondsProblem(double seconds) {
  if (std::isfinite(seconds) && seconds > 0) return "";
  return "--flight-seconds " + ShortestDouble(seconds) +
         ": must be finite and > 0 (wall seconds of one flight)";
}

sweep::FlightCost MeasureFlightCost(std::optional<double> given, std::uint64_t flights,
                                    const std::string& which, const std::function<void()>& fly,
                                    bool quiet, const std::string& command, std::ostream& err) {
  sweep::FlightCost cost;
  if (given) {
    cost.seconds = *given;
    cost.basis = "given (--flight-seconds)";
  } else {
    if (!quiet)
      err << "quadsmc: " << command << ": flying " << flights
          << (flights == 1 ? " flight" : " flights")
          << " here to measure the cost per flight (--flight-seconds skips it)\n";
    const auto t0 = std::chrono::steady_clock::now();
    fly();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cost.seconds = std::max(s / static_cast<double>(flights), 1e-6);
    cost.basis = "measured here, " + std::to_string(flights) + " flights (" + which +
                 ") on one thread; a diverged flight ends early and a cluster node may be "
                 "slower: --flight-seconds sets it";
  }
  cost.peak_memory_bytes = PeakMemoryBytes();
  return cost;
}

Captured RunCapturing(const std::vector<std::string>& argv) {
  Captured c;
  int fds[2];
  if (::pipe(fds) != 0) return {127, ""};
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return {127, ""};
  }
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    c.out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  c.code = WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
  return c;
}

std::string JoinLines(const std::vector<std::string>& lines, const std::string& indent) {
  std::string out;
  for (const std::string& l : lines) out += indent + l + "\n";
  return out;
}

}  // namespace quadsmc::cli
