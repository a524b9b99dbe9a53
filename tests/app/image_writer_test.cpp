// The batch's write-behind threads (app/image_writer.h): images are written in the order they
// were handed over, on other threads, one at a time while renders may still come and
// ImageWriter::kThreads at a time once finish() is called; each result comes back once and in
// submit order, and no more than the bound of images waits.
#include "app/image_writer.h"

#include <atomic>
#include <chrono>
#include <future>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace phong {
namespace {

ImageLayers image_of(int pixels) {
  ImageLayers image;
  image.width = pixels;
  image.height = 1;
  image.color.assign(static_cast<std::size_t>(pixels) * 3, 0.5f);
  return image;
}

ImageWriter::Job job(int pixels, std::string name, std::function<void()> while_writing = {}) {
  return {image_of(pixels), [name, while_writing](const ImageLayers& image) {
            if (while_writing) while_writing();
            ImageWriter::Result r;
            r.figures.path = name;
            r.figures.width = image.width;
            if (name.starts_with("bad")) r.errors.push_back({name, "cannot write"});
            return r;
          }};
}

TEST(ImageWriter, WritesInOrderOnItsOwnThreadAndReturnsEachResultOnce) {
  ImageWriter writer;
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> on_caller{0};
  for (int i = 0; i < 20; ++i)
    writer.submit(job(i + 1, (i == 7 ? "bad" : "image") + std::to_string(i), [&] {
      on_caller += std::this_thread::get_id() == caller;
    }));
  std::vector<ImageWriter::Result> results = writer.take_done();
  for (ImageWriter::Result& r : writer.finish()) results.push_back(std::move(r));
  ASSERT_EQ(results.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(results[static_cast<std::size_t>(i)].figures.width, i + 1);
    EXPECT_EQ(results[static_cast<std::size_t>(i)].errors.empty(), i != 7);
    EXPECT_EQ(results[static_cast<std::size_t>(i)].image.width, i + 1) << "the written image comes back";
  }
  EXPECT_EQ(on_caller, 0);
  EXPECT_TRUE(writer.finish().empty());
}

// The most images being written at once, as the writes count themselves in and out.
struct Concurrency {
  std::atomic<int> writing{0}, most{0};
  void enter() {
    const int now = ++writing;
    for (int m = most; m < now && !most.compare_exchange_weak(m, now);) {}
  }
};

// While renders may still come, one image is written at a time: a second waits, though a
// thread is free.
TEST(ImageWriter, WritesOneImageAtATimeBeforeFinish) {
  ImageWriter writer;
  Concurrency c;
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  const auto held = [&c, released] {
    c.enter();
    released.wait();
    --c.writing;
  };
  writer.submit(job(10, "first", held));
  writer.submit(job(10, "second", held));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(c.most, 1) << "a second image was written while renders could still come";
  release.set_value();
  const std::vector<ImageWriter::Result> results = writer.finish();
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].figures.path, "first");
  EXPECT_EQ(results[1].figures.path, "second");
}

// Once finish() is called, the images still waiting are written at once; the results still
// come back in submit order when a later image is written first.
TEST(ImageWriter, FinishWritesTheWaitingImagesAtOnceAndKeepsTheirOrder) {
  ASSERT_GE(ImageWriter::kThreads, 2);
  ImageWriter writer;
  Concurrency c;
  std::atomic<bool> fast_done{false};
  const auto together = [&c](bool slow) {
    c.enter();
    // Wait (up to 2 s) for the other image's write to start beside this one.
    for (int i = 0; i < 400 && c.most < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (slow) std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the later one ends first
    --c.writing;
  };
  writer.submit(job(10, "slow", [&] { together(true); }));
  writer.submit(job(10, "fast", [&] {
    together(false);
    fast_done = true;
  }));
  const std::vector<ImageWriter::Result> results = writer.finish();
  EXPECT_EQ(c.most, 2) << "finish() wrote the waiting images one at a time";
  EXPECT_TRUE(fast_done);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].figures.path, "slow");
  EXPECT_EQ(results[1].figures.path, "fast");
}

TEST(ImageWriter, SubmitWaitsWhileTheWaitingImagesHoldTheBound) {
  // Images of 1000 pixels (12 000 bytes); a bound of 30 000 bytes holds two of them.
  const std::size_t bytes = ImageWriter::bytes_of(image_of(1000));
  ASSERT_EQ(bytes, 12000u);
  ImageWriter writer(30000);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  writer.submit(job(1000, "first", [released] { released.wait(); }));  // held in the writer
  writer.submit(job(1000, "second"));  // waiting: 24 000 bytes
  std::atomic<bool> third_queued{false};
  std::thread third([&] {
    writer.submit(job(1000, "third"));  // 36 000 > 30 000: waits for "first" to be written
    third_queued = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(third_queued) << "a third image was queued beyond the bound";
  release.set_value();
  third.join();
  EXPECT_TRUE(third_queued);
  const std::vector<ImageWriter::Result> results = writer.finish();
  ASSERT_EQ(results.size(), 3u);
  EXPECT_EQ(results[0].figures.path, "first");
  EXPECT_EQ(results[2].figures.path, "third");
}

TEST(ImageWriter, AWriteThatThrowsFailsAloneWithItsMessage) {
  ImageWriter writer;
  writer.submit({image_of(10), [](const ImageLayers&) -> ImageWriter::Result { throw std::runtime_error("disk on fire"); }});
  writer.submit(job(10, "after"));
  const std::vector<ImageWriter::Result> results = writer.finish();
  ASSERT_EQ(results.size(), 2u);
  ASSERT_EQ(results[0].errors.size(), 1u);
  EXPECT_EQ(results[0].errors[0].message, "cannot write an image: disk on fire");
  EXPECT_TRUE(results[1].errors.empty());
  EXPECT_EQ(results[1].figures.path, "after");
}

TEST(ImageWriter, OneImageOverTheBoundStillGoes) {
  ImageWriter writer(100);
  writer.submit(job(1000, "big"));
  writer.submit(job(1000, "big too"));
  EXPECT_EQ(writer.finish().size(), 2u);
}

TEST(ImageWriter, DestructorWritesWhatIsStillWaiting) {
  std::atomic<int> written{0};
  {
    ImageWriter writer;
    for (int i = 0; i < 5; ++i) writer.submit(job(10, "image", [&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      ++written;
    }));
  }
  EXPECT_EQ(written, 5);
}

}  // namespace
}  // namespace phong
