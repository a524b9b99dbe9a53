// The command line's JSON writer (app/json_text.h).
#include "app/json_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace phong::json_text {

namespace {

void write_string(std::string& out, const std::string& s) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

bool is_scalar(const Json& j) {
  return !std::holds_alternative<Json::Array>(j.v) && !std::holds_alternative<Json::Object>(j.v);
}

void write(std::string& out, const Json& j, int indent, bool compact) {
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' '), end_pad(static_cast<std::size_t>(indent), ' ');
  if (std::holds_alternative<std::nullptr_t>(j.v)) {
    out += "null";
  } else if (const bool* b = std::get_if<bool>(&j.v)) {
    out += *b ? "true" : "false";
  } else if (const long long* i = std::get_if<long long>(&j.v)) {
    out += std::to_string(*i);
  } else if (const double* d = std::get_if<double>(&j.v)) {
    if (!std::isfinite(*d)) {
      out += "null";
    } else {
      char buf[64];
      const auto r = std::to_chars(buf, buf + sizeof buf, *d);  // shortest round-trip form
      out.append(buf, r.ptr);
    }
  } else if (const std::string* s = std::get_if<std::string>(&j.v)) {
    write_string(out, *s);
  } else if (const Json::Array* a = std::get_if<Json::Array>(&j.v)) {
    bool flat = true;
    for (const Json& e : *a) flat = flat && is_scalar(e);
    flat = flat || compact;
    out += '[';
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k > 0) out += flat ? ", " : ",";
      if (!flat) out += "\n" + pad;
      write(out, (*a)[k], indent + 2, compact);
    }
    if (!flat && !a->empty()) out += "\n" + end_pad;
    out += ']';
  } else if (const Json::Object* o = std::get_if<Json::Object>(&j.v)) {
    out += '{';
    for (std::size_t k = 0; k < o->size(); ++k) {
      if (compact) {
        if (k > 0) out += ", ";
      } else {
        out += k > 0 ? ",\n" : "\n";
        out += pad;
      }
      write_string(out, (*o)[k].first);
      out += ": ";
      write(out, (*o)[k].second, indent + 2, compact);
    }
    if (!o->empty() && !compact) out += "\n" + end_pad;
    out += '}';
  }
}

}  // namespace

std::string to_text(const Json& j, bool compact) {
  std::string out;
  write(out, j, 0, compact);
  return out;
}

}  // namespace phong::json_text
