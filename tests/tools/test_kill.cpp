// Kill tests (docs/reliability.md): garrt-sample, garrt-fit and garrt-plan writing over an existing
// file are killed by SIGTERM or SIGKILL at moments spread over a whole run; every time the old file
// is intact or the new one complete, never a mix, and after SIGTERM no temporary file remains.
// GARRT_KILL_REPEATS (default 8) sets the kills per tool; docs/reliability.md quotes a run with 50
// (and 10⁷ poses for garrt-sample, GARRT_KILL_POSES).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "garrt/density/density_json.hpp"
#include "tool_test_util.hpp"

namespace fs = std::filesystem;

namespace {

long env_or(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::stol(v) : fallback;
}

/// Runs `argv` to the end (delay < 0) or kills it with `sig` after `delay`; returns the wait status.
int run_and_kill(const std::vector<std::string>& argv, int sig, std::chrono::microseconds delay) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  if (delay.count() >= 0) {
    std::this_thread::sleep_for(delay);
    ::kill(pid, sig);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

class KillTest : public garrt::testing::ToolTest {
 protected:
  /// Kills `argv` (which writes `out`) `repeats` times at moments spread over [0, 1.2 × a whole
  /// run], alternating SIGTERM and SIGKILL; `complete` says whether a file is a whole new output.
  void kill_repeatedly(const std::vector<std::string>& argv, const fs::path& out,
                       const std::function<bool(const std::string&)>& complete) {
    const long repeats = env_or("GARRT_KILL_REPEATS", 8);
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(run_and_kill(argv, 0, std::chrono::microseconds(-1)), 0) << "an uninterrupted run failed";
    const auto whole = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0);
    ASSERT_TRUE(complete(slurp(out))) << "the uninterrupted run's output does not count as complete";
    int interrupted = 0, old_kept = 0, new_complete = 0;
    for (long k = 0; k < repeats; ++k) {
      std::ofstream(out, std::ios::binary | std::ios::trunc) << "OLD\n";
      const int sig = k % 2 == 0 ? SIGTERM : SIGKILL;
      const auto delay = std::chrono::microseconds(static_cast<long>(1.2 * whole.count() * (k + 0.5) / repeats));
      const int status = run_and_kill(argv, sig, delay);
      const std::string text = slurp(out);
      const bool old = text == "OLD\n";
      EXPECT_TRUE(old || complete(text)) << "kill " << k << " after " << delay.count() << " us: a mix";
      old_kept += old;
      new_complete += !old;
      interrupted += WIFSIGNALED(status);
      for (const auto& e : fs::directory_iterator(dir_)) {
        if (e.path().filename().string().find(".tmp-") == std::string::npos) continue;
        EXPECT_EQ(sig, SIGKILL) << "left after SIGTERM: " << e.path();
        fs::remove(e.path());  // SIGKILL cannot be caught
      }
    }
    std::cout << "  " << fs::path(argv[0]).filename().string() << ": " << repeats << " kills over "
              << 1.2 * whole.count() / 1e6 << " s: " << interrupted << " interrupted, old file kept " << old_kept
              << ", new file complete " << new_complete << '\n';
    EXPECT_GT(interrupted, 0) << "every run finished before its signal: the test proved nothing";
  }
};

TEST_F(KillTest, GarrtSampleWritingManyPoses) {
  const long n = env_or("GARRT_KILL_POSES", 1000000);
  const fs::path out = dir_ / "out.csv";
  kill_repeatedly({GARRT_SAMPLE_EXE, std::string(GARRT_DATA_DIR) + "/synthetic/validation.json", "-n", std::to_string(n),
                   "-q", "-o", out.string()},
                  out, [n](const std::string& t) {
                    return std::count(t.begin(), t.end(), '\n') == n + 1 && !t.empty() && t.back() == '\n';
                  });
}

TEST_F(KillTest, GarrtFitWritingADensity) {
  const fs::path poses = dir_ / "poses.csv", out = dir_ / "density.json";
  ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, std::string(GARRT_DATA_DIR) + "/synthetic/validation.json -n 500 -q -o " +
                                           poses.string()).code, 0);
  kill_repeatedly({GARRT_FIT_EXE, poses.string(), "--iterations", "300", "--seed", "3", "-q", "-o", out.string()}, out,
                  [](const std::string& t) {
                    try {
                      return garrt::density::parse_density(t, "density.json").mixture.size() >= 1;
                    } catch (const std::exception&) {
                      return false;
                    }
                  });
}

#ifdef GARRT_PLAN_EXE
TEST_F(KillTest, GarrtPlanWritingResults) {
  const fs::path out = dir_ / "results.json";
  kill_repeatedly({GARRT_PLAN_EXE, std::string(GARRT_DATA_DIR) + "/scenes/env1.yaml", "--runs", "4", "-q", "-o", out.string()},
                  out, [](const std::string& t) {
                    try {
                      const auto j = nlohmann::json::parse(t);
                      return j.at("runs").size() == 4;
                    } catch (const std::exception&) {
                      return false;
                    }
                  });
}
#endif

}  // namespace
