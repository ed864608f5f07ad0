// End-to-end tests of what `quadsmc run`, `sweep` and `merge` leave in their output folders and
// how they fail: the memory bound without CSVs, temporaries of interrupted runs, stale outputs
// of an earlier run, a damaged sweep journal, merge onto a shard, an unwritable folder; and the
// command line's own help (exit codes) and "did you mean".
#include <signal.h>
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <thread>

#include "cli_test_helpers.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define QUADSMC_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define QUADSMC_TEST_ASAN 1
#endif
#endif

namespace quadsmc::clitest {
namespace {

using nlohmann::json;

std::string Paper() { return Source("scenarios/paper.toml").string(); }
std::string SmallSweep() { return Source("tests/sweep/data/small.toml").string(); }

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The entries below `dir` whose name is a temporary (".NAME.tmp-PID").
std::vector<std::string> Temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  for (const std::string& e : ListEntries(dir))
    if (Contains(e, ".tmp-")) t.push_back(e);
  return t;
}

/// A process id that no process has: a child that has exited and been reaped.
pid_t DeadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

// ---------------------------------------------------------------------------------------------
// The memory bound

// 1e9 steps without a log still keep 32 bytes per step for the spectral share: `check` and
// `run` refuse it up front, naming the metrics, and do not suggest `output.csv = false` (it is
// off already).
TEST(OutputFolders, TheMemoryCheckCountsTheMetricsHistoryWithCsvOff) {
  const fs::path d = FreshDir("memory_csv_off");
  const std::vector<std::string> set = {
      "--set", "simulation.step=1e-9", "--set", "simulation.control_period=1e-9",
      "--set", "output.csv=false",     "--set", "simulation.duration=1"};
  std::vector<std::string> check = {"check", Paper()};
  check.insert(check.end(), set.begin(), set.end());
  const CommandResult c = RunCli(check, d);
  EXPECT_EQ(c.exit_code, 2) << c.err;
  EXPECT_TRUE(Contains(c.err, "output.memory_limit_mib = 2048")) << c.err;
  EXPECT_TRUE(Contains(c.err, "metrics ")) << c.err;
  EXPECT_TRUE(Contains(c.err, "1000000001 steps")) << c.err;
  EXPECT_FALSE(Contains(c.err, "output.csv = false")) << c.err;

  std::vector<std::string> run = {"--json", "run", Paper(), "--out", "o", "--no-plot"};
  run.insert(run.end(), set.begin(), set.end());
  const CommandResult r = RunCli(run, d);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["exit_code"], 2);
  EXPECT_TRUE(Contains(j["error"].get<std::string>(), "metrics ")) << r.out;
  EXPECT_FALSE(fs::exists(d / "o"));

  // The paper's run, without CSVs, is well inside the limit.
  const CommandResult ok = RunCli({"check", Paper(), "--set", "output.csv=false"}, d);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// An allocation that fails anyway (here: a limit on the address space below what a run that
// raised its memory limit needs) is a clear error with exit code 1 and, with --json, the error
// object; no output folder is left.
TEST(OutputFolders, AnAllocationFailureIsAClearErrorAndAJsonObject) {
#ifdef QUADSMC_TEST_ASAN
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit allows";
#else
  const fs::path d = FreshDir("bad_alloc");
  const CommandResult r =
      RunCli({"--json", "run", Paper(), "--out", "o", "--no-plot", "--set", "simulation.step=1e-8",
              "--set", "simulation.control_period=1e-8", "--set", "simulation.duration=1", "--set",
              "output.csv=false", "--set", "output.memory_limit_mib=100000"},
             d, "ulimit -v 1000000;");  // 1 GB; the run's metrics need 3.2 GB
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "quadsmc: out of memory")) << r.err;
  EXPECT_FALSE(Contains(r.err, "quadsmc: error: std::bad_alloc")) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["exit_code"], 1);
  EXPECT_TRUE(Contains(j["error"].get<std::string>(), "out of memory")) << r.out;
  EXPECT_FALSE(fs::exists(d / "o"));
#endif
}

// ---------------------------------------------------------------------------------------------
// Temporaries of interrupted runs

// SIGINT while the CSVs are written: the process ends by the signal and no temporary (file or
// staging folder) is left, nor any file that would look like a result.
TEST(OutputFolders, SigintWhileWritingRemovesTheTemporaries) {
  const fs::path d = FreshDir("sigint");
  // 30 s at h = 0.2 ms: a 150001-row CSV (~130 MB), written for long enough to be caught.
  const std::vector<std::string> args = {"run",           Paper(),
                                         "--out",         "o",
                                         "--no-plot",     "-q",
                                         "--controllers", "asosmc",
                                         "--set",         "simulation.step=0.0002",
                                         "--set",         "simulation.control_period=0.0002",
                                         "--set",         "simulation.duration=30"};
  bool caught = false;
  for (int attempt = 0; attempt < 3 && !caught; ++attempt) {
    fs::remove_all(d / "o");
    const pid_t pid = SpawnCli(args, d);
    ASSERT_GT(pid, 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    int status = 0;
    bool ended = false;
    while (Temporaries(d / "o").empty() && std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        ended = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (ended) continue;  // it finished between two polls: try again
    ASSERT_EQ(::kill(pid, SIGINT), 0);
    const int code = WaitCli(pid);
    if (code == 0) continue;
    EXPECT_EQ(code, 128 + SIGINT);
    caught = true;
  }
  ASSERT_TRUE(caught) << "the run always finished before the signal";
  EXPECT_EQ(Temporaries(d / "o"), std::vector<std::string>{});
  EXPECT_EQ(ListFiles(d / "o"), std::vector<std::string>{}) << "a half-written run left files";
  fs::remove_all(d);  // the CSV is large
}

// Temporaries of a process that no longer runs (SIGKILL, a power cut) are removed by the next
// run into the folder; those of a live process are kept (it may be writing them).
TEST(OutputFolders, ARunRemovesStaleTemporariesOfDeadProcessesOnly) {
  const fs::path d = FreshDir("stale_temporaries");
  const std::string dead = std::to_string(DeadPid());
  const std::string live = std::to_string(::getpid());
  fs::create_directories(d / "o" / (".run.tmp-" + dead));
  WriteText(d / "o" / (".run.tmp-" + dead) / "asosmc.csv", "t\n");
  WriteText(d / "o" / (".asosmc.csv.tmp-" + dead), "t,x\n0,");
  WriteText(d / "o" / (".metrics.json.tmp-" + live), "{");
  const CommandResult r = RunCli({"run", Paper(), "--out", "o", "--no-plot", "--controllers",
                                  "asosmc", "--set", "simulation.duration=1"},
                                 d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Temporaries(d / "o"), std::vector<std::string>{".metrics.json.tmp-" + live});
  EXPECT_TRUE(Contains(r.err, "removed o/.asosmc.csv.tmp-" + dead)) << r.err;
  EXPECT_TRUE(Contains(r.err, "removed o/.run.tmp-" + dead)) << r.err;
}

// ---------------------------------------------------------------------------------------------
// Stale outputs and folders of the other kind of job

// A run replaces the previous run's outputs as a whole: the files its manifest lists and the
// figures and report are gone, the new ones are in place; files quadsmc did not write stay.
TEST(OutputFolders, ARerunLeavesNothingOfThePreviousRun) {
  const fs::path d = FreshDir("stale_outputs");
  const CommandResult first = RunCli(
      {"run", Paper(), "--out", "o", "--no-plot", "-q", "--set", "simulation.duration=1"}, d);
  ASSERT_TRUE(first.exit_code == 0 || first.exit_code == 3) << first.err;
  ASSERT_TRUE(fs::exists(d / "o" / "csmc.csv"));
  fs::create_directories(d / "o" / "figures");
  WriteText(d / "o" / "figures" / "fig4_states.png", "old figure");
  WriteText(d / "o" / "report.md", "old report");
  WriteText(d / "o" / "notes.txt", "mine");

  const CommandResult again = RunCli({"run", Paper(), "--out", "o", "--no-plot", "-q",
                                      "--controllers", "asosmc", "--set", "simulation.duration=1"},
                                     d);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(ListEntries(d / "o"),
            (std::vector<std::string>{"asosmc.csv", "manifest.json", "metrics.csv", "metrics.json",
                                      "notes.txt"}));
  const json m = json::parse(ReadText(d / "o" / "metrics.json"));
  ASSERT_EQ(m["runs"].size(), 1u);
  EXPECT_EQ(m["runs"][0]["controller"], "asosmc");
}

TEST(OutputFolders, ARunRefusesASweepFolderAndASweepARunFolder) {
  const fs::path d = FreshDir("folder_kinds");
  fs::create_directories(d / "s");
  WriteText(d / "s" / "journal.csv", "# quadsmc sweep journal 1\n");
  const CommandResult run =
      RunCli({"run", Paper(), "--out", "s", "--no-plot", "--set", "simulation.duration=1"}, d);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(Contains(run.err,
                       "'s' is the output folder of a quadsmc sweep (it holds "
                       "journal.csv)"))
      << run.err;
  EXPECT_EQ(ListFiles(d / "s"), std::vector<std::string>{"journal.csv"});

  const CommandResult made = RunCli({"run", Paper(), "--out", "r", "--no-plot", "-q",
                                     "--controllers", "asosmc", "--set", "simulation.duration=1"},
                                    d);
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const std::vector<std::string> before = ListFiles(d / "r");
  const CommandResult sweep = RunCli({"sweep", SmallSweep(), "--out", "r", "--no-plot"}, d);
  EXPECT_EQ(sweep.exit_code, 2) << sweep.err;
  EXPECT_TRUE(Contains(sweep.err,
                       "'r' is the output folder of a quadsmc run (it holds "
                       "manifest.json)"))
      << sweep.err;
  EXPECT_EQ(ListFiles(d / "r"), before) << "the sweep wrote into the run's folder";
}

// ---------------------------------------------------------------------------------------------
// Sweeps: a damaged journal, merge onto a shard

// A resume says how many journal rows it dropped, from which line and why, on stderr and in the
// --json summary; the samples are flown again, so the outputs equal an undamaged sweep's.
TEST(OutputFolders, AResumeSaysWhichJournalRowsItDropped) {
  const fs::path d = FreshDir("damaged_journal");
  const std::vector<std::string> sweep = {"sweep",     SmallSweep(), "--out",           "s",
                                          "--no-plot", "--set",      "sweep.samples=4", "-q"};
  ASSERT_EQ(RunCli(sweep, d).exit_code, 0);
  const std::string samples = ReadText(d / "s" / "samples.csv");
  // Lines 1-2 are the identity and the header; rows are lines 3-6. Damage line 4.
  std::string journal = ReadText(d / "s" / "journal.csv");
  std::size_t pos = 0;
  for (int line = 1; line < 4; ++line) pos = journal.find('\n', pos) + 1;
  journal[pos + 2] = journal[pos + 2] == '9' ? '8' : '9';
  WriteText(d / "s" / "journal.csv", journal);

  std::vector<std::string> json_sweep = {"--json"};
  json_sweep.insert(json_sweep.end(), sweep.begin(), sweep.end());
  const CommandResult r = RunCli(json_sweep, d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.err,
                       "s/journal.csv: dropped 3 rows from line 4 on: line 4 fails its "
                       "checksum (torn or edited); their samples are flown again"))
      << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["journal_dropped"]["rows"], 3);
  EXPECT_EQ(j["journal_dropped"]["first_line"], 4);
  EXPECT_TRUE(Contains(j["journal_dropped"]["reason"].get<std::string>(), "checksum")) << r.out;
  EXPECT_EQ(ReadText(d / "s" / "samples.csv"), samples);

  // An undamaged journal: nothing said, the summary is summary.json's bytes.
  const CommandResult clean = RunCli(json_sweep, d);
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  EXPECT_FALSE(Contains(clean.err, "dropped")) << clean.err;
  EXPECT_EQ(clean.out, ReadText(d / "s" / "summary.json"));
}

TEST(OutputFolders, MergeRefusesToWriteOntoOneOfItsShards) {
  const fs::path d = FreshDir("merge_onto_shard");
  for (const char* shard : {"0/2", "1/2"}) {
    const CommandResult r =
        RunCli({"sweep", SmallSweep(), "--out", std::string("s") + shard[0], "--shard", shard,
                "--set", "sweep.samples=4", "--no-plot", "-q"},
               d);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::vector<std::string> before = ListFiles(d / "s0");
  const std::string samples = ReadText(d / "s0" / "samples.csv");
  for (const char* out : {"s0", "./s0/"}) {
    const CommandResult m = RunCli({"merge", "s0", "s1", "--out", out, "--no-plot"}, d);
    EXPECT_EQ(m.exit_code, 2) << out << ": " << m.err;
    EXPECT_TRUE(Contains(m.err, "is one of the shard folders (s0)")) << m.err;
  }
  EXPECT_EQ(ListFiles(d / "s0"), before);
  EXPECT_EQ(ReadText(d / "s0" / "samples.csv"), samples);
  const CommandResult ok = RunCli({"merge", "s0", "s1", "--out", "m", "--no-plot", "-q"}, d);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// ---------------------------------------------------------------------------------------------
// An output folder that cannot be written

/// Makes `dir` unwritable (mode 0555; as root, whom modes do not stop, the immutable attribute)
/// and back on destruction. `ok` is false where neither works here.
class Unwritable {
 public:
  explicit Unwritable(const fs::path& dir) : dir_(dir) {
    fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read |
                              fs::perms::others_exec);
    if (::geteuid() == 0)
      immutable_ =
          std::system(("chattr +i " + ShellQuote(dir_.string()) + " 2>/dev/null").c_str()) == 0;
    ok = ::access(dir_.c_str(), W_OK) != 0;
  }
  ~Unwritable() {
    if (immutable_) (void)std::system(("chattr -i " + ShellQuote(dir_.string())).c_str());
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
  }
  bool ok = false;

 private:
  fs::path dir_;
  bool immutable_ = false;
};

TEST(OutputFolders, RunAndSweepRefuseAnUnwritableFolderAlike) {
  const fs::path d = FreshDir("read_only");
  fs::create_directories(d / "o");
  const Unwritable guard(d / "o");
  if (!guard.ok) GTEST_SKIP() << "no way to make a folder unwritable here";
  const std::string reason = ::geteuid() == 0 ? std::strerror(EPERM) : std::strerror(EACCES);
  const CommandResult run = RunCli({"run", Paper(), "--out", "o", "--no-plot"}, d);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(Contains(run.err, "output folder 'o' is not writable: " + reason)) << run.err;
  const CommandResult sweep =
      RunCli({"--json", "sweep", SmallSweep(), "--out", "o", "--no-plot"}, d);
  EXPECT_EQ(sweep.exit_code, 2) << sweep.err;
  EXPECT_TRUE(Contains(sweep.err, "output folder 'o' is not writable: " + reason)) << sweep.err;
  EXPECT_EQ(json::parse(sweep.out)["exit_code"], 2);
}

// ---------------------------------------------------------------------------------------------
// The command line

/// The exit codes a --help footer lists ("Exit codes: 0 ...; 3 ...; 2 ...; 1 ...").
std::set<int> ListedExitCodes(const std::string& help) {
  const std::size_t at = help.find("Exit codes:");
  if (at == std::string::npos) return {};
  const std::string footer = help.substr(at, help.find('\n', at) - at);
  std::set<int> codes;
  const std::regex code(R"((?:: |; )(\d) )");
  for (auto it = std::sregex_iterator(footer.begin(), footer.end(), code);
       it != std::sregex_iterator(); ++it)
    codes.insert(std::stoi((*it)[1]));
  return codes;
}

TEST(OutputFolders, EachCommandsHelpListsOnlyItsOwnExitCodes) {
  const fs::path d = FreshDir("help_exit_codes");
  const std::set<int> usual = {0, 1, 2};
  const std::vector<std::pair<std::string, std::set<int>>> expected = {
      {"run", {0, 1, 2, 3}}, {"check", usual}, {"list", usual},  {"equations", usual},
      {"plot", usual},       {"sweep", usual}, {"merge", usual}, {"stability", usual}};
  for (const auto& [command, codes] : expected) {
    const CommandResult h = RunCli({command, "--help"}, d);
    ASSERT_EQ(h.exit_code, 0) << command;
    EXPECT_EQ(ListedExitCodes(h.out), codes) << command << ":\n" << h.out;
    if (command != "run") {
      EXPECT_FALSE(Contains(h.out, "diverged")) << command;
    }
  }
}

TEST(OutputFolders, UnknownCommandsAndOptionsGetADidYouMean) {
  const fs::path d = FreshDir("did_you_mean");
  const CommandResult command = RunCli({"rn", Paper()}, d);
  EXPECT_EQ(command.exit_code, 2);
  EXPECT_TRUE(Contains(command.err, "unknown command 'rn'; did you mean 'run'?")) << command.err;
  const CommandResult option = RunCli({"run", Paper(), "--outt", "x"}, d);
  EXPECT_EQ(option.exit_code, 2);
  EXPECT_TRUE(Contains(option.err, "unknown option '--outt' of run; did you mean '--out'?"))
      << option.err;
  const CommandResult sweep = RunCli({"sweep", SmallSweep(), "--thread", "2"}, d);
  EXPECT_EQ(sweep.exit_code, 2);
  EXPECT_TRUE(Contains(sweep.err, "did you mean '--threads'?")) << sweep.err;
  const CommandResult far = RunCli({"fly"}, d);
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_TRUE(Contains(far.err, "unknown command 'fly'")) << far.err;
  EXPECT_FALSE(Contains(far.err, "did you mean")) << far.err;
  EXPECT_FALSE(fs::exists(d / "x"));
}

}  // namespace
}  // namespace quadsmc::clitest
