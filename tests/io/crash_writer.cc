// Child process of the kill -9 test (crash_test.cc): writes snapshots and restarts into a
// cast file in a loop and announces each one on stdout after it is flushed ("S i", "R i"),
// until the test kills it with SIGKILL.
#include <chrono>
#include <cstdio>
#include <exception>

#include "io/cast_file.h"
#include "test_data.h"

int main(int argc, char** argv) {
  using namespace sfrscc::io;
  if (argc != 2) {
    std::fprintf(stderr, "usage: io_crash_writer CAST_FILE\n");
    return 2;
  }
  try {
    CastFileWriter writer(argv[1], "name: crash\n", {{"purpose", std::string("kill -9 test")}});
    // Bounded, so an orphan (its test gone) cannot run for ever.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    for (std::size_t i = 0; std::chrono::steady_clock::now() < deadline; ++i) {
      writer.append_snapshot(test::test_snapshot(i, 2000, 1500));
      std::printf("S %zu\n", i);
      std::fflush(stdout);
      writer.write_restart(test::test_restart(i));
      std::printf("R %zu\n", i);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "io_crash_writer: %s\n", e.what());
    return 1;
  }
  return 0;
}
