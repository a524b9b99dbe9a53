// The OBJ loader's fast parser against its general parser (obj_loader.h). On well-formed files,
// tricky ones written here and seeded random ones, the fast parser must accept the file and build
// exactly the general parser's mesh, bit for bit. On files with anything to report, or with
// lines it does not read itself, it must give up, so that the general parser reports them.
#include "scene/obj_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace phong {
namespace {

using obj_detail::load_obj_file_fast;
using obj_detail::load_obj_text_fast;
using obj_detail::load_obj_text_general;

// Bit for bit, so that -0.0 and 0.0 differ.
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Shows the control characters of a test input in failure messages.
std::string visible(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '\n') out += "\\n\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c == '\0') out += "\\0";
    else out += c;
  }
  return out;
}

// The general parser loads `text` without errors, the fast one accepts it, and their results
// are identical.
void expect_fast_equals_general(const std::string& text) {
  const ObjLoadResult general = load_obj_text_general(text, "test.obj");
  ASSERT_TRUE(general.ok()) << format(general.errors) << "in:\n" << visible(text);
  const std::optional<ObjLoadResult> fast = load_obj_text_fast(text, "test.obj");
  ASSERT_TRUE(fast.has_value()) << "the fast parser gave up on:\n" << visible(text);
  EXPECT_TRUE(fast->ok()) << format(fast->errors);
  EXPECT_TRUE(same_bits(fast->mesh.positions, general.mesh.positions)) << visible(text);
  EXPECT_TRUE(same_bits(fast->mesh.normals, general.mesh.normals)) << visible(text);
  EXPECT_TRUE(same_bits(fast->mesh.indices, general.mesh.indices)) << visible(text);
  EXPECT_EQ(fast->mesh.file, general.mesh.file);
}

// v lines whose coordinates are `numbers` in turn, then triangles using every vertex.
std::string vertices_with(const std::vector<std::string>& numbers) {
  std::string text;
  std::size_t count = 0;
  for (std::size_t k = 0; k < numbers.size(); ++k, ++count) {
    text += "v " + numbers[k] + " " + numbers[(k + 1) % numbers.size()] + " " +
            numbers[(k + 2) % numbers.size()] + "\n";
  }
  for (; count < 3; ++count) text += "v 0 0 0\n";
  for (std::size_t k = 0; k + 2 < count; ++k)
    text += "f " + std::to_string(k + 1) + " " + std::to_string(k + 2) + " " +
            std::to_string(k + 3) + "\n";
  return text;
}

TEST(ObjFastParser, ReadsNumbersAsTheGeneralParserDoes) {
  // Plain decimals take Clinger's fast path; everything else goes through from_chars as in
  // the general parser: exponents, a leading '+', "5." and ".5", 16 digits and more,
  // underflow to a subnormal or to zero.
  expect_fast_equals_general(vertices_with({
      "0", "-0", "0.0", "-0.0", "+0.0", "1", "-1", "+1", "0.3", "-0.5257311", "0.8506508",
      "1e-5", "-1e-5", "1E+5", "2.5e3", "+2.5", "5.", ".5", "-.5", "0001.5000",
      "123456789012345", "1234567890123456", "12345678901234567", "0.123456789012345",
      "0.1000000000000000055511151231257827", "9007199254740993", "3.14159265358979323846",
      "2.2250738585072014e-308", "4.9e-324", "1e-400", "-1e-400", "1.7976931348623157e308",
      "999999999999999", "0.000000000000001", "100000000000000.0"}));
}

TEST(ObjFastParser, PlainDecimalsAreTheCorrectlyRoundedDoubles) {
  // Random "[-]digits.digits" of 1 to 17 digits (over 15 leave the fast path), compared with
  // the general parser's from_chars, which rounds correctly; and three values checked outright.
  std::mt19937 random(20240611);
  std::vector<std::string> numbers;
  for (int k = 0; k < 20000; ++k) {
    const int digits = 1 + static_cast<int>(random() % 17);
    const int fraction = static_cast<int>(random() % static_cast<unsigned>(digits + 1));
    std::string x = random() % 2 ? "-" : "";
    for (int d = 0; d < digits; ++d) {
      if (d == digits - fraction) x += d == 0 ? "0." : ".";
      x += static_cast<char>('0' + random() % 10);
    }
    numbers.push_back(x);
  }
  expect_fast_equals_general(vertices_with(numbers));
  const std::optional<ObjLoadResult> r =
      load_obj_text_fast("v 0.3 -0 0.1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "test.obj");
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->mesh.positions[0].x, 0.3);
  EXPECT_TRUE(std::signbit(r->mesh.positions[0].y));  // "-0" is -0.0, as from_chars reads it
  EXPECT_EQ(r->mesh.positions[0].z, 0.1);
}

TEST(ObjFastParser, ReadsLineLayoutsAsTheGeneralParserDoes) {
  const std::string body = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n";
  expect_fast_equals_general(body);
  // Tabs and runs of blanks, leading and trailing; CRLF, a lone CR, no newline at the end.
  expect_fast_equals_general("\tv\t0 \t0\t 0\nv  1  0  0 \n  v 1 1 0\t\nf\t1 \t2\t 3\t");
  expect_fast_equals_general("v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nf 1 2 3\r\n");
  expect_fast_equals_general("v 0 0 0\rv 1 0 0\rv 1 1 0\rf 1 2 3\r");
  expect_fast_equals_general("v 0 0 0\n\r\nv 1 0 0\n\n\nv 1 1 0\r\rf 1 2 3");
  // Lines without geometry: comments, texture coordinates, groups, objects, materials,
  // smoothing groups, unknown commands; a "v" with w or colours; "v" or "f" alone.
  expect_fast_equals_general(
      "# a comment\nmtllib a.mtl\no thing\ng\ng left right\nusemtl red\nusemtl\ns 1\ns off\n"
      "vt 0.5 0.5\nvt x y\nvp 1 2\ncstype bezier\nv\nf\n"
      "v 0 0 0 1\nv 1 0 0 0.5 0.5 0.5\nv 1 1 0 1 0 0 0 9\n# f 9 9 9\nf 1 2 3\n");
}

TEST(ObjFastParser, ReadsFacesAsTheGeneralParserDoes) {
  const std::string square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 3\nvt 0 0\n";
  // Every corner form; relative indices for v and vn, and a relative vt that reaches before
  // the first "vt" (tinyobjloader allows it).
  expect_fast_equals_general(square + "f 1 2 3\nf 1/1 3/1 4/-1\n");
  expect_fast_equals_general(square + "f 1//1 2//2 3//1\nf -4//-2 -2//-1 -1//-1\n");
  expect_fast_equals_general(square + "f 1/1/1 2/1/2 3/-1/1 4/-5/-1\n");
  // Some corners without normals: the file's normals are dropped, vertices keyed by v alone
  // (the fast parser reads the file a second time).
  expect_fast_equals_general(square + "f 1//1 2//1 3//1\nf 1//1 3 4//2\n");
  expect_fast_equals_general(square + "f 1 2 3\nf 1//1 3//1 4//2\n");
  // A relative normal index reaching before the first "vn" means "no normal".
  expect_fast_equals_general("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1//-1 2//-1 3//-1\nvn 0 0 1\n");
  // One position with two normals; a zero normal, repaired from the faces around it.
  expect_fast_equals_general(square + "vn 0 0 0\nf 1//1 2//1 3//3\nf 1//2 3//2 4//3\n");
  // Positions and normals defined between faces; faces using only earlier ones.
  expect_fast_equals_general(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nv 5 5 5\nvn 1 0 0\n"
      "f -1//-1 -2//-2 -3//-2\n");
  // Polygons: a quad, a concave hexagon (ear clipping), and 20 and 300 corners.
  expect_fast_equals_general(square + "f 1 2 3 4\n");
  expect_fast_equals_general(
      "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 3 4 5 6 1 2\n");
  for (const int n : {20, 300}) {
    std::string polygon;
    for (int k = 0; k < n; ++k) {
      const double angle = 2 * 3.141592653589793 * k / n;
      // every third corner pulled in: concave
      const double r = k % 3 ? 1.0 : 0.6;
      polygon += "v " + std::to_string(r * std::cos(angle)) + " " +
                 std::to_string(r * std::sin(angle)) + " 0\n";
    }
    polygon += "f";
    for (int k = 1; k <= n; ++k) {
      polygon += ' ';
      polygon += std::to_string(k);
    }
    expect_fast_equals_general(polygon + "\n");
  }
  // A degenerate polygon (no ear anywhere).
  expect_fast_equals_general("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3 1 2 3 1 2 3\n");
}

TEST(ObjFastParser, GivesUpWhereTheGeneralParserHasSomethingToSay) {
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\n";
  const std::vector<std::string> texts = {
      // errors
      "", "# no faces\nv 0 0 0\n", triangle + "f 1 2\n", triangle + "f 1 2 4\n",
      triangle + "f 0 1 2\n", triangle + "f -4 1 2\n", triangle + "f 1//2 2//1 3//1\n",
      triangle + "f 1/0/1 2/1/1 3/1/1\n", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
      "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
      "v 1.0abc 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", triangle + "f 1/ 2/ 3/\n",
      triangle + "f 1// 2// 3//\n", triangle + "f 1 2 3 # comment\n",
      triangle + "f 1 2 3\nl 1 2\n", triangle + "f 1 2 3\np 1\n", triangle + "f 1 2 3\nvw 0 1 -1\n",
      // well-formed, but outside what the fast parser reads: a '+' index, ten digits, a NUL
      // byte, a later "v" or "vn" named by a face
      triangle + "f +1 2 3\n", triangle + "f 0000000001 2 3\n",
      triangle + std::string("f 1 2 3\0 x\n", 11), "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\nvn 0 0 1\n",
      triangle + "f 1 2 3\nt a 1/0/0 3\n"};
  for (const std::string& text : texts) {
    EXPECT_FALSE(load_obj_text_fast(text, "test.obj").has_value()) << visible(text);
    const ObjLoadResult loaded = load_obj_text(text, "test.obj");
    const ObjLoadResult general = load_obj_text_general(text, "test.obj");
    EXPECT_EQ(format(loaded.errors), format(general.errors)) << visible(text);
    EXPECT_TRUE(same_bits(loaded.mesh.indices, general.mesh.indices)) << visible(text);
  }
}

// A random well-formed file of the kind the fast parser reads: numbers in every accepted
// spelling, every corner form, absolute and relative indices, polygons, some corners without
// normals, blanks and line ends of every kind, lines without geometry.
std::string random_obj(std::mt19937& engine) {
  const auto random = [&] { return static_cast<unsigned>(engine()); };
  const auto pick = [&](const std::vector<std::string>& options) -> const std::string& {
    return options[random() % options.size()];
  };
  const auto chance = [&](unsigned percent) { return random() % 100 < percent; };
  static const std::vector<std::string> numbers = {
      "0", "-0", "1", "-1", "+1", "0.5", "-0.25", "0.3", "1e-5", "-1E+2", "2.5e-1", "+0.75",
      ".5", "5.", "0.1234567890123", "12345.678901234567"};
  const std::string newline = pick({"\n", "\r\n", "\r"});
  const auto blank = [&] { return chance(80) ? std::string(" ") : pick({"\t", "  ", " \t"}); };
  const auto number = [&] {
    return chance(30) ? pick(numbers) : std::to_string(static_cast<double>(random() % 1000) / 100);
  };
  const unsigned corner_form = random() % 4;  // v, v/vt, v//vn, v/vt/vn
  const bool some_without_normals = chance(20);
  std::string text;
  int positions = 0;
  int normals = 0;
  const auto add_line = [&](const char* keyword) {
    text += keyword;
    for (int k = 0; k < 3; ++k) text += blank() + number();
    text += newline;
  };
  const auto index = [&](int count) {  // absolute 1…count or relative −count…−1
    const int i = 1 + static_cast<int>(random() % static_cast<unsigned>(count));
    return std::to_string(chance(30) ? i - count - 1 : i);
  };
  const auto add_face = [&] {
    const int corners = chance(70) ? 3 : 4 + static_cast<int>(random() % 5);
    text += "f";
    for (int k = 0; k < corners; ++k) {
      const unsigned form = some_without_normals && chance(15) ? 0 : corner_form;
      const std::string texture = std::to_string(1 + random() % 3);
      text += blank() + index(positions);
      if (form == 1) text += "/" + texture;
      if (form == 2) text += "//" + index(normals);
      if (form == 3) text += "/" + texture + "/" + index(normals);
    }
    text += (chance(10) ? blank() : "") + newline;
  };
  for (; positions < 4; ++positions) add_line("v");
  for (; normals < 1; ++normals) add_line("vn");
  add_face();
  const int lines = static_cast<int>(random() % 40);
  for (int line = 0; line < lines; ++line) {
    const unsigned kind = random() % 100;
    if (kind < 25) {
      add_line("v");
      ++positions;
    } else if (kind < 35) {
      add_line("vn");
      ++normals;
    } else if (kind < 80) {
      add_face();
    } else {
      text += pick({"# comment", "g part", "o object", "usemtl red", "s 1", "vt 0.5 0.5", "",
                    "  "}) +
              newline;
    }
  }
  return text;
}

TEST(ObjFastParser, RandomWellFormedFilesMatchTheGeneralParser) {
  std::mt19937 random(7);
  for (int k = 0; k < 2000; ++k) {
    expect_fast_equals_general(random_obj(random));
    if (testing::Test::HasFatalFailure()) return;
  }
}

// The fast parser reading a file a piece at a time (read_obj_file's way) builds exactly what it
// builds from the whole text, or gives up where that does: pieces of every size from 1 byte, so
// that pieces end inside numbers, between "\r" and "\n", in runs of line ends and without
// any line end at all; files with every kind of line end, restarts without normals, and files
// it gives up on.
std::optional<ObjLoadResult> fast_in_pieces(const std::string& text, std::size_t piece_bytes) {
  std::FILE* file = std::tmpfile();
  EXPECT_NE(file, nullptr);
  if (file == nullptr) return std::nullopt;
  EXPECT_EQ(std::fwrite(text.data(), 1, text.size(), file), text.size());
  std::optional<ObjLoadResult> r = load_obj_file_fast(file, text.size(), "test.obj", piece_bytes);
  std::fclose(file);
  return r;
}

void expect_pieces_equal_whole(const std::string& text) {
  const std::optional<ObjLoadResult> whole = load_obj_text_fast(text, "test.obj");
  for (const std::size_t piece : {1, 2, 3, 5, 8, 13, 64, 1 << 20}) {
    const std::optional<ObjLoadResult> pieces = fast_in_pieces(text, piece);
    ASSERT_EQ(pieces.has_value(), whole.has_value()) << piece << "-byte pieces of:\n" << visible(text);
    if (!whole) continue;
    EXPECT_TRUE(same_bits(pieces->mesh.positions, whole->mesh.positions)) << piece << ": " << visible(text);
    EXPECT_TRUE(same_bits(pieces->mesh.normals, whole->mesh.normals)) << piece << ": " << visible(text);
    EXPECT_TRUE(same_bits(pieces->mesh.indices, whole->mesh.indices)) << piece << ": " << visible(text);
    EXPECT_EQ(pieces->mesh.file, whole->mesh.file);
  }
}

TEST(ObjFastParser, ReadsAFileInPiecesAsItReadsItsWholeText) {
  const std::string square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 3\nvt 0 0\n";
  const std::vector<std::string> texts = {
      "v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nf 1 2 3\r\n", "v 0 0 0\rv 1 0 0\rv 1 1 0\rf 1 2 3\r",
      "v 0 0 0\n\r\nv 1 0 0\n\n\nv 1 1 0\r\rf 1 2 3", "\tv\t0 \t0\t 0\nv  1  0  0 \n  v 1 1 0\t\nf\t1 \t2\t 3\t",
      "v 0 0 0\r\r\nv 1 0 0\r\n\r\nv 1 1 0\n\rf 1 2 3\r\n\r",
      square + "f 1//1 2//1 3//1\nf 1//1 3 4//2\n",  // a corner without a normal: read again
      square + "f 1 2 3\nf 1//1 3//1 4//2\n",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nv 5 5 5\nvn 1 0 0\nf -1//-1 -2//-2 -3//-2\n",
      // given up on: errors, and lines the fast parser leaves to the general one
      "", square + "f 1 2\n", square + "f 1 2 3\nl 1 2\n", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n",
      square + std::string("f 1 2 3\0 x\n", 11), "v 1.0abc 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"};
  for (const std::string& text : texts) {
    expect_pieces_equal_whole(text);
    if (testing::Test::HasFatalFailure()) return;
  }
  std::mt19937 random(11);
  for (int k = 0; k < 300; ++k) {
    expect_pieces_equal_whole(random_obj(random));
    if (testing::Test::HasFatalFailure()) return;
  }
}

// read_obj_file: the fast parser's mesh where it reads the file, the general parser's result
// (its messages) where it gives up, and a file that cannot be read told apart with its reason.
TEST(ObjFastParser, ReadObjFileFallsBackToTheGeneralParserOnTheWholeFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "phong-read-obj-file-test";
  std::filesystem::create_directories(dir);
  const std::vector<std::string> texts = {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
                                          "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
                                          "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2\n"};
  for (const std::string& text : texts) {
    const std::filesystem::path path = dir / "mesh.obj";
    std::ofstream(path, std::ios::binary) << text;
    ObjLoadResult read;
    std::string reason;
    ASSERT_TRUE(read_obj_file(path, read, reason)) << reason;
    const ObjLoadResult expected = load_obj_text(text, path);
    EXPECT_EQ(format(read.errors), format(expected.errors)) << visible(text);
    EXPECT_TRUE(same_bits(read.mesh.positions, expected.mesh.positions)) << visible(text);
    EXPECT_TRUE(same_bits(read.mesh.indices, expected.mesh.indices)) << visible(text);
    EXPECT_EQ(read.mesh.file, path);
  }
  ObjLoadResult untouched;
  untouched.mesh.positions.push_back(Vec3(7));
  std::string reason;
  EXPECT_FALSE(read_obj_file(dir, untouched, reason));
  EXPECT_EQ(reason, "Is a directory");
  EXPECT_FALSE(read_obj_file(dir / "missing.obj", untouched, reason));
  EXPECT_EQ(reason, "No such file or directory");
  EXPECT_EQ(untouched.mesh.positions.size(), 1u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace phong
