// A generic reader of JSON documents for loaders that report every error with its place (the
// phong format, scene/loader.cpp, is its one user). It knows nothing of scenes:
// * parsing: a SAX handler of our own builds an order-preserving DOM and reports duplicate keys
//   with their places; a syntax error becomes one diagnostic at its line and column, in words;
// * places: `At`, a chain of member and element steps, gives each error its RFC 6901 JSON
//   pointer and its rank in document order; the Reporter sorts the errors into that order and
//   caps them (CappedDiagnostics);
// * typed access: field/required/number/integer/vec3/direction/choice/check_keys, each
//   reporting what is wrong and returning nothing;
// * text for messages: quoting, "got …" descriptions, lists and "did you mean".
// Internal to phong_scene: nlohmann-json stays private to that library.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/diagnostics.h"
#include "scene/scene.h"
#include "scene/text.h"

namespace phong::json {

using Json = nlohmann::ordered_json;
using Keys = std::vector<std::string_view>;

// ----- text for messages -----

// A JSON string literal, escaped, for quoting keys and values in messages.
std::string quote(std::string_view s);

// "-1", "an array of 2 elements", "the string \"white\"", "the string \"1\" (a number in
// quotes: write 1 without them)", … for "expected …, got X".
std::string describe(const Json& v);

// Like describe, but shows a string's value: for enumerations and constants.
std::string describe_value(const Json& v);

// "a, b or c" (scene/text.h), and the same with each word quoted.
using phong::plain_list;
std::string quoted_list(const Keys& words, std::string_view last_join = " or ");

// The closest candidate (scene/text.h: the one "did you mean" rule, also the command line's).
using phong::closest;

// " (did you mean \"radius\"?)" for the closest candidate, or "".
std::string did_you_mean(std::string_view word, const Keys& candidates);

// One RFC 6901 token in a URI fragment: "~" → "~0", "/" → "~1", then percent-encoding of every
// byte that RFC 3986 does not allow in a fragment.
std::string escape_token(std::string_view token);

// ----- places and the error list -----

// A place in the document: a chain of steps up to the root. `rank` is the step's position among
// its siblings (member position in its object, or array index): the path of ranks sorts errors
// into document order.
struct At {
  const At* parent = nullptr;
  std::string_view key;  // member name, when !is_index
  std::size_t rank = 0;
  bool is_index = false;

  At member(std::string_view name, std::size_t position) const {
    return {this, name, position, false};
  }
  At element(std::size_t i) const { return {this, {}, i, true}; }
};

// The errors of one document, at their places, reported in document order: at most
// kMaxReportedErrors of the first 1000 found (the cap stops long loops over big arrays).
class Reporter {
 public:
  static constexpr std::size_t kMaxCollected = 1000;

  explicit Reporter(std::string file) : list_(std::move(file), kMaxReportedErrors, kMaxCollected) {}

  // An error at a value.
  void error(const At& at, std::string message);
  // An error about member `position` of the object at `object`, located at the object (unknown
  // keys: there is no value of theirs to point at).
  void error_at_member(const At& object, std::size_t position, std::string message);
  // An error at a pointer already spelt ("#/a/b"), with its document-order key.
  void add(std::string location, std::vector<std::uint64_t> order, std::string message) {
    list_.add({std::move(location), std::move(message)}, std::move(order));
  }

  bool saturated() const { return list_.full(); }
  bool empty() const { return list_.empty(); }
  const std::string& file() const { return list_.file(); }

  Diagnostics finish() { return list_.finish(); }

 private:
  CappedDiagnostics list_;
};

// ----- parsing -----

// Parses strict JSON into `root` (objects keep their member order). Duplicate keys go to
// `reporter` (the later value wins); a syntax error is returned, at its 1-based line and column
// (columns count code points) of `file`, and then `root` is meaningless.
std::optional<Diagnostic> parse(std::string_view text, const std::string& file, Json& root,
                                Reporter& reporter);

// ----- typed access -----

struct Field {
  const Json* value;
  At at;
};

// The member `key` of `object` with its place, or nothing.
std::optional<Field> field(const Json& object, const At& at, std::string_view key);

enum class Bound { any, positive, non_negative };

// The checks that report to one Reporter. Each returns nothing (or false) when the value is
// wrong, having said why.
class Reader {
 public:
  explicit Reader(Reporter& reporter) : out_(reporter) {}

  bool is_object(const Json& v, const At& at, std::string_view what = "an object");
  bool is_array(const Json& v, const At& at, std::string_view what);

  // Unknown keys are errors at the object, with a hint. Keys of another variant of the object
  // (another camera type, light type, object type, attenuation model) get `foreign(key)` at the
  // member instead.
  void check_keys(const Json& object, const At& at, const Keys& allowed, const Keys& others = {},
                  const std::function<std::string(std::string_view)>& foreign = {});

  // A missing key that is misspelt in the object is reported once, as an unknown key with its
  // hint ("raduis" → "radius"), not also as missing.
  std::optional<Field> required(const Json& object, const At& at, std::string_view key);

  std::optional<std::string> string_value(const Json& v, const At& at);
  std::optional<bool> boolean(const Json& v, const At& at);
  std::optional<double> number(const Json& v, const At& at, Bound bound = Bound::any);

  // An integer: an integer literal, or a number with no fractional part (as JSON Schema's
  // "integer"). With lo <= hi, also checks the range.
  std::optional<long long> integer(const Json& v, const At& at, long long lo = 1,
                                   long long hi = 0);

  std::optional<Vec3> vec3(const Json& v, const At& at, Bound bound = Bound::any);

  // A non-zero vector, normalised when `normalise`.
  std::optional<Vec3> direction(const Json& v, const At& at, bool normalise = true);

  // A string from a fixed set; unknown values get a hint or the list.
  std::optional<std::string> choice(const Json& v, const At& at, std::string_view what,
                                    const Keys& values);

 protected:
  Reporter& out_;
};

}  // namespace phong::json
