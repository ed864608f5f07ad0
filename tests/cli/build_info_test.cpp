// The build facts of the binary: the manifest's git_commit is the commit the binary was built
// from, read at build time (app/git_commit.cmake), not at configure time.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_test_helpers.hpp"

namespace quadsmc::clitest {
namespace {

/// stdout of a shell command, trailing newline removed; nullopt when it exits non-zero.
std::optional<std::string> Capture(const std::string& command) {
  FILE* pipe = ::popen((command + " 2>/dev/null").c_str(), "r");
  if (pipe == nullptr) return std::nullopt;
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  const int status = ::pclose(pipe);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

/// `git rev-parse HEAD` of the source folder when it is the top of a git checkout (what
/// git_commit.cmake requires too), else nullopt.
std::optional<std::string> SourceHead() {
  const std::string git = "git -C " + ShellQuote(QUADSMC_SOURCE_DIR) + " ";
  const auto top = Capture(git + "rev-parse --show-toplevel");
  if (!top) return std::nullopt;
  std::error_code ec;
  if (fs::canonical(*top, ec) != fs::canonical(QUADSMC_SOURCE_DIR, ec)) return std::nullopt;
  return Capture(git + "rev-parse --verify HEAD");
}

TEST(BuildInfo, ManifestGitCommitIsTheCheckoutsHead) {
  const auto head = SourceHead();
  if (!head) GTEST_SKIP() << QUADSMC_SOURCE_DIR << " is not a git checkout (or git is missing)";
  ASSERT_EQ(head->size(), 40u) << *head;

  const fs::path d = FreshDir("build_info");
  WriteText(d / "tiny.toml",
            "[simulation]\nduration = 0.1\nstep = 0.005\ncontrol_period = 0.005\n"
            "[output]\ncsv = false\nplot = false\n[[controllers]]\npreset = \"asosmc\"\n");
  const CommandResult r = RunCli({"run", "tiny.toml", "--out", "out", "--no-plot", "-q"}, d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(ReadText(d / "out" / "manifest.json"));
  EXPECT_EQ(m["git_commit"].get<std::string>(), *head)
      << "the binary was built from another commit than the checkout's HEAD: rebuild it (the "
         "commit is read at build time, app/git_commit.cmake)";

  const CommandResult v = RunCli({"--version"}, d);
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out.rfind("quadsmc ", 0), 0u) << v.out;
  EXPECT_NE(v.out.find(" (git " + *head), std::string::npos) << v.out;
  // The manifest and --version tell the same build fact, and a checkout whose tracked files
  // match HEAD now (a fresh clone, as in CI) was clean when the binary was built from HEAD.
  ASSERT_TRUE(m["git_dirty"].is_boolean()) << m.dump();
  EXPECT_EQ(m["git_dirty"].get<bool>(), v.out.find("with uncommitted changes") != std::string::npos)
      << v.out;
  const std::string git = "git -C " + ShellQuote(QUADSMC_SOURCE_DIR) + " ";
  const auto changes = Capture(git + "--no-optional-locks status --porcelain --untracked-files=no");
  if (changes && changes->empty()) {
    EXPECT_FALSE(m["git_dirty"].get<bool>())
        << "the tracked files match HEAD, yet the binary says it was built from a modified tree: "
           "rebuild it (app/git_commit.cmake)";
  }
}

}  // namespace
}  // namespace quadsmc::clitest
