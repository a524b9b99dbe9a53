// Facts fixed when phong is built: CMake's project version, the git revision (or "unknown"),
// and the OpenImageIO version pkg-config found. Defined in the generated build_info.cpp
// (cmake/git_revision.cmake, run at every build; rewritten only when a value changes).
#pragma once

namespace phong {

extern const char* const kPhongVersion;
extern const char* const kGitRevision;
extern const char* const kOpenImageIOBuildVersion;

}  // namespace phong
