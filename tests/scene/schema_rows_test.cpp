// The JSON Schema (scenes/phong-scene.schema.json) against the loader's tables: the schema's
// object "type" enumeration, each type's properties, and the attenuation models and their
// parameters are the loader's rows (object_kinds(), attenuation_models()), names in the same
// order. A kind or model added on one side only, or a key, fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "scene/loader.h"

namespace phong {
namespace {

using Json = nlohmann::json;

Json read_schema() {
  const std::filesystem::path path = std::filesystem::path(PHONG_SCENES_DIR) / "phong-scene.schema.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return Json::parse(in);
}

// The variants of a oneOf, by the constant of their discriminating key (`type` or `model`), in
// order of first appearance; the properties of all branches with one constant (the mesh has
// two: file, and inline arrays) together.
struct SchemaVariants {
  std::vector<std::string> names;
  std::map<std::string, std::set<std::string>> properties;
};

SchemaVariants variants(const Json& one_of, const std::string& discriminator) {
  SchemaVariants out;
  for (const Json& branch : one_of) {
    const std::string name = branch.at("properties").at(discriminator).at("const").get<std::string>();
    if (std::find(out.names.begin(), out.names.end(), name) == out.names.end()) out.names.push_back(name);
    for (const auto& [key, value] : branch.at("properties").items()) out.properties[name].insert(key);
  }
  return out;
}

std::vector<std::string> names_of(const std::vector<FormatVariant>& rows) {
  std::vector<std::string> names;
  for (const FormatVariant& row : rows) names.push_back(row.name);
  return names;
}

TEST(SchemaMatchesLoaderRows, ObjectTypesAreTheLoadersKindsInOrder) {
  const SchemaVariants schema = variants(read_schema().at("$defs").at("object").at("oneOf"), "type");
  EXPECT_EQ(schema.names, names_of(object_kinds()));
  // The loader's kinds are scene.h's Shape list: sphere … disc (8 kinds today).
  EXPECT_EQ(object_kinds().size(), std::variant_size_v<Shape>);
}

TEST(SchemaMatchesLoaderRows, EachObjectTypeHasTheCommonKeysAndItsOwn) {
  const SchemaVariants schema = variants(read_schema().at("$defs").at("object").at("oneOf"), "type");
  const std::vector<std::string> common = common_object_keys();
  for (const FormatVariant& kind : object_kinds()) {
    std::set<std::string> expected(common.begin(), common.end());
    expected.insert(kind.keys.begin(), kind.keys.end());
    EXPECT_EQ(schema.properties.count(kind.name) ? schema.properties.at(kind.name) : std::set<std::string>{},
              expected)
        << "properties of the schema's \"" << kind.name << "\"";
  }
}

TEST(SchemaMatchesLoaderRows, AttenuationModelsAndParametersAreTheLoaders) {
  const SchemaVariants schema =
      variants(read_schema().at("$defs").at("attenuation").at("oneOf"), "model");
  EXPECT_EQ(schema.names, names_of(attenuation_models()));
  EXPECT_EQ(attenuation_models().size(), std::variant_size_v<Attenuation>);
  for (const FormatVariant& model : attenuation_models()) {
    std::set<std::string> expected{"model"};
    expected.insert(model.keys.begin(), model.keys.end());
    EXPECT_EQ(schema.properties.count(model.name) ? schema.properties.at(model.name) : std::set<std::string>{},
              expected)
        << "properties of the schema's model \"" << model.name << "\"";
  }
}

// The rows' names are the kinds' own kName, so scene.h, the loader and (above) the schema agree.
TEST(SchemaMatchesLoaderRows, RowNamesAreTheKindNames) {
  const std::vector<std::string> kinds = names_of(object_kinds());
  ASSERT_EQ(kinds.size(), 8u);
  const std::vector<std::string> expected{Sphere::kName, Plane::kName,    Box::kName,  Triangle::kName,
                                          Mesh::kName,   Cylinder::kName, Cone::kName, Disc::kName};
  EXPECT_EQ(kinds, expected);
  const std::vector<std::string> models{NoAttenuation::kName, InverseSquare::kName, Windowed::kName,
                                        PovFade::kName};
  EXPECT_EQ(names_of(attenuation_models()), models);
}

}  // namespace
}  // namespace phong
