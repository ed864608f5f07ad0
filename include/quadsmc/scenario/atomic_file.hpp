#pragma once
/// @file Whole-or-nothing output files, shared by every writer of results (`quadsmc run`'s
/// outputs, the sweep's samples.csv / summary.json / sweep.json): each file is written to a
/// temporary name in its own folder and renamed when complete, so a reader (or a process killed
/// part-way) never sees a file that looks whole but is not.

#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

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

}  // namespace quadsmc::scenario
