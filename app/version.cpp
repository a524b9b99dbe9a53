// `phong --version` (app/version.h).
#include "app/version.h"

#include "app/build_info.h"
#include "image/image_library.h"

namespace phong {

std::string version_text() {
  std::string text = std::string("phong ") + kPhongVersion + "\ngit revision " + kGitRevision + "\n";
  start_loading_image_library();
  if (const Diagnostics missing = image_library_ready(); !missing.empty()) {
    text += std::string("OpenImageIO not loaded (built against ") + kOpenImageIOBuildVersion +
            "): " + format(missing);
  } else {
    const ImageLibraryVersion v = image_library_version();
    text += "OpenImageIO " + v.runtime + " (loaded from " + loaded_image_module().string() + ", built against " +
            v.built + ")\n";
  }
  if (!text.empty() && text.back() == '\n') text.pop_back();  // CLI11 ends the line
  return text;
}

}  // namespace phong
