// A render must not wait for the dynamic loader: the phong executable loads OpenImageIO with
// dlopen on a thread of its own while the first image traces (image/image_library.h), and glibc
// holds its loader lock through the whole dlopen. Anything the render path does under that lock
// (registering a thread_local's destructor, creating a thread, a first dlsym) made the trace wait
// for the load, ~0.3 s. Here a module's initialiser holds the lock (loader_lock_module.cpp) while
// every shading path renders; the test fails if a render returns only after the initialiser did.
#include <dlfcn.h>
#include <poll.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "renderer/render.h"
#include "renderer/worker_pool.h"
#include "scene_builder.h"

namespace phong {
namespace {

bool readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return poll(&p, 1, timeout_ms) == 1;
}

// Shadowing point lights over a sphere and a plane: the occluder hints' path; with `windowed`,
// windowed lights too (the light culling's per-thread list).
Scene scene(bool windowed) {
  Scene s;
  s.camera.position = {0, 2, 6};
  s.camera.look_at = {0, 0, 0};
  s.output = {48, 32, 1};
  const int m = test::add_material(s, Color(0.8), 0.1, 0.7, 0.3, 20);
  test::add_plane(s, {0, -1, 0}, {0, 1, 0}, m);
  test::add_sphere(s, {0, 0, 0}, 1, m);
  test::add_point_light(s, {3, 5, 4}, Color(0.8));
  if (windowed) {
    test::add_point_light(s, {-2, 3, 2}, Color(0.5));
    s.lights.back().attenuation = Windowed{.radius = 6, .exponent = 2};
  }
  return s;
}

TEST(LoaderLock, RenderDoesNotWaitForADlopenOnAnotherThread) {
  WorkerPool pool(2);  // as main() does: threads made before the load
  int entered[2], left[2], release[2];
  ASSERT_EQ(pipe(entered), 0);
  ASSERT_EQ(pipe(left), 0);
  ASSERT_EQ(pipe(release), 0);
  const std::string fds =
      std::to_string(entered[1]) + " " + std::to_string(left[1]) + " " + std::to_string(release[0]);
  ASSERT_EQ(setenv("PHONG_TEST_LOADER_FDS", fds.c_str(), 1), 0);
  void* handle = nullptr;
  std::thread loader([&] { handle = dlopen(PHONG_LOADER_LOCK_MODULE, RTLD_NOW | RTLD_LOCAL); });
  ASSERT_TRUE(readable(entered[0], 10000)) << "the module's initialiser did not start";

  // The loader lock is held now, until a byte is written to `release`.
  for (const bool windowed : {false, true})
    for (const CompileOptions options : {CompileOptions{}, CompileOptions{.specialise = false, .cull_lights = false,
                                                                           .occluder_hints = false, .one_kind_items = false}}) {
      const Scene s = scene(windowed);
      const ImageLayers image = render(compile(s, s.output, options), {.pool = &pool});
      EXPECT_EQ(image.color.size(), 48u * 32u * 3u);
    }
  const bool initialiser_returned_first = readable(left[0], 0);

  const char byte = 1;
  ASSERT_EQ(write(release[1], &byte, 1), 1);
  loader.join();
  EXPECT_TRUE(readable(left[0], 0));
  EXPECT_NE(handle, nullptr) << dlerror();
  if (handle != nullptr) dlclose(handle);
  unsetenv("PHONG_TEST_LOADER_FDS");
  for (int fd : {entered[0], entered[1], left[0], left[1], release[0], release[1]}) close(fd);
  EXPECT_FALSE(initialiser_returned_first)
      << "the renders waited for the dlopen on the other thread to finish (30 s timeout)";
}

}  // namespace
}  // namespace phong
