// Fault injection (docs/experiments.md, "Crash safety"): every write, copy,
// link, rename and remove step of `run --resume` and of `export`, enumerated
// from the binary's own step log (MAPMAKER_FAULT_LOG), is failed in turn by a
// kill, by ENOSPC and by EACCES (MAPMAKER_FAULT_AT, fault_injection.hpp). After
// each: the folder holds the previous complete result byte for byte, or the
// new one whole; an error is a named exit 1, never an abort, with no temporary
// left behind; and the command run again ends with the results of an
// uninterrupted run. Also: two concurrent writers, and a real write error
// (a file-size limit) inside CFITSIO.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "run_mapmaker.hpp"

namespace {

namespace fs = std::filesystem;
using mm::test::read_tsv;
using mm::test::slurp;

using Files = std::map<std::string, std::string>;  // path relative to the folder → bytes

struct Child {
  int exit_status = -1;  // -1: ended by a signal
  int signal = 0;
  std::string output;  // stdout and stderr
};

// Open MPI's singleton start without its daemon: a tenth of the start-up time.
// One thread: the problem is tiny, and the tests run beside others.
const std::vector<std::string> kFastMpi{"OMPI_MCA_ess_singleton_isolated=1", "OMPI_MCA_pml=ob1",
                                        "OMPI_MCA_btl=self", "OMP_NUM_THREADS=1"};

// Starts build/bin/mapmaker in cwd with env added, its output to log.
pid_t start(const fs::path& cwd, const std::vector<std::string>& args, const std::vector<std::string>& env,
            const fs::path& log, long file_size_limit = 0) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  if (::chdir(cwd.c_str()) != 0) ::_exit(127);
  for (const auto& e : kFastMpi) ::putenv(const_cast<char*>(e.c_str()));
  // Each child its own session directory, in its scratch folder: isolated
  // singletons all take job family 0, and one that finishes removes
  // /tmp/ompi.HOST.UID/jf.0 while another starts in it (orte_init fails:
  // seen with the FaultInjection tests run three at a time). Leaked: the
  // child replaces itself below.
  auto* session = new std::string("OMPI_MCA_orte_tmpdir_base=");
  session->append(cwd.string());
  ::putenv(session->data());
  for (const auto& e : env) ::putenv(const_cast<char*>(e.c_str()));
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(fd, 1);
  ::dup2(fd, 2);
  if (file_size_limit > 0) {  // writes past it fail with EFBIG: mapmaker ignores SIGXFSZ itself
    const rlimit lim{static_cast<rlim_t>(file_size_limit), static_cast<rlim_t>(file_size_limit)};
    ::setrlimit(RLIMIT_FSIZE, &lim);
  }
  std::vector<char*> argv{const_cast<char*>(MAPMAKER_BINARY), const_cast<char*>("--log-level"),
                          const_cast<char*>("warn")};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(MAPMAKER_BINARY, argv.data());
  ::_exit(127);
}

Child finish(pid_t pid, const fs::path& log) {
  int st = 0;
  ::waitpid(pid, &st, 0);
  Child c;
  if (WIFEXITED(st)) {
    c.exit_status = WEXITSTATUS(st);
  } else {
    c.signal = WTERMSIG(st);
  }
  c.output = slurp(log);
  return c;
}

Child run(const fs::path& cwd, const std::vector<std::string>& args, const std::vector<std::string>& env = {},
          long file_size_limit = 0) {
  const fs::path log = cwd / "child.log";
  return finish(start(cwd, args, env, log, file_size_limit), log);
}

// Every regular file under root, but the lock (it names its last holder),
// partial tables (progress of a sweep, no part of a result) and temporaries.
Files files_of(const fs::path& root, bool with_journal) {
  Files f;
  if (!fs::exists(root)) return f;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && name == "journal" && !with_journal) {
      it.disable_recursion_pending();
      continue;
    }
    // (Temporaries a kill leaves are counted by leftovers().)
    if (!it->is_regular_file() || name == ".lock" || name.ends_with(".partial") || name.find(".tmp.") != std::string::npos)
      continue;
    f[fs::relative(it->path(), root).string()] = slurp(it->path());
  }
  return f;
}

// A result as an uninterrupted run would make it again: runs.tsv without its
// timings and memory, FITS maps without their creation date.
Files deterministic(Files f) {
  for (auto& [name, bytes] : f) {
    if (name.ends_with(".fits"))
      for (std::size_t at = bytes.find("DATE    = '"); at != std::string::npos; at = bytes.find("DATE    = '", at + 1))
        bytes.replace(at + 11, 19, std::string(19, '*'));
    if (name == "runs.tsv") {
      std::vector<std::vector<std::string>> rows;
      std::string line, out;
      std::istringstream in(bytes);
      std::vector<bool> timing;
      while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::istringstream ls(line);
        for (std::string c; std::getline(ls, c, '\t');) cells.push_back(c);
        if (timing.empty())
          for (const auto& c : cells) timing.push_back(c.ends_with("_s") || c.ends_with("_ms") || c.starts_with("peak_"));
        for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "\t" : "") + (timing[i] && !out.empty() ? "*" : cells[i]);
        out += '\n';
      }
      bytes = out;
    }
  }
  return f;
}

// One line per file, "NAME BYTES HASH": what the checks compare, short enough to print.
std::string summary(const Files& f) {
  std::string s;
  for (const auto& [name, bytes] : f)
    s += name + " " + std::to_string(bytes.size()) + " " + std::to_string(std::hash<std::string>{}(bytes)) + "\n";
  return s;
}

// Temporaries and staging folders of folder `name` in parent, and anywhere under it.
std::vector<std::string> leftovers(const fs::path& parent, const std::string& name) {
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(parent))
    if (e.path().filename().string().starts_with("." + name + ".staging.")) left.push_back(e.path().string());
  if (fs::exists(parent / name))
    for (const auto& e : fs::recursive_directory_iterator(parent / name)) {
      const std::string n = e.path().filename().string();
      if (n.find(".tmp.") != std::string::npos || n.starts_with(".staging.")) left.push_back(e.path().string());
    }
  return left;
}

struct Step {
  std::string kind, path;
};

// The steps a command takes, from its MAPMAKER_FAULT_LOG.
std::vector<Step> steps_of(const fs::path& log) {
  std::vector<Step> steps;
  for (const auto& row : read_tsv(log)) steps.push_back({row.at(1), row.at(2)});
  return steps;
}

void copy_folder(const fs::path& from, const fs::path& to) {
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

class FaultInjection : public mm::test::ScratchDirTest {
 protected:
  FaultInjection() : ScratchDirTest("fault") {}
  void SetUp() override {
    ScratchDirTest::SetUp();
    // Two runs; the new sweep shares one with the previous (resumed from the
    // journal) and solves the other.
    std::ofstream(dir_ / "tiny.yaml") << "name: tiny\nseed: 5\n"
                                         "scan: {nside: 16, polariser: fast, grid: {lines: 12, passes: 2}}\n"
                                         "sky: {nside: 16, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
                                         "solver: {lambda_t: 64}\noutput: {maps: true, plots: false}\n"
                                         "sweep:\n  noise.fknee_hz: [0.5, 1.0]\n";
  }
  const std::vector<std::string> previous_{"run", "tiny.yaml", "--out", "out"};
  const std::vector<std::string> next_{"run", "tiny.yaml", "--out", "out", "--resume", "--set",
                                       "sweep.noise.fknee_hz=[1.0, 2.0]"};

  // run --resume failed at every step, by the actions in turn; the checks
  // after each (and, after a kill, --resume run again: a kill leaves another
  // state at every step; an error leaves the previous one, resumed at the end).
  void fail_every_run_step(const std::vector<std::string>& actions) {
    // The uninterrupted run, and the previous complete result each attempt starts from.
    std::vector<std::string> ref = next_;
    ref[3] = "ref";
    ASSERT_EQ(run(dir_, ref).exit_status, 0);
    const Files want = deterministic(files_of(dir_ / "ref", false));
    ASSERT_EQ(run(dir_, previous_).exit_status, 0);
    copy_folder(dir_ / "out", dir_ / "base");
    const Files before = files_of(dir_ / "base", false);
    ASSERT_EQ(run(dir_, next_, {"MAPMAKER_FAULT_LOG=" + (dir_ / "steps.tsv").string()}).exit_status, 0);
    const auto steps = steps_of(dir_ / "steps.tsv");
    ASSERT_GE(steps.size(), 20u) << "the step log is too short to cover the run";
    int kept_previous = 0, took_new = 0;
    for (std::size_t n = 1; n <= steps.size(); ++n) {
      // Several actions take the steps in turn: each fails every step the same way.
      const std::string& action = actions[(n - 1) % actions.size()];
      const Step& step = steps[n - 1];
      SCOPED_TRACE("step " + std::to_string(n) + " of " + std::to_string(steps.size()) + ": " + step.kind + " " +
                   step.path + " (" + action + ")");
      copy_folder(dir_ / "base", dir_ / "out");
      const Child c = run(dir_, next_, {"MAPMAKER_FAULT_AT=" + std::to_string(n) + ":" + action});
      check_outcome(c, action, step);
      const Files now = files_of(dir_ / "out", false);
      if (now == before) {
        ++kept_previous;
      } else {
        EXPECT_EQ(summary(deterministic(now)), summary(want)) << "neither the previous result nor the new one, whole\n" << c.output;
        ++took_new;
      }
      if (action != "kill" && step.kind != "remove") {
        EXPECT_EQ(joined(leftovers(dir_, "out")), "") << "a failure left temporaries\n" << c.output;
      }
      // Resumed, it ends as the uninterrupted run did, with nothing left over.
      if (action == "kill" || n == steps.size()) {
        const Child again = run(dir_, next_);
        ASSERT_EQ(again.exit_status, 0) << again.output;
        EXPECT_EQ(summary(deterministic(files_of(dir_ / "out", false))), summary(want));
        EXPECT_EQ(joined(leftovers(dir_, "out")), "");
      }
    }
    EXPECT_GT(kept_previous, 0);
    EXPECT_GT(took_new, 0);
  }

  // An export failed at every step, by the actions in turn, as above.
  void fail_every_export_step(const std::vector<std::string>& actions) {
    const std::vector<std::string> old{"export", "tiny.yaml", "--out", "exp"};
    const std::vector<std::string> fresh{"export", "tiny.yaml", "--out", "exp", "--set", "seed=6"};
    std::vector<std::string> ref = fresh;
    ref[3] = "ref";
    ASSERT_EQ(run(dir_, ref).exit_status, 0);
    const Files want = files_of(dir_ / "ref", true);
    ASSERT_EQ(run(dir_, old).exit_status, 0);
    copy_folder(dir_ / "exp", dir_ / "base");
    const Files before = files_of(dir_ / "base", true);
    ASSERT_NE(before, want);
    ASSERT_EQ(run(dir_, fresh, {"MAPMAKER_FAULT_LOG=" + (dir_ / "steps.tsv").string()}).exit_status, 0);
    const auto steps = steps_of(dir_ / "steps.tsv");
    ASSERT_GE(steps.size(), 10u);
    int kept_previous = 0, took_new = 0;
    for (std::size_t n = 1; n <= steps.size(); ++n) {
      // Several actions take the steps in turn: each fails every step the same way.
      const std::string& action = actions[(n - 1) % actions.size()];
      const Step& step = steps[n - 1];
      SCOPED_TRACE("step " + std::to_string(n) + " of " + std::to_string(steps.size()) + ": " + step.kind + " " +
                   step.path + " (" + action + ")");
      copy_folder(dir_ / "base", dir_ / "exp");
      const Child c = run(dir_, fresh, {"MAPMAKER_FAULT_AT=" + std::to_string(n) + ":" + action});
      check_outcome(c, action, step);
      const Files now = files_of(dir_ / "exp", true);
      if (now == before) {
        ++kept_previous;
      } else {
        EXPECT_EQ(summary(now), summary(want)) << "neither the previous export nor the new one, whole\n" << c.output;
        ++took_new;
      }
      if (action != "kill" && step.kind != "remove") {
        EXPECT_EQ(joined(leftovers(dir_, "exp")), "") << "a failure left temporaries\n" << c.output;
      }
      if (action == "kill" || n == steps.size()) {
        const Child again = run(dir_, fresh);
        ASSERT_EQ(again.exit_status, 0) << again.output;
        EXPECT_EQ(summary(files_of(dir_ / "exp", true)), summary(want));
        EXPECT_EQ(joined(leftovers(dir_, "exp")), "");
      }
    }
    EXPECT_GT(kept_previous, 0);
    EXPECT_GT(took_new, 0);
  }

  // A kill ends the process by SIGKILL; an injected errno is a named error,
  // exit 1 (or 0 where only the removal of the old contents failed, a warning).
  static void check_outcome(const Child& c, const std::string& action, const Step& step) {
    if (action == "kill") {
      EXPECT_EQ(c.signal, SIGKILL) << c.output;
      return;
    }
    EXPECT_EQ(c.signal, 0) << "ended by a signal (an abort?)\n" << c.output;
    const std::string reason = action == "enospc" ? "No space left on device" : "Permission denied";
    if (c.exit_status == 0 && c.output.find("cannot be replaced as a whole with one rename") != std::string::npos) {
      EXPECT_EQ(step.kind, "mkdir") << c.output;  // no staging folder beside it: staged inside, as for a parent not writable
      return;
    }
    if (step.kind == "remove" && c.exit_status == 0) {
      EXPECT_NE(c.output.find(reason), std::string::npos) << c.output;
      return;
    }
    EXPECT_EQ(c.exit_status, 1) << c.output;
    EXPECT_NE(c.output.find("mapmaker: error: "), std::string::npos) << c.output;
    EXPECT_NE(c.output.find(reason), std::string::npos) << c.output;
    // The message names the file: the step's path or the one it replaces.
    const std::string file = fs::path(step.path).filename().string();
    std::string stem = file.substr(0, file.find(".tmp."));  // (the process id differs from run to run)
    if (const std::size_t at = stem.find(".staging."); at != std::string::npos) stem = stem.substr(0, at + 9);
    EXPECT_NE(c.output.find(stem), std::string::npos) << c.output;
  }
};

TEST_F(FaultInjection, AKillAtEveryStepOfRunResumeLeavesThePreviousResultOrTheNewWholeAndResumeFinishesIt) {
  fail_every_run_step({"kill"});
}

TEST_F(FaultInjection, NoSpaceOrPermissionDeniedAtEveryStepOfRunResumeIsANamedErrorLeavingThePreviousResultAndNoTemporary) {
  fail_every_run_step({"enospc", "eacces"});
}

TEST_F(FaultInjection, AKillAtEveryStepOfAReExportLeavesThePreviousExportOrTheNewWhole) {
  fail_every_export_step({"kill"});
}

TEST_F(FaultInjection, NoSpaceOrPermissionDeniedAtEveryStepOfAReExportIsANamedErrorLeavingThePreviousExport) {
  fail_every_export_step({"enospc", "eacces"});
}

TEST_F(FaultInjection, ASecondWriterWhileTheFirstIsStoppedMidSwapIsRefusedAndTheFirstEndsWhole) {
  ASSERT_EQ(run(dir_, previous_).exit_status, 0);
  copy_folder(dir_ / "out", dir_ / "base");
  const Files before = files_of(dir_ / "out", false);
  ASSERT_EQ(run(dir_, next_, {"MAPMAKER_FAULT_LOG=" + (dir_ / "steps.tsv").string()}).exit_status, 0);
  const auto steps = steps_of(dir_ / "steps.tsv");
  const auto swap = std::find_if(steps.begin(), steps.end(), [](const Step& s) { return s.kind == "exchange"; });
  ASSERT_NE(swap, steps.end());
  // Stopped just before its swap, then at its first step: a second run and an
  // export into the same folder are refused at once, naming the first.
  for (const std::size_t at : {static_cast<std::size_t>(swap - steps.begin()) + 1, std::size_t{1}}) {
    SCOPED_TRACE("the first writer stopped at step " + std::to_string(at));
    copy_folder(dir_ / "base", dir_ / "out");
    const fs::path log = dir_ / "first.log";
    const pid_t first = start(dir_, next_, {"MAPMAKER_FAULT_AT=" + std::to_string(at) + ":stop"}, log);
    int st = 0;
    ASSERT_EQ(::waitpid(first, &st, WUNTRACED), first);
    ASSERT_TRUE(WIFSTOPPED(st));
    EXPECT_EQ(summary(files_of(dir_ / "out", false)), summary(before));
    for (const auto& second : {std::vector<std::string>{"run", "tiny.yaml", "--out", "out", "--set", "seed=7"},
                               std::vector<std::string>{"export", "tiny.yaml", "--out", "out"}}) {
      const Child c = run(dir_, second);
      EXPECT_EQ(c.exit_status, 1) << c.output;
      EXPECT_NE(c.output.find("out is in use by process " + std::to_string(first) + " (mapmaker run since"),
                std::string::npos)
          << c.output;
    }
    ::kill(first, SIGCONT);
    const Child done = finish(first, log);
    EXPECT_EQ(done.exit_status, 0) << done.output;
    std::vector<std::string> ref = next_;
    ref[3] = "ref";
    if (!fs::exists(dir_ / "ref")) {
      ASSERT_EQ(run(dir_, ref).exit_status, 0);
    }
    EXPECT_EQ(summary(deterministic(files_of(dir_ / "out", false))), summary(deterministic(files_of(dir_ / "ref", false))));
    EXPECT_EQ(joined(leftovers(dir_, "out")), "");
  }
}

TEST_F(FaultInjection, AFitsMapPastTheFileSizeLimitIsANamedErrorNotAnAbortAndLeavesThePreviousResult) {
  // A real write error inside CFITSIO (EFBIG past RLIMIT_FSIZE; the same path
  // as a full disk): before, HEALPix's handle closed twice and the run aborted.
  ASSERT_EQ(run(dir_, previous_).exit_status, 0);
  const Files before = files_of(dir_ / "out", false);
  const Child c = run(dir_, {"run", "tiny.yaml", "--out", "out", "--set", "seed=7"}, {},
                      40000);
  EXPECT_EQ(c.signal, 0) << c.output;
  EXPECT_EQ(c.exit_status, 1) << c.output;
  EXPECT_NE(c.output.find(".map0.fits: cannot write the FITS map: File too large"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("warning: the file size limit (ulimit -f) is 39 KiB"), std::string::npos) << c.output;
  EXPECT_EQ(summary(files_of(dir_ / "out", false)), summary(before));
  EXPECT_EQ(joined(leftovers(dir_, "out")), "");
}

}  // namespace
