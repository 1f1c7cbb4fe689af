// Crash safety: a real child process writes snapshots and restarts in a loop and is killed
// with SIGKILL at varying moments; every snapshot it announced (after its flush) must read back
// bit for bit, the restart must be a complete one, and the cast must be continuable.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include "io/cast_file.h"
#include "test_data.h"

extern char** environ;

namespace sfrscc::io {
namespace {

namespace fs = std::filesystem;

// What the child announced: the last snapshot and restart it had flushed.
struct Announced {
  std::optional<std::size_t> snapshot;
  std::optional<std::size_t> restart;
};

// Reads complete lines "S i" / "R i" from the child's stdout.
class LineReader {
 public:
  explicit LineReader(int fd) : fd_(fd) {}
  // Waits up to timeout for more output; false on end of file or timeout.
  bool read_more(std::chrono::milliseconds timeout, Announced& announced) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
    char buffer[4096];
    const ssize_t n = read(fd_, buffer, sizeof buffer);
    if (n <= 0) return false;
    pending_.append(buffer, static_cast<std::size_t>(n));
    for (std::size_t end; (end = pending_.find('\n')) != std::string::npos; pending_.erase(0, end + 1)) {
      std::istringstream line(pending_.substr(0, end));
      char kind = 0;
      std::size_t index = 0;
      if (line >> kind >> index) (kind == 'S' ? announced.snapshot : announced.restart) = index;
    }
    return true;
  }

 private:
  int fd_;
  std::string pending_;
};

// Starts the writer, kills it with SIGKILL once it has announced `kill_after` snapshots plus
// `delay`, and returns what it announced in all.
Announced run_and_kill(const std::string& path, std::size_t kill_after, std::chrono::microseconds delay) {
  int fds[2];
  EXPECT_EQ(pipe2(fds, O_CLOEXEC), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  std::string program = SFRSCC_CRASH_WRITER;
  std::string file = path;
  char* argv[] = {program.data(), file.data(), nullptr};
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  Announced announced;
  if (spawned != 0) {
    ADD_FAILURE() << "cannot start " << program;
    close(fds[0]);
    return announced;
  }
  LineReader reader(fds[0]);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!(announced.snapshot && *announced.snapshot + 1 >= kill_after) &&
         std::chrono::steady_clock::now() < deadline) {
    if (!reader.read_more(std::chrono::seconds(20), announced)) break;
  }
  EXPECT_TRUE(announced.snapshot && *announced.snapshot + 1 >= kill_after) << "the writer stopped early";
  std::this_thread::sleep_for(delay);
  kill(pid, SIGKILL);
  // Lines written before the kill count as announced too.
  while (reader.read_more(std::chrono::seconds(5), announced)) {
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the writer ended by itself: " << status;
  return announced;
}

TEST(CastFileCrash, KillDuringWritingLeavesAnnouncedSnapshotsReadable) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("sfrscc_io_crash_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::mt19937 random(2024);
  std::uniform_int_distribution<int> delay_us(0, 3000);
  const std::string h5dump = SFRSCC_H5DUMP;
  for (const std::size_t kill_after : {2, 3, 4, 6, 9}) {
    SCOPED_TRACE("killed after " + std::to_string(kill_after) + " snapshots");
    const std::string path = (dir / ("crash_" + std::to_string(kill_after) + ".h5")).string();
    const Announced announced = run_and_kill(path, kill_after, std::chrono::microseconds(delay_us(random)));
    ASSERT_TRUE(announced.snapshot.has_value());

    std::size_t count = 0;
    {
      const CastFileReader reader(path);
      count = reader.snapshot_count();
      // Every announced snapshot is there; at most the one being written beyond them, and
      // only complete (committed snapshots are never half-written).
      ASSERT_GE(count, *announced.snapshot + 1);
      ASSERT_LE(count, *announced.snapshot + 2);
      for (std::size_t i = 0; i < count; ++i) {
        EXPECT_EQ(test::snapshot_difference(reader.read_snapshot(i), test::test_snapshot(i, 2000, 1500)), "") << i;
      }
      // The restart is a complete one: the last announced, or the next one if it was
      // committed just before the kill.
      ASSERT_TRUE(reader.has_restart());
      const RestartState restart = reader.read_restart();
      ASSERT_EQ(restart.u64.count("index"), 1u);
      const std::size_t index = restart.u64.at("index").at(0);
      const std::size_t last = announced.restart.value_or(0);
      EXPECT_TRUE(index == last || index == last + 1) << index << " vs announced " << last;
      EXPECT_EQ(test::restart_difference(restart, test::test_restart(index)), "");
      EXPECT_EQ(reader.scenario_text(), "name: crash\n");
    }
    if (!h5dump.empty() && access(h5dump.c_str(), X_OK) == 0) {
      EXPECT_EQ(std::system(("'" + h5dump + "' -H '" + path + "' > /dev/null 2>&1").c_str()), 0);
    }
    // The cast can continue after the crash.
    {
      CastFileWriter writer = CastFileWriter::open_append(path);
      EXPECT_EQ(writer.snapshot_count(), count);
      EXPECT_EQ(writer.append_snapshot(test::test_snapshot(count, 20, 3)), count);
    }
    const CastFileReader reader(path);
    ASSERT_EQ(reader.snapshot_count(), count + 1);
    EXPECT_EQ(test::snapshot_difference(reader.read_snapshot(count), test::test_snapshot(count, 20, 3)), "");
  }
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace sfrscc::io
