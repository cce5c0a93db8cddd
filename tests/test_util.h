#ifndef DOORNAV_TESTS_TEST_UTIL_H_
#define DOORNAV_TESTS_TEST_UTIL_H_

// Helpers shared by the tests: run the real `doornav` binary, and a scratch
// folder that is removed afterwards.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <signal.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace doornav::testing {

struct CommandResult {
  int code = -1;
  std::string out;  // stdout and stderr together
};

// Runs `doornav ARGS` and collects its output and exit code.
inline CommandResult RunDoornav(const std::string& args) {
  const std::string cmd = std::string(DOORNAV_BINARY) + " " + args + " 2>&1";
  CommandResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Starts `argv` (argv[0] looked up in PATH) with stdout written to
// `stdout_path` and stderr to `stderr_path` (appended when it is the same
// file; the test's own stderr when empty).
inline pid_t Spawn(const std::vector<std::string>& argv, const std::string& stdout_path,
                   const std::string& stderr_path = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(stdout_path.c_str(), "w", stdout);
    if (!stderr_path.empty()) {
      std::freopen(stderr_path.c_str(), stderr_path == stdout_path ? "a" : "w", stderr);
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  return pid;
}

// Waits up to `timeout_s` for `pid` to exit; false (and the process killed)
// if it did not, so a hang fails the test instead of stalling the suite.
inline bool WaitExit(pid_t pid, int* status, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, status, 0);
  return false;
}

inline std::string SourcePath(const std::string& relative) {
  return std::string(DOORNAV_SOURCE_DIR) + "/" + relative;
}

// A fresh folder per test, removed on teardown.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("doornav_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Write(const std::string& name, const std::string& content) {
    const std::string p = Path(name);
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  std::filesystem::path dir_;
};

}  // namespace doornav::testing

#endif  // DOORNAV_TESTS_TEST_UTIL_H_
