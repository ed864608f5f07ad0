#pragma once
// Helpers of the CLI tests: run the built binary, read its files, fresh temporary folders.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace quadsmc::clitest {

namespace fs = std::filesystem;

inline std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// A fresh, empty folder for one test (under the build tree).
/// The process id is part of the name: ctest runs each test in its own process, in parallel.
inline fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::path(QUADSMC_TEST_TMP) / (name + "." + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline fs::path Source(const std::string& rel) { return fs::path(QUADSMC_SOURCE_DIR) / rel; }

inline std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

/// Runs `quadsmc ARGS...` in `cwd` (no plotting unless `env` asks), capturing stdout/stderr.
inline CommandResult RunCli(const std::vector<std::string>& args, const fs::path& cwd,
                            const std::string& env = "") {
#ifndef QUADSMC_CLI
  (void)args;
  (void)cwd;
  (void)env;
  ADD_FAILURE() << "the quadsmc binary is not built (QUADSMC_BUILD_CLI=OFF)";
  return {};
#else
  const fs::path out = cwd / ".stdout", err = cwd / ".stderr";
  std::string cmd = "cd " + ShellQuote(cwd.string()) + " && " + env + " " + ShellQuote(QUADSMC_CLI);
  for (const std::string& a : args) cmd += " " + ShellQuote(a);
  cmd += " > " + ShellQuote(out.string()) + " 2> " + ShellQuote(err.string()) + " < /dev/null";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(out);
  r.err = ReadText(err);
  fs::remove(out);
  fs::remove(err);
  return r;
#endif
}

/// Starts `quadsmc ARGS...` in `cwd` without waiting, stdout and stderr to cwd/.stdout and
/// cwd/.stderr; returns its pid (for a test that signals it part-way).
inline pid_t SpawnCli(const std::vector<std::string>& args, const fs::path& cwd) {
#ifndef QUADSMC_CLI
  (void)args;
  (void)cwd;
  ADD_FAILURE() << "the quadsmc binary is not built (QUADSMC_BUILD_CLI=OFF)";
  return -1;
#else
  const std::string out = (cwd / ".stdout").string(), err = (cwd / ".stderr").string();
  std::vector<std::string> argv_text = {QUADSMC_CLI};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || ::chdir(cwd.c_str()) != 0) ::_exit(127);
    ::dup2(o, STDOUT_FILENO);
    ::dup2(e, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
#endif
}

/// Waits for a process started by SpawnCli: its exit code, or 128 + the signal that ended it.
inline int WaitCli(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
}

/// Files (not folders) below `dir`, relative names, sorted.
inline std::vector<std::string> ListFiles(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

/// Every entry below `dir`, files and folders, relative names, sorted.
inline std::vector<std::string> ListEntries(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace quadsmc::clitest
