// `phong render` writes a batch's images behind its renders: each finished image goes to the
// writer, whose threads write the images one at a time while the next image loads, builds and
// traces, and hand back the results in the order the images were rendered. At the start of a
// run the writer also takes the wait for OpenImageIO (image/image_library.h), so the first
// images of a batch trace while it loads instead of waiting with their pixels done. Once the
// last image is handed over (finish()), the images still waiting are written kThreads at a
// time. Images waiting to be written hold memory, so at most `max_pending_bytes` of them wait
// (one always may, however big); a render past that waits.
//
// Nothing is printed from the writer's threads: the render loop takes the results (errors,
// --stats figures) in order and reports them between images, so lines never interleave with
// the progress bar. Written images come back with the results, so that a batch renders into
// memory it has already touched.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "app/render_io.h"

namespace phong {

class ImageWriter {
 public:
  static constexpr std::size_t kMaxPendingBytes = std::size_t{512} << 20;
  // Images written at once after finish(); one at a time before, while renders run (two then
  // made the traces of field-87's and mesh-327k's 5-image batches wait on the writes, 3–5 %
  // slower). A 5-image batch of a scene that traces in 0.05 s has traced most of its images
  // by the time OpenImageIO has loaded, and then waited for writes of 0.04 s one after another.
  static constexpr int kThreads = 2;

  struct Result {
    Diagnostics errors;     // empty: written
    Diagnostics warnings;   // the write's (WriteOptions::warnings)
    RenderFigures figures;  // the image's --stats figures, write_s and wait_s included
    ImageLayers image;      // the image, written: its buffers can be the next render's (render.h)
  };
  struct Job {
    ImageLayers image;
    // Called on one of the writer's threads; an exception it throws becomes the image's error.
    std::function<Result(const ImageLayers&)> write;
  };

  // The threads start here: make the writer before OpenImageIO starts loading (no thread can
  // start while it loads, renderer/worker_pool.h).
  explicit ImageWriter(std::size_t max_pending_bytes = kMaxPendingBytes);
  ~ImageWriter();  // writes what is still waiting
  ImageWriter(const ImageWriter&) = delete;
  ImageWriter& operator=(const ImageWriter&) = delete;

  // Queues the image; waits first while the images not yet written, with this one, would hold
  // more than max_pending_bytes (unless none is waiting).
  void submit(Job job);
  // The results of the images written (or failed) since the last call, in submit order: up to
  // the first image not yet written, whose result and the later ones' wait for the next call.
  std::vector<Result> take_done();
  // Waits until every image submitted is written (kThreads at a time), then take_done().
  std::vector<Result> finish();

  // The bytes of an image's buffers, as the bound counts them.
  static std::size_t bytes_of(const ImageLayers& image);

 private:
  void work(std::stop_token stop);

  const std::size_t max_pending_bytes_;
  std::mutex mutex_;
  std::condition_variable_any changed_;
  std::deque<std::pair<std::uint64_t, Job>> queue_;  // waiting, front first, with its number
  std::uint64_t submitted_ = 0;    // jobs numbered in submit order
  std::uint64_t taken_ = 0;        // the number of the next result take_done() hands back
  std::size_t pending_bytes_ = 0;  // of the queued images and the ones being written
  int writing_ = 0;                // images being written
  bool draining_ = false;          // in finish(): write on every thread
  std::map<std::uint64_t, Result> done_;  // written, by number, not yet taken
  std::vector<std::jthread> threads_;     // last: start after the members above exist, stop before they go
};

}  // namespace phong
