#include "app/image_writer.h"

#include <exception>
#include <string>
#include <utility>

namespace phong {

std::size_t ImageWriter::bytes_of(const ImageLayers& image) {
  return (image.color.size() + image.ambient.size() + image.diffuse.size() + image.specular.size() +
          image.normal.size() + image.depth.size() + image.id.size()) *
         sizeof(float);
}

ImageWriter::ImageWriter(std::size_t max_pending_bytes)
    : max_pending_bytes_(max_pending_bytes), thread_([this](std::stop_token stop) { work(stop); }) {}

ImageWriter::~ImageWriter() {
  finish();
  thread_.request_stop();
}

void ImageWriter::submit(Job job) {
  const std::size_t bytes = bytes_of(job.image);
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return pending_bytes_ == 0 || pending_bytes_ + bytes <= max_pending_bytes_; });
  pending_bytes_ += bytes;
  queue_.push_back(std::move(job));
  changed_.notify_all();
}

std::vector<ImageWriter::Result> ImageWriter::take_done() {
  std::lock_guard lock(mutex_);
  return std::exchange(done_, {});
}

std::vector<ImageWriter::Result> ImageWriter::finish() {
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return queue_.empty() && !writing_; });
  }
  return take_done();
}

void ImageWriter::work(std::stop_token stop) {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      if (!changed_.wait(lock, stop, [&] { return !queue_.empty(); })) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      writing_ = true;
    }
    const std::size_t bytes = bytes_of(job.image);
    Result result;
    try {
      result = job.write(job.image);
    } catch (const std::exception& e) {  // a write that throws fails alone, not the process
      result.errors = {{"image writer", std::string("cannot write an image: ") + e.what()}};
    }
    result.image = std::move(job.image);
    std::lock_guard lock(mutex_);
    done_.push_back(std::move(result));
    pending_bytes_ -= bytes;
    writing_ = false;
    changed_.notify_all();
  }
}

}  // namespace phong
