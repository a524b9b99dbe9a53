// The generic JSON reader (json_reader.h): parsing with places, the error list, typed access.
#include "scene/json_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "scene/text.h"
#include "scene/vector_math.h"

namespace phong::json {
namespace {

// ---------------------------------------------------------------------------------------------
// Places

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
    const auto& members = static_cast<const Json::object_t::Container&>(top.json->get_ref<const Json::object_t&>());
    const std::size_t position = position_of(top, members, name);
    if (position < members.size()) {
      // Placed just before the member that follows the duplicate in the document.
      std::string pointer;
      std::vector<std::uint64_t> order;
      for (std::size_t i = 1; i < frames_.size(); ++i) {
        pointer += "/" + frames_[i].token;
        order.push_back(2 * frames_[i].rank + 1);
      }
      order.push_back(2 * static_cast<std::uint64_t>(members.size()));
      reporter_.add(reporter_.file() + "#" + pointer, std::move(order),
                    "duplicate key " + quote(name));
    }
    top.current_key = name;
    top.current_rank = position;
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
    // Objects with more than kLinearKeys members: key → member position (fewer are searched).
    std::unordered_map<std::string, std::size_t> positions;
    std::string current_key;
    std::uint64_t current_rank = 0;  // objects: position of current_key; arrays: next index
  };

  // An object's members are searched in place up to this many (a scene's objects have a few
  // keys each, and a hash map of them cost more than its search); beyond, through `positions`.
  static constexpr std::size_t kLinearKeys = 16;

  // The position of key `name` among the members of the object being read (a member is placed
  // before the next key arrives), or members.size() for a key not seen yet.
  static std::size_t position_of(Frame& top, const Json::object_t::Container& members, const std::string& name) {
    if (members.size() <= kLinearKeys) {
      for (std::size_t i = 0; i < members.size(); ++i)
        if (members[i].first == name) return i;
      return members.size();
    }
    if (top.positions.empty())
      for (std::size_t i = 0; i < members.size(); ++i) top.positions.emplace(members[i].first, i);
    return top.positions.try_emplace(name, members.size()).first->second;
  }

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

}  // namespace

// ---------------------------------------------------------------------------------------------
// Text for messages

std::string quote(std::string_view s) {
  return Json(std::string(s)).dump();
}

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
    case Json::value_t::string: {
      // The string itself, cut short if long; a number or a boolean in quotes says how to write
      // it ("radius": "1" is a string, and so an error, where 1 is meant).
      const auto& text = v.get_ref<const std::string&>();
      constexpr std::size_t kShown = 40;  // bytes, cut back to a UTF-8 character's start
      std::size_t cut = text.size();
      if (cut > kShown)
        for (cut = kShown; cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80;) --cut;
      std::string shown = quote(std::string_view(text).substr(0, cut));
      if (cut < text.size()) shown.insert(shown.size() - 1, "…");
      if (text == "true" || text == "false") return "the string " + shown + " (write " + text + " without quotes)";
      const Json parsed = Json::parse(text, nullptr, false);
      if (!parsed.is_discarded() && parsed.is_number())
        return "the string " + shown + " (a number in quotes: write " + text + " without them)";
      return "the string " + shown;
    }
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

std::string describe_value(const Json& v) {
  return v.is_string() ? v.dump() : describe(v);
}

std::string quoted_list(const Keys& words, std::string_view last_join) {
  std::vector<std::string> quoted;
  for (std::string_view word : words) quoted.push_back(quote(word));
  return plain_list(Keys(quoted.begin(), quoted.end()), last_join);
}

std::string did_you_mean(std::string_view word, const Keys& candidates) {
  if (auto best = closest(word, candidates)) return " (did you mean " + quote(*best) + "?)";
  return "";
}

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
// The error list

void Reporter::error(const At& at, std::string message) {
  PathParts parts = parts_of(at);
  add(file() + "#" + parts.pointer, std::move(parts.order), std::move(message));
}

void Reporter::error_at_member(const At& object, std::size_t position, std::string message) {
  PathParts parts = parts_of(object);
  parts.order.push_back(2 * static_cast<std::uint64_t>(position) + 1);
  add(file() + "#" + parts.pointer, std::move(parts.order), std::move(message));
}

// ---------------------------------------------------------------------------------------------
// Parsing

std::optional<Diagnostic> parse(std::string_view text, const std::string& file, Json& root,
                                Reporter& reporter) {
  DomBuilder builder(root, reporter);
  const bool parsed = Json::sax_parse(text, &builder, nlohmann::detail::input_format_t::json,
                                      /*strict=*/true, /*ignore_comments=*/false);
  if (parsed) return std::nullopt;
  return syntax_diagnostic(text, file, builder);
}

// ---------------------------------------------------------------------------------------------
// Typed access

std::optional<Field> field(const Json& object, const At& at, std::string_view key) {
  std::size_t position = 0;
  for (auto it = object.begin(); it != object.end(); ++it, ++position) {
    if (it.key() == key) return Field{&it.value(), at.member(it.key(), position)};
  }
  return std::nullopt;
}

bool Reader::is_object(const Json& v, const At& at, std::string_view what) {
  if (v.is_object()) return true;
  out_.error(at, "expected " + std::string(what) + ", got " + describe(v));
  return false;
}

bool Reader::is_array(const Json& v, const At& at, std::string_view what) {
  if (v.is_array()) return true;
  out_.error(at, "expected " + std::string(what) + ", got " + describe(v));
  return false;
}

void Reader::check_keys(const Json& object, const At& at, const Keys& allowed, const Keys& others,
                        const std::function<std::string(std::string_view)>& foreign) {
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

std::optional<Field> Reader::required(const Json& object, const At& at, std::string_view key) {
  auto f = field(object, at, key);
  if (f) return f;
  const Keys wanted{key};
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (closest(it.key(), wanted)) return std::nullopt;
  }
  out_.error(at, "missing required key " + quote(key));
  return std::nullopt;
}

std::optional<std::string> Reader::string_value(const Json& v, const At& at) {
  if (v.is_string()) return v.get<std::string>();
  out_.error(at, "expected a string, got " + describe(v));
  return std::nullopt;
}

std::optional<bool> Reader::boolean(const Json& v, const At& at) {
  if (v.is_boolean()) return v.get<bool>();
  out_.error(at, "expected true or false, got " + describe(v));
  return std::nullopt;
}

std::optional<double> Reader::number(const Json& v, const At& at, Bound bound) {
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

std::optional<long long> Reader::integer(const Json& v, const At& at, long long lo, long long hi) {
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

std::optional<Vec3> Reader::vec3(const Json& v, const At& at, Bound bound) {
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


std::optional<Vec3> Reader::direction(const Json& v, const At& at, bool normalise) {
  auto value = vec3(v, at);
  if (!value) return std::nullopt;
  auto u = unit(*value);
  if (!u) {
    out_.error(at, "expected a non-zero vector, got " + format_vec(*value));
    return std::nullopt;
  }
  return normalise ? *u : *value;
}

std::optional<std::string> Reader::choice(const Json& v, const At& at, std::string_view what,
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

}  // namespace phong::json
