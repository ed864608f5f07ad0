#pragma once
// Shared helpers of the sweep and tune tests: the test scenario, temporary folders, file bytes,
// scripts and the binary run as a child.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace quadsmc::sweep::test {

inline std::filesystem::path DataFile(const std::string& name) {
  return std::filesystem::path(QUADSMC_SWEEP_TEST_DATA) / name;
}

inline std::string ReadBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void WriteBytes(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// Whether `text` holds `line` as one whole line.
inline bool HasLine(const std::string& text, const std::string& line) {
  return ("\n" + text).find("\n" + line + "\n") != std::string::npos;
}

/// The words, one a line (what a stand-in binary that prints its arguments writes).
inline std::string Lines(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) s += w + "\n";
  return s;
}

/// Runs `script` with bash in an environment of `env` assignments only (and a plain PATH), its
/// stdout sent to `out`; returns its exit status and that output.
inline std::pair<int, std::string> RunScript(const std::filesystem::path& script,
                                             const std::string& env,
                                             const std::filesystem::path& out) {
  const std::string cmd =
      "env -i PATH=/usr/bin:/bin " + env + " bash " + script.string() + " > " + out.string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadBytes(out)};
}

/// The `quadsmc` binary the tests run (nullptr when the CLI is not built).
#ifdef QUADSMC_CLI
inline constexpr const char* kCli = QUADSMC_CLI;
#else
inline constexpr const char* kCli = nullptr;
#endif

/// What a run of the binary gave: its exit code, stdout and stderr.
struct Result {
  int code;
  std::string out, err;
};

/// Starts `cli args...` with stdout and stderr sent to files (and PATH set to `path` when
/// given); returns its pid.
inline pid_t Spawn(const char* cli, const std::vector<std::string>& args,
                   const std::filesystem::path& out, const std::filesystem::path& err,
                   const char* path = nullptr) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, STDOUT_FILENO);
    ::dup2(e, STDERR_FILENO);
    if (path != nullptr) ::setenv("PATH", path, 1);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(cli));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(cli, argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Waits for the process; returns its exit code, or 128 + signal when a signal ended it.
inline int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

/// A test-name fragment from a description: "empty range" -> "empty_range".
inline std::string TestName(const std::string& what) {
  std::string out;
  for (const char c : what)
    out += (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ? c : '_';
  return out;
}

/// A fresh folder below the system temporary folder, removed with the object.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("quadsmc-sweep-" + tag + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& s) const { return path_ / s; }

 private:
  std::filesystem::path path_;
};

}  // namespace quadsmc::sweep::test
