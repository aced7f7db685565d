// `scribesph schema`: the case file's schema (io/case_schema.hpp) for people and for the docs.
//   scribesph schema                         one line per key, per section
//   scribesph schema --markdown              the reference tables of docs/case-file.md
//   scribesph schema --check docs/case-file.md    exit 1 when the page's tables differ from the schema
//   scribesph schema --update docs/case-file.md   rewrite the page's tables from the schema
// The page carries each table between "<!-- schema: SECTION -->" and "<!-- /schema -->"; the prose
// around the tables is the page's own.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "app/command.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/case_schema.hpp"

namespace scribesph::app {
namespace {

struct SchemaArguments {
  bool markdown = false;
  std::string check;
  std::string update;
};

std::string read_page(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read the page", file));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The first line where two texts differ, for the message of --check.
std::size_t first_different_line(const std::string& a, const std::string& b) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i] != b[i]) return line;
    if (a[i] == '\n') ++line;
  }
  return line;
}

void run_schema(const SchemaArguments& a) {
  if (!a.check.empty() || !a.update.empty()) {
    const std::string& file = a.check.empty() ? a.update : a.check;
    const std::string page = read_page(file);
    const std::string generated = io::schema::with_generated_tables(page, file);
    if (!a.update.empty()) {
      if (generated != page) io::write_file_atomically(file, generated);
      std::printf("%s: %s\n", file.c_str(), generated == page ? "tables up to date" : "tables rewritten");
      return;
    }
    if (generated != page) {
      // Exit 1, as diff does: a check that found a difference, not a bad input (2) or a failed run (3).
      std::fprintf(stderr, "scribesph: %s:%zu: the page's tables differ from the schema; run 'scribesph schema "
                   "--update %s'\n", file.c_str(), first_different_line(page, generated), file.c_str());
      std::exit(1);
    }
    std::printf("%s: tables match the schema\n", file.c_str());
    return;
  }
  std::string out;
  if (a.markdown) {
    for (const io::schema::SectionSpec& s : io::schema::sections) {
      out += fmt::format("{}\n{}{}\n\n", io::schema::marker_of(s), io::schema::markdown_table(s),
                         io::schema::end_marker);
    }
  } else {
    out = io::schema::plain_listing();
  }
  std::fputs(out.c_str(), stdout);
}

void add_schema(CLI::App& parent) {
  auto args = std::make_shared<SchemaArguments>();
  CLI::App* cmd = parent.add_subcommand("schema", "The case file's keys: type, unit, default, range, meaning");
  cmd->add_flag("--markdown", args->markdown, "The reference tables of docs/case-file.md, each between its markers");
  auto* check = cmd->add_option("--check", args->check,
                                "Exit 1 when the marked tables of this page differ from the schema")
                    ->check(CLI::ExistingFile);
  cmd->add_option("--update", args->update, "Rewrite the marked tables of this page from the schema")
      ->check(CLI::ExistingFile)
      ->excludes(check);
  cmd->callback([args] { run_schema(*args); });
}

const bool registered = register_command({"schema", 60, &add_schema});

}  // namespace
}  // namespace scribesph::app
