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

ImageWriter::ImageWriter(std::size_t max_pending_bytes) : max_pending_bytes_(max_pending_bytes) {
  for (int i = 0; i < kThreads; ++i) threads_.emplace_back([this](std::stop_token stop) { work(stop); });
}

ImageWriter::~ImageWriter() {
  finish();
  for (std::jthread& t : threads_) t.request_stop();
}

void ImageWriter::submit(Job job) {
  const std::size_t bytes = bytes_of(job.image);
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return pending_bytes_ == 0 || pending_bytes_ + bytes <= max_pending_bytes_; });
  pending_bytes_ += bytes;
  queue_.emplace_back(submitted_++, std::move(job));
  changed_.notify_all();
}

std::vector<ImageWriter::Result> ImageWriter::take_done() {
  std::lock_guard lock(mutex_);
  std::vector<Result> results;  // in submit order, up to the first image not yet written
  for (auto it = done_.begin(); it != done_.end() && it->first == taken_; it = done_.erase(it), ++taken_)
    results.push_back(std::move(it->second));
  return results;
}

std::vector<ImageWriter::Result> ImageWriter::finish() {
  {
    std::unique_lock lock(mutex_);
    draining_ = true;
    changed_.notify_all();
    changed_.wait(lock, [&] { return queue_.empty() && writing_ == 0; });
    draining_ = false;
  }
  return take_done();
}

void ImageWriter::work(std::stop_token stop) {
  for (;;) {
    std::uint64_t number;
    Job job;
    {
      std::unique_lock lock(mutex_);
      if (!changed_.wait(lock, stop, [&] { return !queue_.empty() && (writing_ == 0 || draining_); })) return;
      number = queue_.front().first;
      job = std::move(queue_.front().second);
      queue_.pop_front();
      ++writing_;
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
    done_.emplace(number, std::move(result));
    pending_bytes_ -= bytes;
    --writing_;
    changed_.notify_all();
  }
}

}  // namespace phong
