// The batch's write-behind thread (app/image_writer.h): images are written in the order they
// were handed over, on another thread, each result comes back once and in order, and no more
// than the bound of images waits.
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
