// A module whose initialiser holds the dynamic loader's lock for as long as the test asks
// (loader_lock_test.cpp): glibc runs a dlopen'ed library's initialisers with that lock held.
// PHONG_TEST_LOADER_FDS = "ENTERED LEFT RELEASE": one byte is written to ENTERED on entry, the
// initialiser then waits (at most 30 s, so a failing test cannot hang) for a byte on RELEASE,
// and writes one byte to LEFT as it returns.
#include <poll.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace {

[[gnu::constructor]] void hold_the_loader_lock() {
  const char* fds = std::getenv("PHONG_TEST_LOADER_FDS");
  int entered = -1, left = -1, release = -1;
  if (fds == nullptr || std::sscanf(fds, "%d %d %d", &entered, &left, &release) != 3) return;
  const char byte = 1;
  if (write(entered, &byte, 1) != 1) return;
  pollfd p{release, POLLIN, 0};
  if (poll(&p, 1, 30000) == 1) {
    char got = 0;
    (void)!read(release, &got, 1);
  }
  (void)!write(left, &byte, 1);
}

}  // namespace
