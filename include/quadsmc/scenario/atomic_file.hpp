#pragma once
/// @file Whole-or-nothing output files, shared by every writer of results (`quadsmc run`'s
/// outputs, the sweep's samples.csv / summary.json / sweep.json): each file is written to a
/// temporary name in its own folder and renamed when complete, so a reader (or a process killed
/// part-way) never sees a file that looks whole but is not. Temporaries are named
/// `.NAME.tmp-PID`; the ones of a process interrupted by SIGINT or SIGTERM are removed on the
/// way out (InstallTemporaryCleanup), those of a process killed otherwise by the next writer
/// into the folder (RemoveStaleTemporaries).

#include <sys/types.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace quadsmc::scenario {

/// A result file or folder could not be read or written (the CLI's exit code 1).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes dir/name through dir/.name.tmp-PID and a rename: `write` fills the open temporary
/// file and returns false on a write error. On any failure the temporary is removed, dir/name
/// is left as it was, and IoError names the file and the system's reason. No fsync: the rename
/// keeps a file whole for any reader, even if the process is killed; a power cut may lose it
/// (outputs can be regenerated; fsync tripled the wall time of `quadsmc run`,
/// docs/performance.md).
void WriteFileAtomically(const std::filesystem::path& dir, const std::string& name,
                         const std::function<bool(std::FILE*)>& write);

/// The same for a text already in memory.
void WriteFileAtomically(const std::filesystem::path& dir, const std::string& name,
                         std::string_view content);

/// The name of this process's temporary for `name`: ".name.tmp-PID".
std::string TemporaryName(std::string_view name);

/// The PID of a temporary's name (".NAME.tmp-PID"), or nullopt for any other name.
std::optional<pid_t> TemporaryOwner(std::string_view file_name);

/// Installs SIGINT and SIGTERM handlers that remove every registered temporary (TemporaryPath)
/// and then end the process by the same signal, as its default action would. For programs (the
/// CLI), not libraries: it replaces the handlers in place (a signal ignored on entry stays
/// ignored).
void InstallTemporaryCleanup();

/// A path registered, while this object lives, for removal by the handlers of
/// InstallTemporaryCleanup: a file is unlinked, a folder removed once empty (after every file).
/// The registry is a fixed array read by the signal handler, so registration never allocates
/// and the handler only calls unlink and rmdir; a path that does not fit (or a full registry) is
/// simply not registered, and then left to RemoveStaleTemporaries.
class TemporaryPath {
 public:
  TemporaryPath() = default;
  explicit TemporaryPath(const std::filesystem::path& path, bool folder = false);
  ~TemporaryPath() { Release(); }
  TemporaryPath(TemporaryPath&& other) noexcept : slot_(other.slot_) { other.slot_ = -1; }
  TemporaryPath& operator=(TemporaryPath&& other) noexcept;
  TemporaryPath(const TemporaryPath&) = delete;
  TemporaryPath& operator=(const TemporaryPath&) = delete;

  /// Unregisters the path (it is kept: renamed into place, or removed by the caller).
  void Release();

 private:
  int slot_ = -1;
};

/// Removes the temporaries in `dir` (files and folders named ".NAME.tmp-PID") whose process no
/// longer runs on this machine: left by a process killed with SIGKILL or by a power cut. Those
/// of a live process are kept (it may be writing them). Returns the names removed.
std::vector<std::string> RemoveStaleTemporaries(const std::filesystem::path& dir);

}  // namespace quadsmc::scenario
