#pragma once
/// @file What `quadsmc slurm` and `quadsmc tune --slurm` share: the checks of a job folder before
/// anything is written, the measured cost per flight, and sbatch run with its output captured.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "quadsmc/sweep/slurm.hpp"

namespace quadsmc::cli {

/// Flights flown to measure the cost per flight: two, so one unusual flight (a divergence ends
/// early) weighs half.
inline constexpr std::uint64_t kSlurmProbeFlights = 2;

/// A job folder that passed every check, or why it may not be written (nothing is then).
struct SlurmJobSetup {
  sweep::SlurmPaths paths;               ///< this binary and the job folder, absolute
  std::optional<std::filesystem::path> sbatch;  ///< on PATH, or none
  std::string problem;                   ///< "" when the job may be written
  int code = 0;                          ///< the exit code of the problem
};

/// Checks DIR (its path, that it may be written, that it is new, empty or this job's folder),
/// finds sbatch (required unless `dry_run`) and this binary. `command` prefixes the messages
/// ("slurm", "tune").
SlurmJobSetup CheckSlurmJob(const std::string& dir, const sweep::SlurmJob& job, bool dry_run,
                            const std::string& command);

/// The problem of a --flight-seconds value ("" when it is finite and > 0).
std::string FlightSecondsProblem(double seconds);

/// The cost per flight: `given` seconds when set, else measured by timing `fly`, which flies
/// `flights` flights (`which` names them, "samples 0 to 1") on one thread. A line on `err`
/// says so unless `quiet`.
sweep::FlightCost MeasureFlightCost(std::optional<double> given, std::uint64_t flights,
                                    const std::string& which, const std::function<void()>& fly,
                                    bool quiet, const std::string& command, std::ostream& err);

struct Captured {
  int code = 0;  ///< exit status; 128 + signal; 127 when it could not be started
  std::string out;
};

/// Runs `argv` (no shell: every path is one argument), its stdout captured, its stderr the
/// tool's own (sbatch's messages reach the user unchanged).
Captured RunCapturing(const std::vector<std::string>& argv);

/// The lines, each after `indent` and ended by a newline.
std::string JoinLines(const std::vector<std::string>& lines, const std::string& indent);

}  // namespace quadsmc::cli
