// `phong --version`: what this executable is and what it runs with.
//   phong 0.1.0
//   git revision 5ffc67e1a2b3 (or "unknown" when built outside a git checkout; "-dirty" when
//                built with uncommitted changes)
//   OpenImageIO 2.4.7 (loaded from PREFIX/lib/phong/libphong-oiio.so, built against 2.4.7.1)
// The version is CMake's project version; the revision is taken at build time
// (cmake/git_revision.cmake); OpenImageIO's version is the one the image module reports from
// the library it loaded, or, when it cannot load, says so beside the version it was built for.
#pragma once

#include <string>

namespace phong {

std::string version_text();

}  // namespace phong
