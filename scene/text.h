// Text for messages. The one human-readable number formatter: what messages, reports and the
// loader print for a double (the POV-Ray exporter's SDL numbers are a different thing, with their
// own function); lists in words; and the one "did you mean" rule, for the loader's keys and
// values and the command line's subcommands. And the one text hash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace phong {

// The shortest text that reads back as the same double (std::to_chars), with "-0" printed as
// "0": 0.1 → "0.1", 1e300 → "1e+300", 2 → "2".
std::string format_number(double x);

// "[x, y, z]", each by format_number.
std::string format_vec(const Vec3& v);

// "a, b or c": the words joined by ", ", `last_join` between the last two.
std::string plain_list(const std::vector<std::string_view>& words, std::string_view last_join = " or ");

// The file name's extension with its dot, in ASCII lower case (".EXR" → ".exr"; "" for none):
// what picks a file's format everywhere (images, meshes).
std::string lower_extension(const std::filesystem::path& path);

// FNV-1a, 64 bits, of the bytes: names a text by its content (the exporter's include files,
// an image file's "phong:image" identity).
std::uint64_t fnv1a_64(std::string_view bytes);

// Optimal string alignment distance (Levenshtein plus adjacent transpositions).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The closest candidate within edit distance 2 (and closer than the word's own length, so "x"
// does not suggest "n"); ties go to the earlier candidate.
std::optional<std::string_view> closest(std::string_view word, const std::vector<std::string_view>& candidates);

}  // namespace phong
