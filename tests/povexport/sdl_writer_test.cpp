// Unit tests of the SDL formatting: numbers, comments, every finish term, matrix layout,
// windowed blending, non-finite values. No POV-Ray needed.
#include <cmath>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

#include "povexport/sdl_writer.h"

namespace phong::pov {
namespace {

TEST(SdlWriter, NumbersHaveSeventeenSignificantDigitsAndRoundTrip) {
  EXPECT_EQ(sdl_number(0.1), "0.10000000000000001");
  EXPECT_EQ(sdl_number(1), "1");
  EXPECT_EQ(sdl_number(-2.5), "-2.5");
  EXPECT_EQ(sdl_number(-0.0), "0");
  EXPECT_EQ(sdl_number(1e30), "1e+30");
  for (double v : {0.1, 1.0 / 3.0, 1e-300, 123456789.123456789, -2.5, 6.02214076e23, 4.9e-324})
    EXPECT_EQ(std::strtod(sdl_number(v).c_str(), nullptr), v) << v;
}

TEST(SdlWriter, CommentsKeepOnlySafeCharacters) {
  EXPECT_EQ(sanitize_comment("ok_Name-1 2"), "ok_Name-1 2");
  EXPECT_EQ(sanitize_comment("a}\n#declare{/*\"<>"), "a___declare______");
  EXPECT_EQ(sanitize_comment(std::string(200, 'x')).size(), 80u);
}

PovScene one_sphere() {
  PovScene s;
  s.source = "t.json";
  PovTexture t;
  t.pigment = {0.5, 0.25, 1};
  t.finish = {0.1, 0.6, 0.5, 10, 0, 0.05};
  s.textures.push_back(t);
  PovObject o;
  o.shape = PovSphere{{1, 2, 3}, 0.5};
  o.origin = "objects/0";
  s.objects.push_back(o);
  return s;
}

TEST(SdlWriter, HeaderFixesVersionGammaAndAmbientLight) {
  PovScene s = one_sphere();
  s.ambient_light = {0.5, 1, 2};
  const SdlText t = write_sdl(s);
  EXPECT_TRUE(t.errors.empty());
  EXPECT_NE(t.text.find("#version 3.7;\nglobal_settings { assumed_gamma 1.0 ambient_light rgb <0.5, 1, 2> max_trace_level 5 }"),
            std::string::npos)
      << t.text;
}

TEST(SdlWriter, FinishWritesEveryTermExplicitly) {
  const SdlText t = write_sdl(one_sphere());
  EXPECT_NE(t.text.find("finish { ambient 0.10000000000000001 diffuse 0.59999999999999998 brilliance 1 phong 0.5 "
                        "phong_size 10 specular 0 roughness 0.050000000000000003 metallic 0 emission 0 reflection 0 }"),
            std::string::npos)
      << t.text;
  EXPECT_NE(t.text.find("pigment { color rgb <0.5, 0.25, 1> }"), std::string::npos);
}

TEST(SdlWriter, CameraHasExplicitVectorsAndNoLookAtAngleOrSky) {
  PovScene s = one_sphere();
  s.camera = {true, {0, 0, -5}, {0, 0, 1}, {-2, 0, 0}, {0, 1.5, 0}};
  const SdlText t = write_sdl(s);
  EXPECT_NE(t.text.find("camera {\n  orthographic\n  location <0, 0, -5>\n  direction <0, 0, 1>\n  right <-2, 0, 0>\n"
                        "  up <0, 1.5, 0>\n}"),
            std::string::npos)
      << t.text;
  EXPECT_EQ(t.text.find("look_at"), std::string::npos);
  EXPECT_EQ(t.text.find("angle"), std::string::npos);
  EXPECT_EQ(t.text.find("sky"), std::string::npos);
}

TEST(SdlWriter, MatrixListsTheColumnsOfOurColumnVectorMatrix) {
  // POV-Ray: x' = v00·x + v10·y + v20·z + v30, …: v_ij is row i of the 4×3 matrix, i.e. column i of ours.
  PovScene s = one_sphere();
  Mat4 m(1.0);
  m[0] = {1, 2, 3, 0};
  m[1] = {4, 5, 6, 0};
  m[2] = {7, 8, 10, 0};
  m[3] = {11, 12, 13, 1};
  s.objects[0].matrix = m;
  const SdlText t = write_sdl(s);
  EXPECT_NE(t.text.find("matrix <1, 2, 3, 4, 5, 6, 7, 8, 10, 11, 12, 13>\n  texture { M0 }"), std::string::npos) << t.text;
}

TEST(SdlWriter, NoShadowObjectsAndNeverShadowlessLights) {
  PovScene s = one_sphere();
  s.objects[0].no_shadow = true;
  s.lights.push_back(PovLight{});
  const SdlText t = write_sdl(s);
  EXPECT_NE(t.text.find("  no_shadow\n}"), std::string::npos);
  EXPECT_EQ(t.text.find("shadowless"), std::string::npos);
}

TEST(SdlWriter, ParallelLightAndFadeAreWritten) {
  PovScene s = one_sphere();
  PovLight l;
  l.location = {0, 0, -8};
  l.parallel = true;
  l.point_at = {0, 0, 0};
  l.fade_distance = 2.5;
  l.fade_power = 2;
  s.lights.push_back(l);
  const SdlText t = write_sdl(s);
  EXPECT_NE(t.text.find("light_source {\n  <0, 0, -8>\n  color rgb <1, 1, 1>\n  fade_distance 2.5 fade_power 2\n"
                        "  parallel point_at <0, 0, 0>\n}"),
            std::string::npos)
      << t.text;
}

TEST(SdlWriter, WindowedPassBlendsEveryTextureWithBlackByTheAttenuation) {
  PovScene s = one_sphere();
  s.window = PovWindow{{3, -1, -4}, 10, 3};
  const SdlText t = write_sdl(s);
  EXPECT_NE(t.text.find("#declare FW = function { max(1 - pow(sqrt((x - (3))*(x - (3)) + (y - (-1))*(y - (-1)) + "
                        "(z - (-4))*(z - (-4))) / (10), (3)), 0) }"),
            std::string::npos)
      << t.text;
  EXPECT_NE(t.text.find("texture { function { FW(x, y, z) } texture_map { [0 MB] [1 M0] } }"), std::string::npos);
}

TEST(SdlWriter, MeshWritesVerticesNormalsAndFaces) {
  PovScene s = one_sphere();
  PovMesh2 m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, -1}, {0, 0, -1}, {0, 0, -1}};
  m.faces = {{0, 1, 2}};
  s.objects[0].shape = m;
  const SdlText t = write_sdl(s);
  EXPECT_NE(t.text.find("mesh2 {\n  vertex_vectors {\n    3,\n    <0, 0, 0>,\n    <1, 0, 0>,\n    <0, 1, 0>\n  }\n"
                        "  normal_vectors {\n    3,"),
            std::string::npos)
      << t.text;
  EXPECT_NE(t.text.find("  face_indices {\n    1,\n    <0, 1, 2>\n  }\n"), std::string::npos);
}

// The text of the one object of a pass (which has no comment): all that follows the last
// texture declaration.
std::string object_text(const PovScene& s) {
  const SdlText t = write_sdl(s);
  EXPECT_TRUE(t.errors.empty()) << format(t.errors);
  const std::size_t end = t.text.find("\n}\n", t.text.rfind("#declare M"));
  return end == std::string::npos ? std::string() : t.text.substr(end + 3);
}

TEST(SdlWriter, CylinderIsBaseCapRadiusAndOpenOnItsOwnLine) {
  PovScene s = one_sphere();
  s.objects[0].shape = PovCylinder{{1, 2, 3}, {4, 5, 6}, 0.5, false};
  EXPECT_EQ(object_text(s), "cylinder {\n  <1, 2, 3>, <4, 5, 6>, 0.5\n  texture { M0 }\n}\n");
  s.objects[0].shape = PovCylinder{{1, 2, 3}, {4, 5, 6}, 0.5, true};
  s.objects[0].no_shadow = true;
  EXPECT_EQ(object_text(s), "cylinder {\n  <1, 2, 3>, <4, 5, 6>, 0.5\n  open\n  texture { M0 }\n  no_shadow\n}\n");
}

TEST(SdlWriter, ConeIsBaseBaseRadiusCapCapRadius) {
  PovScene s = one_sphere();
  s.objects[0].shape = PovCone{{0, 0, 0}, 0, {0, 2, 0}, 1.5, true};
  Mat4 m(1.0);
  m[3] = glm::dvec4(7, 8, 9, 1);
  s.objects[0].matrix = m;
  EXPECT_EQ(object_text(s), "cone {\n  <0, 0, 0>, 0, <0, 2, 0>, 1.5\n  open\n  matrix <1, 0, 0, 0, 1, 0, 0, 0, 1, 7, 8, 9>\n"
                            "  texture { M0 }\n}\n");
  s.objects[0].shape = PovCone{{0, 0, 0}, 2, {0, 1, 0}, 0.25, false};
  s.objects[0].matrix.reset();
  EXPECT_EQ(object_text(s), "cone {\n  <0, 0, 0>, 2, <0, 1, 0>, 0.25\n  texture { M0 }\n}\n");
}

TEST(SdlWriter, DiscWritesItsHoleRadiusOnlyWhenThereIsAHole) {
  PovScene s = one_sphere();
  s.objects[0].shape = PovDisc{{0, 0, 1}, {0, 1, 0}, 2, 0.5};
  EXPECT_EQ(object_text(s), "disc {\n  <0, 0, 1>, <0, 1, 0>, 2, 0.5\n  texture { M0 }\n}\n");
  s.objects[0].shape = PovDisc{{0, 0, 1}, {0, 1, 0}, 2, 0};
  EXPECT_EQ(object_text(s), "disc {\n  <0, 0, 1>, <0, 1, 0>, 2\n  texture { M0 }\n}\n");
}

TEST(SdlWriter, NewKindsReportNonFiniteNumbers) {
  PovScene s = one_sphere();
  s.objects[0].shape = PovCone{{0, 0, 0}, std::numeric_limits<double>::infinity(), {0, 1, 0}, 0, false};
  const SdlText t = write_sdl(s);
  ASSERT_EQ(t.errors.size(), 1u);
  EXPECT_NE(t.errors[0].message.find("base radius is not finite (inf)"), std::string::npos) << t.errors[0].message;
}

TEST(SdlWriter, NonFiniteNumberIsADiagnosticNamingWhere) {
  PovScene s = one_sphere();
  std::get<PovSphere>(s.objects[0].shape).radius = std::numeric_limits<double>::quiet_NaN();
  s.textures[0].pigment.y = std::numeric_limits<double>::infinity();
  const SdlText t = write_sdl(s);
  ASSERT_EQ(t.errors.size(), 2u);
  EXPECT_EQ(t.errors[0].location, "t.json#/materials/0");
  EXPECT_NE(t.errors[0].message.find("colour is not finite (inf)"), std::string::npos);
  EXPECT_EQ(t.errors[1].location, "t.json#/objects/0");
  EXPECT_NE(t.errors[1].message.find("radius is not finite (nan)"), std::string::npos);
  EXPECT_EQ(t.text.find("nan"), std::string::npos);
  EXPECT_EQ(t.text.find("inf"), std::string::npos);
}

TEST(SdlWriter, ColourBeyondFloat32IsADiagnostic) {
  PovScene s = one_sphere();
  s.textures[0].pigment.x = 1e39;
  EXPECT_EQ(write_sdl(s).errors.size(), 1u);
}

TEST(SdlWriter, DeclaredMeshIsAnObjectNamingItsIncludeIdentifier) {
  // The pass #includes the declaration after the header and wraps the identifier in an object
  // that carries this object's matrix, texture and shadow flag.
  PovScene s = one_sphere();
  s.includes = {"phong-mesh0-0123456789abcdef.inc"};
  s.objects[0].shape = PovDeclared{"Phong_Mesh_0"};
  s.objects[0].no_shadow = true;
  const SdlText t = write_sdl(s);
  EXPECT_TRUE(t.errors.empty()) << format(t.errors);
  EXPECT_NE(t.text.find("max_trace_level 5 }\n#include \"phong-mesh0-0123456789abcdef.inc\"\ncamera {"), std::string::npos)
      << t.text;
  EXPECT_NE(t.text.find("object {\n  Phong_Mesh_0\n  texture { M0 }\n  no_shadow\n}\n"), std::string::npos) << t.text;
}

TEST(SdlWriter, DeclarationIsTheMesh2AloneUnderItsIdentifier) {
  PovMeshDeclaration d;
  d.identifier = "Phong_Mesh_3";
  d.mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  d.mesh.faces = {{0, 1, 2}};
  d.comment = "mesh of object 3";
  d.name = "bunny\n#declare X = 1;";
  d.origin = "objects/3";
  const SdlText t = write_declaration(d, "t.json");
  EXPECT_TRUE(t.errors.empty());
  EXPECT_EQ(t.text, "// mesh of object 3 bunny__declare X _ 1_\n#declare Phong_Mesh_3 = mesh2 {\n  vertex_vectors {\n    3,\n"
                    "    <0, 0, 0>,\n    <1, 0, 0>,\n    <0, 1, 0>\n  }\n  face_indices {\n    1,\n    <0, 1, 2>\n  }\n}\n");
}

TEST(SdlWriter, OnlyGeneratedIdentifiersAndIncludeNamesAreWritten) {
  EXPECT_TRUE(is_sdl_identifier("Phong_Mesh_12"));
  EXPECT_TRUE(is_include_name("phong-mesh12-00ff.inc"));
  for (const char* bad : {"", "1x", "a b", "a\"b", "a;b"}) EXPECT_FALSE(is_sdl_identifier(bad)) << bad;
  for (const char* bad : {"", ".hidden", "-x.inc", "a/b.inc", "a\"b.inc", "a b.inc", "../x.inc"}) EXPECT_FALSE(is_include_name(bad)) << bad;
  PovScene s = one_sphere();
  s.includes = {"a\"} #declare"};
  s.objects[0].shape = PovDeclared{"x } light_source"};
  const SdlText t = write_sdl(s);
  EXPECT_EQ(t.errors.size(), 2u);
  EXPECT_EQ(t.text.find("#include"), std::string::npos) << t.text;
  EXPECT_EQ(t.text.find("light_source"), std::string::npos) << t.text;
  PovMeshDeclaration d;
  d.identifier = "x = 1; light_source";
  const SdlText decl = write_declaration(d, "t.json");
  EXPECT_EQ(decl.errors.size(), 1u);
  EXPECT_EQ(decl.text.find("light_source"), std::string::npos) << decl.text;
}

}  // namespace
}  // namespace phong::pov
