// Whole-or-nothing output files: a temporary in the same folder, then a rename.
#include "quadsmc/scenario/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace quadsmc::scenario {

void WriteFileAtomically(const std::filesystem::path& dir, const std::string& name,
                         const std::function<bool(std::FILE*)>& write) {
  const std::filesystem::path final_path = dir / name;
  // Same folder, so the rename stays on one file system and is atomic; the PID keeps two
  // processes writing into one folder apart.
  const std::filesystem::path tmp = dir / ("." + name + ".tmp-" + std::to_string(::getpid()));
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw IoError("cannot write " + tmp.string() + ": " + std::strerror(errno));
  const bool ok = write(f);
  const bool flushed = std::fflush(f) == 0;
  const int saved_errno = errno;
  const bool closed = std::fclose(f) == 0;
  std::error_code ec;
  if (!ok || !flushed || !closed) {
    const int reason = closed ? saved_errno : errno;
    std::filesystem::remove(tmp, ec);
    throw IoError("cannot write " + tmp.string() + ": " + std::strerror(reason));
  }
  std::filesystem::rename(tmp, final_path, ec);
  if (ec) {
    const std::string reason = ec.message();
    std::filesystem::remove(tmp, ec);
    throw IoError("cannot rename " + tmp.string() + " to " + final_path.string() + ": " + reason);
  }
}

void WriteFileAtomically(const std::filesystem::path& dir, const std::string& name,
                         std::string_view content) {
  WriteFileAtomically(dir, name, [content](std::FILE* f) {
    return std::fwrite(content.data(), 1, content.size(), f) == content.size();
  });
}

}  // namespace quadsmc::scenario
