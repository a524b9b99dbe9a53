// `phong render` writes a batch's images behind its renders: each finished image goes to one
// thread that writes them in the order they were rendered, while the next image loads, builds
// and traces. At the start of a run that thread also takes the wait for OpenImageIO
// (image/image_library.h), so the first images of a batch trace while it loads instead of
// waiting with their pixels done. Images waiting to be written hold memory, so at most
// `max_pending_bytes` of them wait (one always may, however big); a render past that waits.
//
// Nothing is printed from the writer's thread: the render loop takes the results (errors,
// --stats figures) in order and reports them between images, so lines never interleave with
// the progress bar. Written images come back with the results, so that a batch renders into
// memory it has already touched.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "app/render_io.h"

namespace phong {

class ImageWriter {
 public:
  static constexpr std::size_t kMaxPendingBytes = std::size_t{512} << 20;

  struct Result {
    Diagnostics errors;     // empty: written
    RenderFigures figures;  // the image's --stats figures, write_s and wait_s included
    ImageLayers image;      // the image, written: its buffers can be the next render's (render.h)
  };
  struct Job {
    ImageLayers image;
    // Called on the writer's thread; an exception it throws becomes the image's error.
    std::function<Result(const ImageLayers&)> write;
  };

  // The thread starts here: make the writer before OpenImageIO starts loading (no thread can
  // start while it loads, renderer/worker_pool.h).
  explicit ImageWriter(std::size_t max_pending_bytes = kMaxPendingBytes);
  ~ImageWriter();  // writes what is still waiting
  ImageWriter(const ImageWriter&) = delete;
  ImageWriter& operator=(const ImageWriter&) = delete;

  // Queues the image; waits first while the images not yet written, with this one, would hold
  // more than max_pending_bytes (unless none is waiting).
  void submit(Job job);
  // The results of the images written (or failed) since the last call, in submit order.
  std::vector<Result> take_done();
  // Waits until every image submitted is written, then take_done().
  std::vector<Result> finish();

  // The bytes of an image's buffers, as the bound counts them.
  static std::size_t bytes_of(const ImageLayers& image);

 private:
  void work(std::stop_token stop);

  const std::size_t max_pending_bytes_;
  std::mutex mutex_;
  std::condition_variable_any changed_;
  std::deque<Job> queue_;          // waiting, front first; the one being written is out of it
  std::size_t pending_bytes_ = 0;  // of the queued images and the one being written
  bool writing_ = false;
  std::vector<Result> done_;
  std::jthread thread_;  // last: starts after the members above exist, stops before they go
};

}  // namespace phong
