// Command-line arguments checked while they are parsed, and command-line mistakes in the one
// message form.
#include "app/arguments.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string_view>
#include <system_error>

#include "common/csv.hpp"
#include "common/file_io.hpp"
#include "common/text.hpp"

namespace upanel::app {

namespace fs = std::filesystem;

namespace {

bool is_run_directory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec) && fs::is_regular_file(p / "manifest.json", ec);
}

bool looks_like_case_file(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".yaml" || ext == ".yml";
}

std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

std::string join(const std::vector<std::string>& words) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i) s += (i ? ", " : "") + words[i];
  return s;
}

/// Words people type for a command that upanel names otherwise.
const std::map<std::string, std::string, std::less<>> kCommandSynonyms{
    {"solve", "run"},    {"simulate", "run"},    {"compute", "run"}, {"validate", "check"}, {"verify", "check"},
    {"show", "report"},  {"html", "report"},     {"plot", "report"}, {"view", "render"},    {"animate", "render"},
    {"video", "render"}, {"compare", "diff"},    {"remesh", "mesh"}, {"import", "mesh"},    {"batch", "sweep"},
    {"study", "sweep"},  {"parametric", "sweep"}};

/// The subcommand the parse reached (the root when none was named).
const CLI::App* selected(const CLI::App& cli) {
  const CLI::App* app = &cli;
  while (!app->get_subcommands().empty()) app = app->get_subcommands().front();
  return app;
}

std::vector<std::string> option_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
    for (const std::string& n : o->get_snames()) names.push_back("-" + n);
  }
  return names;
}

}  // namespace

CLI::Validator case_file_argument() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        const fs::path p(value);
        std::error_code ec;
        if (is_run_directory(p))
          return in_quotes(value) +
                 " is a run directory, not a case file: continue an interrupted run with `upanel run --resume " +
                 value + "`, or show it with `upanel report " + value + "`";
        if (fs::is_regular_file(p / "sweep.json", ec))
          return in_quotes(value) + " is a sweep directory, not a case file: run its missing or failed members with " +
                 "`upanel sweep --resume " + value + "`, or compare its members with `upanel report` on them";
        if (fs::is_directory(p, ec)) return in_quotes(value) + " is a directory; expected a case file (YAML)";
        if (!fs::exists(p, ec))
          return in_quotes(value) + ": no such file; expected a case file (YAML), e.g. cases/01_sphere/case.yaml";
        if (const std::string why = input_file_problem(value); !why.empty()) return in_quotes(value) + " " + why;
        return "";
      },
      "CASE.yaml");
}

CLI::Validator run_directory_argument(const std::string& command) {
  return CLI::Validator(
      [command](std::string& value) -> std::string {
        const fs::path p(value);
        std::error_code ec;
        const std::string expects = "`" + command + "` expects the run directory that `upanel run` writes";
        if (is_run_directory(p)) return "";
        if (fs::is_regular_file(p, ec) && looks_like_case_file(p))
          return in_quotes(value) + " is a case file; " + expects + ": run `upanel run " + value + "` first, then `" +
                 command + " RUN_DIR` with the directory it prints";
        if (fs::is_directory(p, ec))
          return in_quotes(value) + " has no manifest.json, so it is not a run directory; " + expects;
        if (fs::exists(p, ec)) return in_quotes(value) + " is a file; " + expects;
        return in_quotes(value) + ": no such directory; " + expects;
      },
      "RUN_DIR");
}

CLI::Validator directory_argument() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        std::error_code ec;
        if (fs::is_directory(value, ec)) return "";
        return in_quotes(value) + (fs::exists(value, ec) ? " is a file; expected a directory" : ": no such directory");
      },
      "DIR");
}

void check_output_path(const std::string& option, const std::string& out, const std::string& extension,
                       const std::vector<std::string>& inputs, const std::string& own_marker) {
  const fs::path p(out);
  std::error_code ec;
  auto fail = [&](const std::string& why) {
    InputProblem problem;
    problem.field = option;
    problem.message = in_quotes(out) + " " + why;
    throw InputError(problem);
  };
  if (fs::is_directory(p, ec)) fail("is a directory; expected a file name ending in " + extension);
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != extension) fail("does not end in " + extension + "; expected the " + extension + " file to write");
  if (!fs::exists(p, ec)) return;
  for (const std::string& in : inputs)
    if (fs::equivalent(p, in, ec)) fail("is one of the inputs; expected another file, so the input is kept");
  if (own_marker.empty()) return;
  std::ifstream f(p, std::ios::binary);
  std::string head(64 * 1024, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.gcount()));
  if (head.find(own_marker) == std::string::npos)
    fail("exists and upanel did not write it; expected a new file or one upanel wrote (remove it to replace it)");
}

CLI::Validator finite_number(double lo, double hi, bool lo_open) {
  const std::string range = std::string(lo_open ? "(" : "[") + format_sig(lo) + ", " + format_sig(hi) + "]";
  return CLI::Validator(
      [lo, hi, lo_open, range](std::string& value) -> std::string {
        double v = 0.0;
        if (!parse_number(value, v)) return "got '" + value + "', expected a number in " + range;
        if (!std::isfinite(v) || v < lo || v > hi || (lo_open && v == lo))
          return "got " + value + ", expected a finite number in " + range;
        return "";
      },
      "NUMBER in " + range);
}

std::vector<InputProblem> unknown_command(int argc, char** argv, const std::vector<std::string>& commands) {
  if (argc < 2) return {};
  const std::string word = argv[1];
  if (word.empty() || word.front() == '-') return {};  // an option: CLI11 knows them
  for (const std::string& c : commands)
    if (c == word) return {};
  std::string guess = closest(word, commands);
  if (guess.empty())
    if (const auto it = kCommandSynonyms.find(word); it != kCommandSynonyms.end()) guess = it->second;
  InputProblem p;
  p.message = "unknown command " + in_quotes(word) +
              (guess.empty() ? "" : " (did you mean " + in_quotes(guess) + "?)") + "; the commands are " +
              join(commands) + "; see `upanel --help`";
  return {p};
}

std::vector<InputProblem> parse_problems(const CLI::App& cli, const CLI::ParseError& e) {
  const CLI::App* app = selected(cli);
  const std::string where = app == &cli ? "upanel" : "upanel " + app->get_name();
  const std::string help = "see `" + where + " --help`";
  std::vector<InputProblem> problems;
  auto add = [&](std::string message) {
    InputProblem p;
    p.message = where + ": " + std::move(message);
    problems.push_back(std::move(p));
  };

  // Unknown options come first whatever CLI11 stopped at: a missing required option is often
  // the consequence of a misspelt one (`--sett` for `--set`).
  const std::vector<std::string> names = option_names(*app);
  std::vector<std::string> positional;
  for (const std::string& extra : cli.remaining(true)) {
    if (extra.size() > 1 && extra.front() == '-') {
      const std::string key = extra.substr(0, extra.find('='));
      const std::string guess = closest(key, names);
      add("unknown option " + in_quotes(key) + (guess.empty() ? "" : " (did you mean " + in_quotes(guess) + "?)"));
    } else {
      positional.push_back(in_quotes(extra));
    }
  }
  // A word after an unknown option is most likely that option's value: one message is enough.
  if (problems.empty() && !positional.empty() && dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr)
    add("unexpected argument" + std::string(positional.size() > 1 ? "s " : " ") + join(positional));
  if (problems.empty() && app == &cli && dynamic_cast<const CLI::RequiredError*>(&e) != nullptr) {
    std::vector<std::string> commands;
    for (const CLI::App* sub : cli.get_subcommands({})) commands.push_back(sub->get_name());
    add("a command is required, one of " + join(commands));
  }
  if (problems.empty()) add(e.what());
  problems.back().message += "; " + help;
  return problems;
}

}  // namespace upanel::app
