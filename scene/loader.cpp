// The phong JSON scene loader, format version 1 (scenes/README.md is the reference). A SAX
// handler of our own builds an order-preserving DOM and reports duplicate keys and number
// overflow with their places; then the DOM is checked and converted, collecting every error
// with its JSON pointer, and the errors are sorted into document order. Nothing here prints.
#include "scene/loader.h"
#include "scene/vector_math.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "scene/obj_loader.h"

namespace phong {
namespace {

using Json = nlohmann::ordered_json;
using Keys = std::vector<std::string_view>;

constexpr std::size_t max_errors = 20;              // reported
constexpr std::size_t max_collected_errors = 1000;  // collected before sorting; stops big loops

// ---------------------------------------------------------------------------------------------
// Text helpers

std::string format_number(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);  // shortest round trip
  return std::string(buffer, result.ptr);
}

std::string format_vec(const Vec3& v) {
  return "[" + format_number(v.x) + ", " + format_number(v.y) + ", " + format_number(v.z) + "]";
}

// A JSON string literal, escaped, for quoting keys and values in messages.
std::string quote(std::string_view s) {
  return Json(std::string(s)).dump();
}

// "a string", "-1", "an array of 2 elements", … for "expected …, got X".
std::string describe(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return v.get<bool>() ? "true" : "false";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
      return v.dump();
    case Json::value_t::number_float:
      return format_number(v.get<double>());
    case Json::value_t::string:
      return "a string";
    case Json::value_t::array:
      if (v.empty()) return "an empty array";
      return "an array of " + std::to_string(v.size()) + (v.size() == 1 ? " element" : " elements");
    case Json::value_t::object:
      return "an object";
    case Json::value_t::binary:
    case Json::value_t::discarded:
      break;
  }
  return "an unsupported value";
}

// Like describe, but shows a string's value: for enumerations and constants.
std::string describe_value(const Json& v) {
  return v.is_string() ? v.dump() : describe(v);
}

std::string quoted_list(const Keys& words, std::string_view last_join = " or ") {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += (i + 1 == words.size()) ? std::string(last_join) : ", ";
    out += quote(words[i]);
  }
  return out;
}

// Optimal string alignment distance (Levenshtein plus adjacent transpositions).
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

// The closest candidate within edit distance 2 (and closer than the word's own length, so "x"
// does not suggest "n"); ties go to the earlier candidate.
std::optional<std::string_view> closest(std::string_view word, const Keys& candidates) {
  std::optional<std::string_view> best;
  std::size_t best_distance = 3;
  for (std::string_view candidate : candidates) {
    const std::size_t distance = edit_distance(word, candidate);
    if (distance < best_distance && distance < word.size()) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

std::string did_you_mean(std::string_view word, const Keys& candidates) {
  if (auto best = closest(word, candidates)) return " (did you mean " + quote(*best) + "?)";
  return "";
}

// One RFC 6901 token in a URI fragment: "~" → "~0", "/" → "~1", then percent-encoding of every
// byte that RFC 3986 does not allow in a fragment.
std::string escape_token(std::string_view token) {
  static constexpr std::string_view allowed = "-._~!$&'()*+,;=:@?";
  static constexpr char hex[] = "0123456789ABCDEF";
  std::string out;
  for (const char c : token) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else if ((u < 0x80 && std::isalnum(u)) || allowed.find(c) != std::string_view::npos) {
      out += c;
    } else {
      out += '%';
      out += hex[u >> 4];
      out += hex[u & 15];
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Locations and the error list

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

struct PathParts {
  std::string pointer;  // "/objects/2/radius"
  std::vector<std::uint64_t> order;
};

PathParts parts_of(const At& at) {
  std::vector<const At*> chain;
  for (const At* a = &at; a->parent; a = a->parent) chain.push_back(a);
  PathParts parts;
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const At& a = **it;
    parts.pointer += '/';
    parts.pointer += a.is_index ? std::to_string(a.rank) : escape_token(a.key);
    parts.order.push_back(2 * static_cast<std::uint64_t>(a.rank) + 1);
  }
  return parts;
}

class Reporter {
 public:
  explicit Reporter(std::string file) : file_(std::move(file)) {}

  // An error at a value.
  void error(const At& at, std::string message) {
    PathParts parts = parts_of(at);
    add(file_ + "#" + parts.pointer, std::move(parts.order), std::move(message));
  }
  // An error about member `position` of the object at `object`, located at the object (unknown
  // keys: there is no value of theirs to point at).
  void error_at_member(const At& object, std::size_t position, std::string message) {
    PathParts parts = parts_of(object);
    parts.order.push_back(2 * static_cast<std::uint64_t>(position) + 1);
    add(file_ + "#" + parts.pointer, std::move(parts.order), std::move(message));
  }
  void add(std::string location, std::vector<std::uint64_t> order, std::string message) {
    if (saturated()) return;
    errors_.push_back({std::move(order), {std::move(location), std::move(message)}});
  }

  bool saturated() const { return errors_.size() >= max_collected_errors; }
  bool empty() const { return errors_.empty(); }
  const std::string& file() const { return file_; }

  Diagnostics finish() {
    std::stable_sort(errors_.begin(), errors_.end(),
                     [](const Entry& a, const Entry& b) { return a.order < b.order; });
    Diagnostics out;
    for (Entry& e : errors_) {
      if (out.size() == max_errors) {
        out.push_back({file_, "too many errors; stopping"});
        break;
      }
      out.push_back(std::move(e.diagnostic));
    }
    return out;
  }

 private:
  struct Entry {
    std::vector<std::uint64_t> order;
    Diagnostic diagnostic;
  };
  std::string file_;
  std::vector<Entry> errors_;
};

// ---------------------------------------------------------------------------------------------
// Parsing: a SAX handler that builds an ordered DOM, reports duplicate keys, and keeps the
// position and text of the first syntax error.

class DomBuilder : public nlohmann::json_sax<Json> {
 public:
  DomBuilder(Json& root, Reporter& reporter) : root_(root), reporter_(reporter) {}

  bool null() override { return put(Json(nullptr)); }
  bool boolean(bool value) override { return put(Json(value)); }
  bool number_integer(number_integer_t value) override { return put(Json(value)); }
  bool number_unsigned(number_unsigned_t value) override { return put(Json(value)); }
  bool number_float(number_float_t value, const string_t&) override { return put(Json(value)); }
  bool string(string_t& value) override { return put(Json(std::move(value))); }
  bool binary(binary_t& value) override { return put(Json::binary(std::move(value))); }

  bool start_object(std::size_t) override { return open(Json::object()); }
  bool start_array(std::size_t) override { return open(Json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& name) override {
    Frame& top = frames_.back();
    auto [it, inserted] = top.positions.try_emplace(name, top.positions.size());
    if (!inserted) {
      // Placed just before the member that follows the duplicate in the document.
      std::string pointer;
      std::vector<std::uint64_t> order;
      for (std::size_t i = 1; i < frames_.size(); ++i) {
        pointer += "/" + frames_[i].token;
        order.push_back(2 * frames_[i].rank + 1);
      }
      order.push_back(2 * static_cast<std::uint64_t>(top.positions.size()));
      reporter_.add(reporter_.file() + "#" + pointer, std::move(order),
                    "duplicate key " + quote(name));
    }
    top.current_key = name;
    top.current_rank = it->second;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    error_position = position;
    error_token = last_token;
    error_id = ex.id;
    error_what = ex.what();
    return false;
  }

  std::size_t error_position = 0;
  std::string error_token;
  int error_id = 0;
  std::string error_what;

 private:
  struct Frame {
    Json* json = nullptr;
    std::string token;  // escaped pointer token of this container in its parent
    std::uint64_t rank = 0;
    std::unordered_map<std::string, std::size_t> positions;  // objects: key → member position
    std::string current_key;
    std::uint64_t current_rank = 0;  // objects: position of current_key; arrays: next index
  };

  // Stores a value where the document is, returning where it went. (A duplicate key overwrites
  // the earlier value in place, as nlohmann does; the duplicate is reported anyway.)
  Json* place(Json value) {
    if (frames_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Frame& top = frames_.back();
    if (top.json->is_object()) {
      // The ordered map is a vector searched linearly; the member's position is known already.
      auto& members = static_cast<Json::object_t::Container&>(top.json->get_ref<Json::object_t&>());
      const auto position = static_cast<std::size_t>(top.current_rank);
      if (position == members.size()) {
        members.emplace_back(top.current_key, std::move(value));
        return &members.back().second;
      }
      members[position].second = std::move(value);
      return &members[position].second;
    }
    top.json->push_back(std::move(value));
    return &top.json->back();
  }

  void advance() {
    if (!frames_.empty() && frames_.back().json->is_array()) ++frames_.back().current_rank;
  }

  bool put(Json value) {
    place(std::move(value));
    advance();
    return true;
  }

  bool open(Json empty) {
    Frame frame;
    if (!frames_.empty()) {
      const Frame& top = frames_.back();
      frame.token =
          top.json->is_object() ? escape_token(top.current_key) : std::to_string(top.current_rank);
      frame.rank = top.current_rank;
    }
    frame.json = place(std::move(empty));
    frames_.push_back(std::move(frame));
    return true;
  }

  bool close() {
    frames_.pop_back();
    advance();
    return true;
  }

  Json& root_;
  Reporter& reporter_;
  std::vector<Frame> frames_;
};

// 1-based line and column (in code points) of byte `offset`; a UTF-8 byte order mark does not
// count as a column.
std::pair<std::size_t, std::size_t> line_and_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  if (line_start == 0 && text.substr(0, 3) == "\xEF\xBB\xBF" && offset >= 3) line_start = 3;
  std::size_t column = 1;
  for (std::size_t i = line_start; i < offset; ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++column;
  }
  return {line, column};
}

void replace_all(std::string& s, std::string_view from, std::string_view to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

// nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error
// while parsing value - unexpected '}'; expected '[', '{', or a literal" → "syntax error:
// unexpected '}'; expected a value".
std::string humanize_syntax_error(std::string what, bool after_comma) {
  if (const std::size_t at = what.find("parse error at line"); at != std::string::npos) {
    if (const std::size_t colon = what.find(": ", at); colon != std::string::npos)
      what.erase(0, colon + 2);
  }
  std::string context;
  if (what.rfind("syntax error while parsing ", 0) == 0) {
    const std::size_t dash = what.find(" - ");
    if (dash != std::string::npos) {
      context = what.substr(27, dash - 27);
      what = "syntax error: " + what.substr(dash + 3);
    }
  }
  // The "last read" text is nlohmann's lexer buffer, often more than the offending token.
  if (const std::size_t at = what.find("; last read: '"); at != std::string::npos) {
    std::size_t end = what.find("'; expected ", at + 14);
    end = end == std::string::npos ? what.size() : end + 1;
    what.erase(at, end - at);
  }
  if (after_comma && what.find("unexpected '}'") != std::string::npos)
    return "syntax error: unexpected '}' after a comma (JSON allows no comma after the last "
           "member)";
  if (after_comma && what.find("unexpected ']'") != std::string::npos)
    return "syntax error: unexpected ']' after a comma (JSON allows no comma after the last "
           "element)";
  if (context == "object key" && what.find("invalid literal") != std::string::npos)
    return "syntax error: expected a key (a string in double quotes)";
  replace_all(what, "expected '[', '{', or a literal", "expected a value");
  replace_all(what, "unexpected number literal", "unexpected number");
  replace_all(what, "unexpected string literal", "unexpected string");
  replace_all(what, "expected string literal", "expected a key (a string)");
  replace_all(what, "; expected end of input", "; expected the end of the document");
  if (context == "object") replace_all(what, "expected '}'", "expected ',' or '}'");
  if (context == "array") replace_all(what, "expected ']'", "expected ',' or ']'");
  replace_all(
      what, "invalid literal",
      "invalid literal (the literals are true, false and null; strings need double quotes)");
  return what;
}

// nlohmann reports the position of the last character it read; for a whole token (a number, a
// string, an invalid literal) the error is placed at the token's first character instead.
Diagnostic syntax_diagnostic(std::string_view text, const std::string& file,
                             const DomBuilder& parser) {
  std::size_t offset = parser.error_position > 0 ? parser.error_position - 1 : 0;
  const std::string& what = parser.error_what;
  const std::string& token = parser.error_token;
  std::string message;
  if (parser.error_id == 406 || what.find("unexpected number literal") != std::string::npos) {
    std::size_t start = token.size();
    while (start > 0 &&
           std::string_view("0123456789+-.eE").find(token[start - 1]) != std::string_view::npos)
      --start;
    const std::string number = token.substr(start);
    offset = offset + 1 >= number.size() ? offset + 1 - number.size() : 0;
    if (parser.error_id == 406) {
      message = "number " + number +
                " is out of range (its magnitude exceeds the largest double, about 1.8e308)";
    }
  } else if (what.find("unexpected string literal") != std::string::npos && !token.empty() &&
             token[0] == '"') {
    offset = offset + 1 >= token.size() ? offset + 1 - token.size() : 0;
  } else if (what.find("invalid literal") != std::string::npos) {
    while (offset > 0 && offset <= text.size() &&
           (std::isalnum(static_cast<unsigned char>(text[offset - 1])) || text[offset - 1] == '_'))
      --offset;
  }
  if (message.empty()) {
    std::size_t before = std::min(offset, text.size());
    while (before > 0 &&
           std::string_view(" \t\r\n").find(text[before - 1]) != std::string_view::npos)
      --before;
    message = humanize_syntax_error(what, before > 0 && text[before - 1] == ',');
  }
  const auto [line, column] = line_and_column(text, offset);
  return {file + ":" + std::to_string(line) + ":" + std::to_string(column), message};
}

// ---------------------------------------------------------------------------------------------
// Typed access to values. Each function reports what is wrong and returns nothing.

struct Field {
  const Json* value;
  At at;
};

std::optional<Field> field(const Json& object, const At& at, std::string_view key) {
  std::size_t position = 0;
  for (auto it = object.begin(); it != object.end(); ++it, ++position) {
    if (it.key() == key) return Field{&it.value(), at.member(it.key(), position)};
  }
  return std::nullopt;
}

enum class Bound { any, positive, non_negative };

const char* expected_number(Bound bound) {
  switch (bound) {
    case Bound::any:
      return "a number";
    case Bound::positive:
      return "a number > 0";
    case Bound::non_negative:
      return "a number >= 0";
  }
  return "a number";
}

class Loader {
 public:
  Loader(Reporter& reporter, Scene& scene) : out_(reporter), scene_(scene) {}

  void load(const Json& root) {
    const At at;
    if (!root.is_object()) {
      out_.error(at, "expected an object (a phong scene), got " + describe(root));
      return;
    }
    if (!header(root, at)) return;
    check_keys(root, at,
               {"$schema", "description", "format", "version", "output", "camera", "ambient",
                "background", "materials", "lights", "objects", "validation"});
    if (auto f = field(root, at, "$schema")) string_value(*f->value, f->at);
    if (auto f = field(root, at, "description")) string_value(*f->value, f->at);
    if (auto f = field(root, at, "output")) output(*f->value, f->at);
    if (auto f = field(root, at, "camera")) camera(*f->value, f->at);
    if (auto f = field(root, at, "ambient")) assign(scene_.ambient, color(*f->value, f->at));
    if (auto f = field(root, at, "background")) assign(scene_.background, color(*f->value, f->at));
    if (auto f = field(root, at, "materials")) materials(*f->value, f->at);
    if (auto f = field(root, at, "lights")) lights(*f->value, f->at);
    if (auto f = field(root, at, "objects")) objects(*f->value, f->at);
    if (auto f = field(root, at, "validation")) validation(*f->value, f->at);
    attach_mesh_files();
  }

 private:
  template <class T>
  static void assign(T& target, const std::optional<T>& value) {
    if (value) target = *value;
  }

  // ----- generic checks -----

  bool is_object(const Json& v, const At& at, std::string_view what = "an object") {
    if (v.is_object()) return true;
    out_.error(at, "expected " + std::string(what) + ", got " + describe(v));
    return false;
  }

  bool is_array(const Json& v, const At& at, std::string_view what) {
    if (v.is_array()) return true;
    out_.error(at, "expected " + std::string(what) + ", got " + describe(v));
    return false;
  }

  // Unknown keys are errors at the object, with a hint. Keys of another variant of the object
  // (another camera type, light type, object type, attenuation model) get `foreign(key)` at the
  // member instead.
  void check_keys(const Json& object, const At& at, const Keys& allowed, const Keys& others = {},
                  const std::function<std::string(std::string_view)>& foreign = {}) {
    std::size_t position = 0;
    for (auto it = object.begin(); it != object.end(); ++it, ++position) {
      const std::string& key = it.key();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      if (foreign && std::find(others.begin(), others.end(), key) != others.end()) {
        out_.error(at.member(key, position), foreign(key));
      } else {
        out_.error_at_member(at, position,
                             "unknown key " + quote(key) + did_you_mean(key, allowed));
      }
    }
  }

  // A missing key that is misspelt in the object is reported once, as an unknown key with its
  // hint ("raduis" → "radius"), not also as missing.
  std::optional<Field> required(const Json& object, const At& at, std::string_view key) {
    auto f = field(object, at, key);
    if (f) return f;
    const Keys wanted{key};
    for (auto it = object.begin(); it != object.end(); ++it) {
      if (closest(it.key(), wanted)) return std::nullopt;
    }
    out_.error(at, "missing required key " + quote(key));
    return std::nullopt;
  }

  std::optional<std::string> string_value(const Json& v, const At& at) {
    if (v.is_string()) return v.get<std::string>();
    out_.error(at, "expected a string, got " + describe(v));
    return std::nullopt;
  }

  std::optional<bool> boolean(const Json& v, const At& at) {
    if (v.is_boolean()) return v.get<bool>();
    out_.error(at, "expected true or false, got " + describe(v));
    return std::nullopt;
  }

  std::optional<double> number(const Json& v, const At& at, Bound bound = Bound::any) {
    if (!v.is_number()) {
      out_.error(at, std::string("expected ") + expected_number(bound) + ", got " + describe(v));
      return std::nullopt;
    }
    const double x = v.get<double>();
    if (!std::isfinite(x)) {
      out_.error(at, "expected a finite number, got " + describe(v));
      return std::nullopt;
    }
    if ((bound == Bound::positive && !(x > 0)) || (bound == Bound::non_negative && !(x >= 0))) {
      out_.error(at, std::string("expected ") + expected_number(bound) + ", got " + describe(v));
      return std::nullopt;
    }
    return x;
  }

  // An integer: an integer literal, or a number with no fractional part (as JSON Schema's
  // "integer"). With lo <= hi, also checks the range.
  std::optional<long long> integer(const Json& v, const At& at, long long lo = 1,
                                   long long hi = 0) {
    const bool ranged = lo <= hi;
    const std::string range =
        ranged ? " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]" : "";
    if (!v.is_number()) {
      out_.error(at, "expected an integer" + range + ", got " + describe(v));
      return std::nullopt;
    }
    long long value = 0;
    bool in_long_range = true;
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      in_long_range = u <= static_cast<std::uint64_t>(std::numeric_limits<long long>::max());
      value = static_cast<long long>(u);
    } else if (v.is_number_integer()) {
      value = v.get<std::int64_t>();
    } else {
      const double x = v.get<double>();
      if (!(std::floor(x) == x)) {
        out_.error(at, "expected an integer" + range + ", got " + describe(v));
        return std::nullopt;
      }
      in_long_range = std::abs(x) < 9.2e18;
      value = in_long_range ? static_cast<long long>(x) : 0;
    }
    if (ranged && (!in_long_range || value < lo || value > hi)) {
      out_.error(at, "expected an integer" + range + ", got " + describe(v));
      return std::nullopt;
    }
    if (!in_long_range) {
      out_.error(at, "expected an integer of at most 19 digits, got " + describe(v));
      return std::nullopt;
    }
    return value;
  }

  std::optional<Vec3> vec3(const Json& v, const At& at, Bound bound = Bound::any) {
    if (!v.is_array() || v.size() != 3) {
      out_.error(at, "expected an array of 3 numbers, got " + describe(v));
      return std::nullopt;
    }
    Vec3 result{0, 0, 0};
    bool ok = true;
    for (int i = 0; i < 3; ++i) {
      const auto index = static_cast<std::size_t>(i);
      if (auto x = number(v[index], at.element(index), bound))
        result[i] = *x;
      else
        ok = false;
    }
    return ok ? std::optional<Vec3>(result) : std::nullopt;
  }

  std::optional<Color> color(const Json& v, const At& at) {
    return vec3(v, at, Bound::non_negative);
  }

  // A non-zero vector, normalised when `normalise`.
  std::optional<Vec3> direction(const Json& v, const At& at, bool normalise = true) {
    auto value = vec3(v, at);
    if (!value) return std::nullopt;
    auto u = unit(*value);
    if (!u) {
      out_.error(at, "expected a non-zero vector, got " + format_vec(*value));
      return std::nullopt;
    }
    return normalise ? *u : *value;
  }

  // A string from a fixed set; unknown values get a hint or the list.
  std::optional<std::string> choice(const Json& v, const At& at, std::string_view what,
                                    const Keys& values) {
    if (!v.is_string()) {
      out_.error(at, "expected " + std::string(what) + " (" + quoted_list(values) + "), got " +
                         describe(v));
      return std::nullopt;
    }
    const std::string s = v.get<std::string>();
    if (std::find(values.begin(), values.end(), s) != values.end()) return s;
    std::string message = "unknown " + std::string(what) + " " + quote(s);
    if (auto best = closest(s, values))
      message += " (did you mean " + quote(*best) + "?)";
    else
      message += " (expected " + quoted_list(values) + ")";
    out_.error(at, message);
    return std::nullopt;
  }

  // ----- the document -----

  bool header(const Json& root, const At& at) {
    bool ok = true;
    if (auto f = field(root, at, "format")) {
      if (!f->value->is_string() || f->value->get<std::string>() != "phong-scene") {
        out_.error(f->at, "expected \"phong-scene\", got " + describe_value(*f->value));
        ok = false;
      }
    } else {
      out_.error(at,
                 "missing required key \"format\" (a phong scene starts with "
                 "\"format\": \"phong-scene\", \"version\": 1)");
      ok = false;
    }
    if (auto f = field(root, at, "version")) {
      const Json& v = *f->value;
      const bool integral = v.is_number_integer() || v.is_number_unsigned() ||
                            (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
      if (!integral) {
        out_.error(f->at, "expected the version number 1, got " + describe(v));
        ok = false;
      } else if (v != 1) {
        out_.error(f->at, "unsupported version " + describe(v) + " (this build reads version 1)");
        ok = false;
      }
    } else {
      out_.error(at, "missing required key \"version\" (this build reads version 1)");
      ok = false;
    }
    return ok;
  }

  void output(const Json& v, const At& at) {
    if (!is_object(v, at)) return;
    check_keys(v, at, {"width", "height", "samples"});
    std::optional<long long> width, height;
    if (auto f = field(v, at, "width")) width = integer(*f->value, f->at, 1, kMaxImageSide);
    if (auto f = field(v, at, "height")) height = integer(*f->value, f->at, 1, kMaxImageSide);
    if (auto f = field(v, at, "samples")) {
      if (auto s = integer(*f->value, f->at, 1, kMaxSamples)) scene_.output.samples = static_cast<int>(*s);
    }
    if (width) scene_.output.width = static_cast<int>(*width);
    if (height) scene_.output.height = static_cast<int>(*height);
    // Said before anything is allocated.
    if (width || height) {
      if (const std::string e = image_size_error(scene_.output.width, scene_.output.height); !e.empty())
        out_.error(at, e);
    }
  }

  void validation(const Json& v, const At& at) {
    if (!is_object(v, at)) return;
    check_keys(v, at, {"tolerance_lsb", "max_class_percent", "reason"});
    const auto tolerance = field(v, at, "tolerance_lsb");
    const auto limit = field(v, at, "max_class_percent");
    if (!tolerance && !limit)
      out_.error(at, "missing required key \"tolerance_lsb\" or \"max_class_percent\" (what the scene changes)");
    const auto reason = required(v, at, "reason");
    if (tolerance) assign(scene_.validation.tolerance_lsb, number(*tolerance->value, tolerance->at, Bound::positive));
    if (limit) {
      if (auto p = number(*limit->value, limit->at, Bound::positive)) {
        if (*p > 100) out_.error(limit->at, "expected a percentage of the image, at most 100");
        else scene_.validation.max_class_percent = *p;
      }
    }
    if (reason) {
      if (auto text = string_value(*reason->value, reason->at)) {
        if (text->empty()) out_.error(reason->at, "expected a non-empty reason for the tolerance");
        scene_.validation.reason = *text;
      }
    }
  }

  void camera(const Json& v, const At& at) {
    if (!is_object(v, at)) return;
    Camera& camera = scene_.camera;
    std::optional<std::string> type = "perspective";
    if (auto f = field(v, at, "type"))
      type = choice(*f->value, f->at, "camera type", {"perspective", "orthographic"});
    const Keys perspective{"type", "position", "look_at", "up", "fov"};
    const Keys orthographic{"type", "position", "look_at", "up", "height"};
    if (!type) {
      check_keys(v, at, {"type", "position", "look_at", "up", "fov", "height"});
    } else if (*type == "perspective") {
      camera.type = CameraType::perspective;
      check_keys(v, at, perspective, {"height"}, [](std::string_view) {
        return "\"height\" applies only to an orthographic camera (a perspective camera takes "
               "\"fov\")";
      });
    } else {
      camera.type = CameraType::orthographic;
      check_keys(v, at, orthographic, {"fov"}, [](std::string_view) {
        return "\"fov\" applies only to a perspective camera (an orthographic camera takes "
               "\"height\")";
      });
    }
    const auto position = field(v, at, "position");
    const auto look_at = field(v, at, "look_at");
    const auto up = field(v, at, "up");
    bool ok = true;
    if (position) ok &= read(camera.position, vec3(*position->value, position->at));
    if (look_at) ok &= read(camera.look_at, vec3(*look_at->value, look_at->at));
    if (up) ok &= read(camera.up, direction(*up->value, up->at, false));
    if (type && *type == "perspective") {
      if (auto f = field(v, at, "fov")) {
        if (auto fov = number(*f->value, f->at)) {
          if (*fov > 0 && *fov < 180)
            camera.fov = *fov;
          else
            out_.error(f->at, "expected a number in (0, 180), got " + describe(*f->value));
        }
      }
    }
    if (type && *type == "orthographic") {
      if (auto f = field(v, at, "height"))
        assign(camera.height, number(*f->value, f->at, Bound::positive));
    }
    if (!ok) return;
    const Vec3 view = camera.look_at - camera.position;
    if (view == Vec3{0, 0, 0}) {
      const At& where = look_at ? look_at->at : position ? position->at : at;
      out_.error(where, "look_at equals position " + format_vec(camera.position) +
                            ", so the view direction is undefined");
      return;
    }
    const auto d = unit(view);
    const auto u = unit(camera.up);
    if (!d) {
      out_.error(look_at ? look_at->at : at, "the view direction (look_at - position) overflows");
      return;
    }
    if (u && glm::length(glm::cross(*d, *u)) < 1e-9) {
      if (up) {
        out_.error(up->at, "up " + format_vec(camera.up) +
                               " is parallel to the view direction (look_at - position)");
      } else {
        out_.error(at,
                   "the default up [0, 1, 0] is parallel to the view direction "
                   "(look_at - position); give \"up\"");
      }
    }
  }

  template <class T>
  static bool read(T& target, const std::optional<T>& value) {
    if (value) target = *value;
    return value.has_value();
  }

  void material_fields(const Json& v, const At& at, Material& m) {
    if (!is_object(v, at, "a material object")) return;
    check_keys(v, at, {"color", "ka", "kd", "ks", "n"});
    if (auto f = field(v, at, "color")) assign(m.color, color(*f->value, f->at));
    if (auto f = field(v, at, "ka")) assign(m.ka, number(*f->value, f->at, Bound::non_negative));
    if (auto f = field(v, at, "kd")) assign(m.kd, number(*f->value, f->at, Bound::non_negative));
    if (auto f = field(v, at, "ks")) assign(m.ks, number(*f->value, f->at, Bound::non_negative));
    if (auto f = field(v, at, "n")) assign(m.n, number(*f->value, f->at, Bound::non_negative));
  }

  void materials(const Json& v, const At& at) {
    if (!is_object(v, at, "an object (material name → material)")) return;
    std::size_t position = 0;
    for (auto it = v.begin(); it != v.end(); ++it, ++position) {
      Material m;
      m.name = it.key();
      material_fields(it.value(), at.member(it.key(), position), m);
      material_names_.emplace_back(it.key());
      material_index_[it.key()] = static_cast<int>(scene_.materials.size());
      scene_.materials.push_back(std::move(m));
    }
  }

  std::optional<int> material_reference(const Json& v, const At& at) {
    if (v.is_string()) {
      const std::string name = v.get<std::string>();
      if (auto it = material_index_.find(name); it != material_index_.end()) return it->second;
      Keys names(material_names_.begin(), material_names_.end());
      std::string message = "unknown material " + quote(name);
      if (auto best = closest(name, names)) {
        message += " (did you mean " + quote(*best) + "?)";
      } else if (names.empty()) {
        message += " (\"materials\" defines none)";
      } else if (names.size() <= 8) {
        message += " (\"materials\" defines " + quoted_list(names, " and ") + ")";
      } else {
        message += " (not among the " + std::to_string(names.size()) + " in \"materials\")";
      }
      out_.error(at, message);
      return std::nullopt;
    }
    if (v.is_object()) {
      Material m;
      material_fields(v, at, m);
      scene_.materials.push_back(std::move(m));
      return static_cast<int>(scene_.materials.size() - 1);
    }
    out_.error(at, "expected a material name or a material object, got " + describe(v));
    return std::nullopt;
  }

  void lights(const Json& v, const At& at) {
    if (!is_array(v, at, "an array of lights")) return;
    for (std::size_t i = 0; i < v.size() && !out_.saturated(); ++i) light(v[i], at.element(i));
  }

  void light(const Json& v, const At& at) {
    if (!is_object(v, at, "a light object")) return;
    auto type_field = required(v, at, "type");
    if (!type_field) return;
    const auto type =
        choice(*type_field->value, type_field->at, "light type", {"point", "directional"});
    if (!type) return;
    Light light;
    if (*type == "point") {
      light.type = LightType::point;
      check_keys(v, at, {"type", "name", "position", "intensity", "attenuation", "shadows"}, {"direction"},
                 [](std::string_view) {
                   return "\"direction\" applies only to a directional light (a point light "
                          "takes \"position\")";
                 });
      if (auto f = required(v, at, "position")) assign(light.position, vec3(*f->value, f->at));
      if (auto f = field(v, at, "attenuation")) light.attenuation = attenuation(*f->value, f->at);
    } else {
      light.type = LightType::directional;
      check_keys(v, at, {"type", "name", "direction", "intensity", "shadows"}, {"position", "attenuation"},
                 [](std::string_view key) -> std::string {
                   if (key == "position")
                     return "\"position\" applies only to a point light (a directional light "
                            "takes \"direction\")";
                   return "a directional light is never attenuated (\"attenuation\" applies only "
                          "to point lights)";
                 });
      if (auto f = required(v, at, "direction"))
        assign(light.direction, direction(*f->value, f->at));
    }
    if (auto f = field(v, at, "intensity")) assign(light.intensity, color(*f->value, f->at));
    if (auto f = field(v, at, "shadows")) assign(light.shadows, boolean(*f->value, f->at));
    if (auto f = field(v, at, "name")) assign(light.name, string_value(*f->value, f->at));
    scene_.lights.push_back(light);
  }

  Attenuation attenuation(const Json& v, const At& at) {
    Attenuation a;
    if (!is_object(v, at, "an attenuation object")) return a;
    static const Keys models{"none", "inverse_square", "windowed", "pov_fade"};
    static const std::map<std::string, Keys, std::less<>> parameters{
        {"none", {}},
        {"inverse_square", {"min_distance"}},
        {"windowed", {"radius", "exponent"}},
        {"pov_fade", {"distance", "power"}}};
    std::optional<std::string> model = "none";
    if (auto f = field(v, at, "model"))
      model = choice(*f->value, f->at, "attenuation model", models);
    if (!model) {
      check_keys(v, at, {"model", "min_distance", "radius", "exponent", "distance", "power"});
      return a;
    }
    const Keys& own = parameters.at(*model);
    Keys allowed{"model"};
    allowed.insert(allowed.end(), own.begin(), own.end());
    const std::string takes =
        own.empty() ? "which takes no parameters" : "which takes " + quoted_list(own, " and ");
    check_keys(v, at, allowed, {"min_distance", "radius", "exponent", "distance", "power"},
               [&](std::string_view key) {
                 return "key " + quote(key) + " does not belong to attenuation model " +
                        quote(*model) + " (" + takes + ")";
               });
    if (*model == "none") {
      a.model = AttenuationModel::none;
    } else if (*model == "inverse_square") {
      a.model = AttenuationModel::inverse_square;
      if (auto f = field(v, at, "min_distance"))
        assign(a.min_distance, number(*f->value, f->at, Bound::positive));
    } else if (*model == "windowed") {
      a.model = AttenuationModel::windowed;
      if (auto f = required(v, at, "radius"))
        assign(a.radius, number(*f->value, f->at, Bound::positive));
      if (auto f = field(v, at, "exponent"))
        assign(a.exponent, number(*f->value, f->at, Bound::positive));
    } else {
      a.model = AttenuationModel::pov_fade;
      if (auto f = required(v, at, "distance"))
        assign(a.distance, number(*f->value, f->at, Bound::positive));
      if (auto f = field(v, at, "power"))
        assign(a.power, number(*f->value, f->at, Bound::non_negative));
    }
    return a;
  }

  // ----- objects -----

  void objects(const Json& v, const At& at) {
    if (!is_array(v, at, "an array of objects")) return;
    for (std::size_t i = 0; i < v.size() && !out_.saturated(); ++i) object(v[i], at.element(i), i);
  }

  void object(const Json& v, const At& at, std::size_t index) {
    if (!is_object(v, at, "an object (a sphere, plane, box, triangle or mesh)")) return;
    static const Keys kinds{"sphere", "plane", "box", "triangle", "mesh"};
    static const std::map<std::string, Keys, std::less<>> own_keys{
        {"sphere", {"center", "radius"}},
        {"plane", {"point", "normal"}},
        {"box", {"min", "max"}},
        {"triangle", {"vertices"}},
        {"mesh", {"file", "positions", "indices", "normals"}}};
    static const Keys every_own_key{"center",   "radius", "point",     "normal",  "min",    "max",
                                    "vertices", "file",   "positions", "indices", "normals"};
    auto type_field = required(v, at, "type");
    if (!type_field) return;
    const auto kind = choice(*type_field->value, type_field->at, "object type", kinds);
    if (!kind) return;

    const Keys& own = own_keys.at(*kind);
    Keys allowed{"type", "name", "material", "transform"};
    allowed.insert(allowed.end(), own.begin(), own.end());
    check_keys(v, at, allowed, every_own_key, [&](std::string_view key) {
      return quote(key) + " does not apply to a " + *kind + " (a " + *kind + " takes " +
             quoted_list(own, " and ") + ")";
    });

    ObjectCommon common;
    common.object = static_cast<int>(index);
    ObjectRef ref;
    if (auto f = field(v, at, "name")) assign(ref.name, string_value(*f->value, f->at));
    if (auto f = required(v, at, "material"))
      assign(common.material, material_reference(*f->value, f->at));
    if (auto f = field(v, at, "transform")) assign(common.transform, transform(*f->value, f->at));

    if (*kind == "sphere") {
      Sphere s;
      static_cast<ObjectCommon&>(s) = common;
      if (auto f = field(v, at, "center")) assign(s.center, vec3(*f->value, f->at));
      if (auto f = required(v, at, "radius"))
        assign(s.radius, number(*f->value, f->at, Bound::positive));
      ref.kind = ObjectKind::sphere;
      ref.index = static_cast<int>(scene_.spheres.size());
      scene_.spheres.push_back(s);
    } else if (*kind == "plane") {
      Plane p;
      static_cast<ObjectCommon&>(p) = common;
      if (auto f = field(v, at, "point")) assign(p.point, vec3(*f->value, f->at));
      if (auto f = required(v, at, "normal")) assign(p.normal, direction(*f->value, f->at));
      ref.kind = ObjectKind::plane;
      ref.index = static_cast<int>(scene_.planes.size());
      scene_.planes.push_back(p);
    } else if (*kind == "box") {
      Box b;
      static_cast<ObjectCommon&>(b) = common;
      auto min = required(v, at, "min");
      auto max = required(v, at, "max");
      const bool ok_min = min && read(b.min, vec3(*min->value, min->at));
      const bool ok_max = max && read(b.max, vec3(*max->value, max->at));
      if (ok_min && ok_max) {
        for (int axis = 0; axis < 3; ++axis) {
          if (!(b.min[axis] < b.max[axis])) {
            static constexpr const char* names[] = {"x", "y", "z"};
            out_.error(max->at, "expected max > min on every axis, but on " +
                                    std::string(names[axis]) + " max is " +
                                    format_number(b.max[axis]) + " and min is " +
                                    format_number(b.min[axis]));
            break;
          }
        }
      }
      ref.kind = ObjectKind::box;
      ref.index = static_cast<int>(scene_.boxes.size());
      scene_.boxes.push_back(b);
    } else if (*kind == "triangle") {
      Triangle t;
      static_cast<ObjectCommon&>(t) = common;
      if (auto f = required(v, at, "vertices")) triangle_vertices(*f->value, f->at, ref.name, t);
      ref.kind = ObjectKind::triangle;
      ref.index = static_cast<int>(scene_.triangles.size());
      scene_.triangles.push_back(t);
    } else {
      Mesh m;
      static_cast<ObjectCommon&>(m) = common;
      mesh(v, at, m);
      ref.kind = ObjectKind::mesh;
      ref.index = static_cast<int>(scene_.meshes.size());
      scene_.meshes.push_back(std::move(m));
    }
    scene_.objects.push_back(ref);
  }

  void triangle_vertices(const Json& v, const At& at, const std::string& name, Triangle& t) {
    if (!v.is_array() || v.size() != 3) {
      out_.error(
          at, "expected an array of 3 vertices (each an array of 3 numbers), got " + describe(v));
      return;
    }
    bool ok = true;
    for (std::size_t i = 0; i < 3; ++i) ok &= read(t.vertices[i], vec3(v[i], at.element(i)));
    if (!ok) return;
    const Vec3 normal = glm::cross(t.vertices[1] - t.vertices[0], t.vertices[2] - t.vertices[0]);
    const std::string which = name.empty() ? "the triangle" : "triangle " + quote(name);
    if (normal == Vec3{0, 0, 0}) {
      out_.error(at, which + " has zero area (its vertices are collinear)");
    } else if (!std::isfinite(glm::length(normal))) {
      out_.error(at, which + " is too large: its normal overflows a double");
    }
  }

  void mesh(const Json& v, const At& at, Mesh& m) {
    const auto file = field(v, at, "file");
    const auto positions = field(v, at, "positions");
    const auto indices = field(v, at, "indices");
    const auto normals = field(v, at, "normals");
    if (file && (positions || indices || normals)) {
      out_.error(at,
                 "a mesh takes either \"file\" or inline \"positions\" and \"indices\" "
                 "(and \"normals\"), not both");
      return;
    }
    if (!file && !positions && !indices) {
      out_.error(at, "a mesh needs either \"file\" or \"positions\" and \"indices\"");
      return;
    }
    if (file) {
      mesh_file(*file->value, file->at, m);
      return;
    }
    if (!positions) out_.error(at, "missing required key \"positions\"");
    if (!indices) out_.error(at, "missing required key \"indices\"");
    if (!positions || !indices) return;

    const Json& p = *positions->value;
    bool ok = is_array(p, positions->at, "an array of positions (each an array of 3 numbers)");
    if (ok) {
      m.positions.resize(p.size());
      for (std::size_t i = 0; i < p.size() && !out_.saturated(); ++i)
        ok &= read(m.positions[i], vec3(p[i], positions->at.element(i)));
    }
    const Json& t = *indices->value;
    if (is_array(t, indices->at, "an array of triangles (each an array of 3 indices)")) {
      if (t.empty())
        out_.error(indices->at, "a mesh needs at least one triangle, got an empty array");
      m.indices.resize(t.size());
      const long long count = static_cast<long long>(m.positions.size());
      for (std::size_t i = 0; i < t.size() && !out_.saturated(); ++i) {
        const At tri = indices->at.element(i);
        if (!t[i].is_array() || t[i].size() != 3) {
          out_.error(tri, "expected an array of 3 indices, got " + describe(t[i]));
          continue;
        }
        for (std::size_t c = 0; c < 3; ++c) {
          const At corner = tri.element(c);
          if (auto k = integer(t[i][c], corner)) {
            if (ok && (*k < 0 || *k >= count)) {
              out_.error(corner, "index " + std::to_string(*k) + " out of range (mesh has " +
                                     std::to_string(count) +
                                     (count == 1 ? " position)" : " positions)"));
            } else {
              m.indices[i][static_cast<int>(c)] = static_cast<int>(*k);
            }
          }
        }
      }
    }
    if (normals) {
      const Json& n = *normals->value;
      if (!is_array(n, normals->at, "an array of normals (each an array of 3 numbers)")) return;
      if (ok && n.size() != m.positions.size()) {
        out_.error(normals->at, "expected " + std::to_string(m.positions.size()) +
                                    " normals (one per position), got " + std::to_string(n.size()));
        return;
      }
      m.normals.resize(n.size());
      for (std::size_t i = 0; i < n.size() && !out_.saturated(); ++i)
        read(m.normals[i], direction(n[i], normals->at.element(i)));
    }
  }

  void mesh_file(const Json& v, const At& at, Mesh& m) {
    auto name = string_value(v, at);
    if (!name) return;
    if (name->empty()) {
      out_.error(at, "expected a file name, got an empty string");
      return;
    }
    // Resolved lexically ("a/../b" is "b"), and opened as shown in messages.
    const std::filesystem::path resolved = scene_.source.parent_path() / *name;
    std::error_code status;
    std::filesystem::path absolute = std::filesystem::absolute(resolved, status);
    if (status) absolute = resolved;
    absolute = absolute.lexically_normal();
    const std::string key = absolute.string();

    auto cached = meshes_.find(key);
    if (cached == meshes_.end()) {
      std::string text, reason;
      ObjLoadResult loaded;
      if (read_text_file(absolute, text, reason)) {
        loaded = load_obj_text(text, absolute);
      } else {
        loaded.errors.push_back({"", "cannot read mesh file " + quote(*name) + " (resolved to " +
                                         key + "): " + reason});
      }
      cached = meshes_.emplace(key, std::move(loaded)).first;
    }
    const ObjLoadResult& loaded = cached->second;
    for (const Diagnostic& d : loaded.errors) {
      out_.error(at, d.location.empty()
                         ? d.message
                         : "in mesh file " + quote(*name) + ": " + d.location + ": " + d.message);
    }
    if (!loaded.ok()) return;
    m.file = absolute;  // its arrays arrive in attach_mesh_files()
    ++mesh_uses_[key];
  }

  // Gives each mesh read from a file its geometry once the whole scene is read: the last
  // mesh using a file takes the loaded arrays, earlier ones (the same file twice) copy them.
  // A 1.3 M-triangle mesh is 70 MB, and copying it cost 0.12–0.16 s.
  void attach_mesh_files() {
    for (Mesh& m : scene_.meshes) {
      if (m.file.empty()) continue;
      const std::string key = m.file.string();  // only mesh_file() sets it, counting the use
      Mesh& loaded = meshes_.at(key).mesh;
      if (--mesh_uses_.at(key) == 0) {
        m.positions = std::move(loaded.positions);
        m.normals = std::move(loaded.normals);
        m.indices = std::move(loaded.indices);
      } else {
        m.positions = loaded.positions;
        m.normals = loaded.normals;
        m.indices = loaded.indices;
      }
    }
  }

  // ----- transforms -----

  // M = step_k · … · step_1: the first step is applied to the object first.
  std::optional<Mat4> transform(const Json& v, const At& at) {
    if (!is_array(v, at, "an array of transform steps")) return std::nullopt;
    Mat4 m{1.0};
    bool ok = true;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (auto step = transform_step(v[i], at.element(i)))
        m = *step * m;
      else
        ok = false;
    }
    if (!ok) return std::nullopt;
    // Steps that are each fine can overflow or underflow together ({"scale": 1e200} twice):
    // the renderer and the exporter need a finite composite whose axes stay non-zero.
    for (int col = 0; col < 4; ++col)
      for (int row = 0; row < 4; ++row)
        if (!std::isfinite(m[col][row])) {
          out_.error(at, "the composite transform overflows (an entry exceeds the largest double)");
          return std::nullopt;
        }
    for (int col = 0; col < 3; ++col)
      if (m[col][0] == 0 && m[col][1] == 0 && m[col][2] == 0) {
        out_.error(at, std::string("the composite transform maps the ") + "xyz"[col] +
                           " axis to a point (its scale factors underflow to 0)");
        return std::nullopt;
      }
    return m;
  }

  std::optional<Mat4> transform_step(const Json& v, const At& at) {
    static const Keys steps{"translate", "rotate", "scale", "matrix"};
    if (!is_object(v, at,
                   "a transform step (an object with one key: \"translate\", \"rotate\", "
                   "\"scale\" or \"matrix\")"))
      return std::nullopt;
    if (v.size() != 1) {
      Keys present;
      for (auto it = v.begin(); it != v.end(); ++it) present.emplace_back(it.key());
      out_.error(at,
                 "a transform step has exactly one key (\"translate\", \"rotate\", \"scale\" "
                 "or \"matrix\"), got " +
                     (present.empty()
                          ? std::string("none")
                          : std::to_string(present.size()) + ": " + quoted_list(present, ", ")));
      return std::nullopt;
    }
    const std::string& key = v.begin().key();
    const Json& value = v.begin().value();
    const At child = at.member(key, 0);
    if (key == "translate") {
      auto t = vec3(value, child);
      if (!t) return std::nullopt;
      Mat4 m{1.0};
      m[3] = glm::dvec4(*t, 1.0);
      return m;
    }
    if (key == "rotate") return rotate_step(value, child);
    if (key == "scale") return scale_step(value, child);
    if (key == "matrix") return matrix_step(value, child);
    out_.error_at_member(at, 0, "unknown key " + quote(key) + did_you_mean(key, steps));
    return std::nullopt;
  }

  std::optional<Mat4> rotate_step(const Json& v, const At& at) {
    if (!is_object(v, at, "an object with \"axis\" and \"degrees\"")) return std::nullopt;
    check_keys(v, at, {"axis", "degrees"});
    std::optional<Vec3> axis;
    std::optional<double> degrees;
    if (auto f = required(v, at, "axis")) axis = direction(*f->value, f->at);
    if (auto f = required(v, at, "degrees")) degrees = number(*f->value, f->at);
    if (!axis || !degrees) return std::nullopt;
    return rotation(*axis, *degrees);
  }

  // Right-handed rotation by `degrees` about the unit `k` (counter-clockwise seen from the tip
  // of k), by Rodrigues' formula R = c·I + s·[k]× + (1 − c)·k·kᵀ. Multiples of 90° are exact.
  static Mat4 rotation(const Vec3& k, double degrees) {
    const double turn = std::fmod(degrees, 360.0);  // in (-360, 360)
    double c = 0, s = 0;
    if (turn == 0) {
      c = 1;
      s = 0;
    } else if (turn == 90 || turn == -270) {
      c = 0;
      s = 1;
    } else if (turn == 180 || turn == -180) {
      c = -1;
      s = 0;
    } else if (turn == 270 || turn == -90) {
      c = 0;
      s = -1;
    } else {
      c = std::cos(glm::radians(turn));
      s = std::sin(glm::radians(turn));
    }
    const double r[3][3] = {
        {c + (1 - c) * k.x * k.x, (1 - c) * k.x * k.y - s * k.z, (1 - c) * k.x * k.z + s * k.y},
        {(1 - c) * k.y * k.x + s * k.z, c + (1 - c) * k.y * k.y, (1 - c) * k.y * k.z - s * k.x},
        {(1 - c) * k.z * k.x - s * k.y, (1 - c) * k.z * k.y + s * k.x, c + (1 - c) * k.z * k.z}};
    Mat4 m{1.0};
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) m[col][row] = r[row][col];  // glm is column-major
    return m;
  }

  std::optional<Mat4> scale_step(const Json& v, const At& at) {
    Vec3 factors{1, 1, 1};
    bool ok = true;
    const auto nonzero = [&](const Json& x, const At& where) -> std::optional<double> {
      if (!x.is_number()) {
        out_.error(where, "expected a non-zero number, got " + describe(x));
        return std::nullopt;
      }
      auto value = number(x, where);
      if (value && *value == 0) {
        out_.error(where, "expected a non-zero scale factor, got " + describe(x));
        return std::nullopt;
      }
      return value;
    };
    if (v.is_number()) {
      auto s = nonzero(v, at);
      if (!s) return std::nullopt;
      factors = Vec3{*s, *s, *s};
    } else if (v.is_array() && v.size() == 3) {
      for (int i = 0; i < 3; ++i) {
        const auto index = static_cast<std::size_t>(i);
        if (auto s = nonzero(v[index], at.element(index)))
          factors[i] = *s;
        else
          ok = false;
      }
    } else {
      out_.error(at, "expected a number or an array of 3 numbers, got " + describe(v));
      return std::nullopt;
    }
    if (!ok) return std::nullopt;
    Mat4 m{1.0};
    for (int i = 0; i < 3; ++i) m[i][i] = factors[i];
    return m;
  }

  std::optional<Mat4> matrix_step(const Json& v, const At& at) {
    if (!v.is_array() || v.size() != 4) {
      out_.error(at, "expected an array of 4 rows of 4 numbers, got " + describe(v));
      return std::nullopt;
    }
    double a[4][4] = {};
    bool ok = true;
    for (std::size_t row = 0; row < 4; ++row) {
      const At row_at = at.element(row);
      const Json& r = v[row];
      if (!r.is_array() || r.size() != 4) {
        out_.error(row_at, "expected a row of 4 numbers, got " + describe(r));
        ok = false;
        continue;
      }
      for (std::size_t col = 0; col < 4; ++col) {
        if (auto x = number(r[col], row_at.element(col)))
          a[row][col] = *x;
        else
          ok = false;
      }
    }
    if (!ok) return std::nullopt;
    if (a[3][0] != 0 || a[3][1] != 0 || a[3][2] != 0 || a[3][3] != 1) {
      out_.error(at.element(3), "the last row must be [0, 0, 0, 1] (an affine transform), got [" +
                                    format_number(a[3][0]) + ", " + format_number(a[3][1]) + ", " +
                                    format_number(a[3][2]) + ", " + format_number(a[3][3]) + "]");
      return std::nullopt;
    }
    // Singular when |det| is below 1e-12 of Hadamard's bound (the product of the row lengths),
    // a scale-free measure of how close the rows are to dependent.
    const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                       a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    double bound = 1;
    for (int row = 0; row < 3; ++row)
      bound *= std::sqrt(a[row][0] * a[row][0] + a[row][1] * a[row][1] + a[row][2] * a[row][2]);
    if (!(std::abs(det) > 1e-12 * bound)) {
      out_.error(at, "the matrix is singular (its upper-left 3×3 block has determinant " +
                         format_number(det) + "), so it has no inverse");
      return std::nullopt;
    }
    Mat4 m{1.0};
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col)
        m[col][row] = a[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)];
    return m;
  }

  Reporter& out_;
  Scene& scene_;
  std::vector<std::string> material_names_;
  std::unordered_map<std::string, int> material_index_;
  std::unordered_map<std::string, ObjLoadResult> meshes_;  // by absolute path
  std::unordered_map<std::string, int> mesh_uses_;          // meshes still to take each one
};

}  // namespace

LoadResult load_scene_text(std::string_view text, const std::filesystem::path& path) {
  LoadResult result;
  result.scene.source = path;
  Reporter reporter(path.string());

  Json root;
  DomBuilder builder(root, reporter);
  const bool parsed = Json::sax_parse(text, &builder, nlohmann::detail::input_format_t::json,
                                      /*strict=*/true, /*ignore_comments=*/false);
  if (!parsed) {
    result.errors.push_back(syntax_diagnostic(text, path.string(), builder));
    return result;
  }
  Loader(reporter, result.scene).load(root);
  result.errors = reporter.finish();
  return result;
}

std::string image_size_error(long long width, long long height) {
  if (width * height <= kMaxImagePixels) return {};
  // The colour layer alone is 3 floats per pixel.
  const long long mib = (width * height * 3 * static_cast<long long>(sizeof(float)) + (1 << 20) - 1) >> 20;
  return "image of " + std::to_string(width) + "×" + std::to_string(height) + " pixels is too large (limit " +
         std::to_string(kMaxImagePixels) + " pixels; its colour layer alone would need " + std::to_string(mib) +
         " MiB)";
}

LoadResult load_scene_file(const std::filesystem::path& path) {
  return load_text_file<LoadResult>(path, load_scene_text, [&](LoadResult& r) { r.scene.source = path; });
}

}  // namespace phong
