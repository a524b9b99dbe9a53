// Command-line misuse: messages, usage lines and exit status 1 (app/cli.h).
#include "app/cli.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include "scene/loader.h"
#include "scene/text.h"

namespace phong {

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

bool repeatable(const CLI::Option& o) { return o.get_items_expected_max() >= CLI::detail::expected_max_vector_size; }

// How an option's value is shown: its choices where it has them ("{8,16,32}"), else its
// long name in capitals ("--width WIDTH").
std::string metavar(const CLI::Option& o) {
  const std::string type = o.get_type_name();
  if (const auto open = type.find('{'); open != std::string::npos)
    if (const auto close = type.find('}', open); close != std::string::npos) return type.substr(open, close - open + 1);
  // A value's own shape, given as its type name ("X0,Y0,X1,Y1", "I/N"); CLI11's are words ("TEXT").
  if (type.find_first_of(",/") != std::string::npos && type.find(':') == std::string::npos) return type;
  const std::string name = o.get_lnames().empty() ? o.get_name() : o.get_lnames().front();
  return upper(name);
}

std::string full_name(const CLI::App& command) {
  if (command.get_parent() == nullptr) return command.get_name();
  return full_name(*command.get_parent()) + " " + command.get_name();
}

std::vector<std::string_view> command_names(const CLI::App& app) {
  std::vector<std::string_view> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  return names;
}

// The command (CLI11 subcommand) that was being parsed when parsing stopped, else the top.
const CLI::App& command_in_error(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->count() > 0) return command_in_error(*sub);
  return app;
}

// CLI11's help with phong's usage line in place of its own ("Usage: phong render [OPTIONS] scenes...").
class Formatter : public CLI::Formatter {
 public:
  std::string make_usage(const CLI::App* app, std::string) const override { return usage_line(*app); }
};

void use_formatter(CLI::App& app, const std::shared_ptr<Formatter>& formatter) {
  app.formatter(formatter);
  for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) use_formatter(*sub, formatter);
}

int misuse(const CLI::App& command, const std::string& message) {
  std::fprintf(stderr, "%s: error: %s\n%s", full_name(command).c_str(), message.c_str(), usage_line(command).c_str());
  std::fprintf(stderr, "Run '%s --help' for more.\n", full_name(command).c_str());
  return 1;
}

}  // namespace

void OutputOverrides::add_to(CLI::App* cmd) {
  cmd->add_option("--width", width, "override output.width")->check(whole_number_in(1, kMaxImageSide));
  cmd->add_option("--height", height, "override output.height")->check(whole_number_in(1, kMaxImageSide));
  cmd->add_option("--samples", samples, "override output.samples (N×N per pixel)")->check(whole_number_in(1, kMaxSamples));
}

void OutputOverrides::apply(Scene& scene) const {
  if (width) scene.output.width = *width;
  if (height) scene.output.height = *height;
  if (samples) scene.output.samples = *samples;
}

std::string OutputOverrides::size_options() const {
  std::string s;
  if (width) s = "--width " + std::to_string(*width);
  if (height) s += (s.empty() ? "" : " ") + std::string("--height ") + std::to_string(*height);
  return s;
}

namespace {

// Why `value` is not a whole number in decimal, or "". CLI11 reads "010" as octal 8 and "0x10"
// as 16 (`phong explain s.json 010 5` explained pixel 8), so a leading 0 and other bases are
// refused rather than read otherwise than they look.
std::string whole_number_problem(const std::string& value) {
  std::size_t digits = value.size() > 0 && (value[0] == '+' || value[0] == '-') ? 1 : 0;
  const bool decimal = digits < value.size() &&
                       value.find_first_not_of("0123456789", digits) == std::string::npos;
  if (!decimal) return "must be a whole number, got " + value;
  if (value[digits] == '0' && value.size() > digits + 1)
    return "must be a whole number without leading zeros (which would read it as octal), got " + value;
  long long n = 0;
  if (!CLI::detail::lexical_cast(value, n) || n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max())
    return "must be a whole number of at most " + std::to_string(std::numeric_limits<int>::max()) + ", got " + value;
  return "";
}

}  // namespace

CLI::Validator whole_number() {
  return CLI::Validator([](std::string& value) { return whole_number_problem(value); }, "");
}

CLI::Validator whole_number_in(int min, int max) {
  const CLI::Range range(min, max);
  return CLI::Validator(
      [range](std::string& value) {
        if (std::string problem = whole_number_problem(value); !problem.empty()) return problem;
        return range(value);
      },
      range.get_description());
}

CLI::Validator value_of_form(std::function<bool(const std::string&)> parses, const std::string& form) {
  return CLI::Validator(
      [parses = std::move(parses), form](std::string& value) {
        return parses(value) ? std::string() : value + " is not " + form;
      },
      "");  // no description: the help shows the option's own type name ("X0,Y0,X1,Y1")
}

std::string usage_line(const CLI::App& command) {
  std::vector<std::string> words;
  for (const CLI::Option* o : command.get_options()) {
    if (o == command.get_help_ptr() || o == command.get_help_all_ptr()) continue;
    std::string word;
    if (o->get_positional()) {
      word = upper(o->get_name(true));
      if (repeatable(*o)) word += "...";
      if (!o->get_required()) word = "[" + word + "]";
    } else {
      word = o->get_snames().empty() ? "--" + o->get_lnames().front() : "-" + o->get_snames().front();
      if (o->get_expected_max() != 0) word += " " + metavar(*o);
      if (!o->get_required()) word = "[" + word + "]";
      if (repeatable(*o)) word += "...";
    }
    words.push_back(word);
  }
  if (const std::vector<std::string_view> names = command_names(command); !names.empty()) {
    std::string alternatives;
    for (std::string_view n : names) alternatives += (alternatives.empty() ? "" : ",") + std::string(n);
    words.push_back("{" + alternatives + "}");
    words.push_back("...");
  }
  const std::string head = "Usage: " + full_name(command);
  const std::string indent(head.size() + 1, ' ');
  std::string out = head;
  std::size_t column = head.size();
  for (const std::string& w : words) {
    if (column + 1 + w.size() > 100 && column > indent.size()) {
      out += "\n" + indent;
      column = indent.size();
    } else {
      out += " ";
      ++column;
    }
    out += w;
    column += w.size();
  }
  return out + "\n";
}

std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv) {
  app.name("phong");  // messages and help say "phong", not the path it was started by
  use_formatter(app, std::make_shared<Formatter>());
  // The first word that is not an option names the command (phong's own options take no
  // value). CLI11 would call an unknown one an extra argument, or say only that a subcommand
  // is required; name it and the nearest command instead.
  for (int k = 1; k < argc; ++k) {
    const std::string_view word = argv[k];
    if (word.starts_with("-")) continue;
    const std::vector<std::string_view> names = command_names(app);
    if (std::find(names.begin(), names.end(), word) != names.end()) break;
    std::string message = "unknown command \"" + std::string(word) + "\"";
    if (const auto best = closest(word, names)) message += "; did you mean \"" + std::string(*best) + "\"?";
    else message += "; the commands are " + plain_list(names);
    return misuse(app, message);
  }
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::Success& e) {  // --help, --help-all, --version: stdout, exit status 0
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const CLI::App& command = command_in_error(app);
    std::string message = e.what();
    if (&command == &app && e.get_name() == "RequiredError")  // CLI11: "A subcommand is required"
      message = "a command is required: " + plain_list(command_names(app));
    // CLI11 names an argument by its own name ("scenes is required", "x: must be a whole
    // number, …"): name it as the usage line shows it ("SCENES is required", "X: …").
    for (const CLI::Option* o : command.get_options()) {
      if (!o->get_positional()) continue;
      const std::string name = o->get_name(true);
      if (message == name + " is required") message = upper(name) + " is required";
      if (message.rfind(name + ": ", 0) == 0) message = upper(name) + message.substr(name.size());
    }
    return misuse(command, message);
  }
}

}  // namespace phong
