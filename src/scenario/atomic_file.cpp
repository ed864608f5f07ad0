// Whole-or-nothing output files: a temporary in the same folder, then a rename; the temporaries
// of interrupted processes removed.
#include "quadsmc/scenario/atomic_file.hpp"

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstring>
#include <system_error>

namespace quadsmc::scenario {
namespace {

// The registry of temporaries read by the signal handler: fixed storage, lock-free flags, so
// registering never allocates and the handler touches nothing but these arrays.
enum SlotState : int { kFree = 0, kClaimed = 1, kFile = 2, kFolder = 3 };
constexpr std::size_t kSlots = 64;
std::array<std::atomic<int>, kSlots> g_slot_state{};
std::array<std::array<char, PATH_MAX>, kSlots> g_slot_path{};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads these flags");

extern "C" void RemoveTemporariesAndReraise(int signal_number) {
  const int saved_errno = errno;
  // Files first, then the folders they were in (rmdir removes only empty ones).
  for (const int kind : {kFile, kFolder}) {
    for (std::size_t i = 0; i < kSlots; ++i) {
      if (g_slot_state[i].load(std::memory_order_acquire) != kind) continue;
      if (kind == kFile)
        ::unlink(g_slot_path[i].data());
      else
        ::rmdir(g_slot_path[i].data());
    }
  }
  errno = saved_errno;
  // SA_RESETHAND restored the default action; the signal, blocked while this handler runs,
  // is delivered on return, so the process ends as it would have without the handler.
  ::raise(signal_number);
}

}  // namespace

TemporaryPath::TemporaryPath(const std::filesystem::path& path, bool folder) {
  const std::string& text = path.native();
  if (text.size() + 1 > PATH_MAX) return;
  for (std::size_t i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (!g_slot_state[i].compare_exchange_strong(expected, kClaimed, std::memory_order_acq_rel))
      continue;
    std::memcpy(g_slot_path[i].data(), text.c_str(), text.size() + 1);
    g_slot_state[i].store(folder ? kFolder : kFile, std::memory_order_release);
    slot_ = static_cast<int>(i);
    return;
  }
}

TemporaryPath& TemporaryPath::operator=(TemporaryPath&& other) noexcept {
  if (this != &other) {
    Release();
    slot_ = other.slot_;
    other.slot_ = -1;
  }
  return *this;
}

void TemporaryPath::Release() {
  if (slot_ < 0) return;
  g_slot_state[static_cast<std::size_t>(slot_)].store(kFree, std::memory_order_release);
  slot_ = -1;
}

void InstallTemporaryCleanup() {
  struct sigaction action {};
  action.sa_handler = RemoveTemporariesAndReraise;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  for (const int signal_number : {SIGINT, SIGTERM}) {
    struct sigaction previous {};
    ::sigaction(signal_number, &action, &previous);
    // A signal ignored on entry (nohup, a background job of a shell) stays ignored.
    if (previous.sa_handler == SIG_IGN) ::sigaction(signal_number, &previous, nullptr);
  }
}

std::string TemporaryName(std::string_view name) {
  return "." + std::string(name) + ".tmp-" + std::to_string(::getpid());
}

std::optional<pid_t> TemporaryOwner(std::string_view file_name) {
  constexpr std::string_view kMarker = ".tmp-";
  const std::size_t marker = file_name.rfind(kMarker);
  if (file_name.size() < 2 || file_name.front() != '.' || marker == std::string_view::npos ||
      marker < 2)
    return std::nullopt;
  const std::string_view digits = file_name.substr(marker + kMarker.size());
  pid_t pid = 0;
  const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
  if (digits.empty() || res.ec != std::errc() || res.ptr != digits.data() + digits.size() ||
      pid <= 0)
    return std::nullopt;
  return pid;
}

std::vector<std::string> RemoveStaleTemporaries(const std::filesystem::path& dir) {
  std::vector<std::string> removed;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::optional<pid_t> owner = TemporaryOwner(name);
    if (!owner || *owner == ::getpid()) continue;
    // kill(pid, 0) delivers nothing: ESRCH says no such process; EPERM, one of another user.
    if (::kill(*owner, 0) == 0 || errno != ESRCH) continue;
    std::error_code remove_ec;
    std::filesystem::remove_all(it->path(), remove_ec);
    if (!remove_ec) removed.push_back(name);
  }
  return removed;
}

void WriteFileAtomically(const std::filesystem::path& dir, const std::string& name,
                         const std::function<bool(std::FILE*)>& write) {
  const std::filesystem::path final_path = dir / name;
  // Same folder, so the rename stays on one file system and is atomic; the PID keeps two
  // processes writing into one folder apart and tells a later run whether its writer still runs.
  const std::filesystem::path tmp = dir / TemporaryName(name);
  // Registered before it exists: a signal at any point after fopen finds it.
  TemporaryPath registered(tmp);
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
