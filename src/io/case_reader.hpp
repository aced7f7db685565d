#pragma once
// Case files: TOML text -> checked setup::Case in SI, and back. Every key (its type, unit, default,
// range, help) is declared once in io/case_schema.hpp; the reader and the writer go through it, and
// docs/case-file.md's tables are generated from it (`scribesph schema --markdown`).
//
// The usual path is load_case_table -> apply_overrides (--set) -> read_case. Every error is an
// InputError with the one-line message "<file>:<line>: <dotted.key>: <reason>" (no line where the
// value has none, e.g. a key that is missing; "<file>: --set <arg>: ..." for a value from --set).
// Line numbers come from the toml::table's source regions: move tables, don't copy them (toml++
// drops source positions on copy).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "setup/case.hpp"

namespace scribesph::io {

// The source name used for the built-in demo case in messages and in Case::source.
inline constexpr std::string_view builtin_demo_source = "<built-in demo>";

// Reads and parses a case file. Unreadable files and TOML syntax errors are InputErrors.
toml::table load_case_table(const std::filesystem::path& file);

// Parses case text; `source_name` names it in messages (a file name, or builtin_demo_source).
toml::table parse_case_text(std::string_view text, std::string source_name);

// Applies command-line overrides "section.key=value" in order. The path is dotted bare keys, with
// "[i]" to index an array (workpiece.velocity_region[0].velocity); missing tables and keys are
// created. The value is taken as a TOML value if it is one (15, "15 um", [1, 0, 0], true), else as
// a string (15um, normal). `source` is the case file's name, for messages.
void apply_overrides(toml::table& table, const std::vector<std::string>& set_args,
                     std::string_view source);

// Checks `table` against the schema and returns the case in SI. `source` is the case file's name
// (messages, Case::source); relative tool.file paths resolve against its folder.
setup::Case read_case(const toml::table& table, std::string source);

// Creates each material's model once, so that a parameter out of range or inconsistent with another
// is an InputError at the parameter's line (at the material's table when the value came from a
// preset), like every other key. read_case leaves this to the model set-up, which has no lines.
void check_materials(const toml::table& table, const setup::Case& resolved);

// The resolved case as TOML with SI numbers and a header comment; read_case accepts it again and
// gives back an equal Case (given the same source name).
std::string write_resolved_case(const setup::Case& resolved);

// Convenience for the commands: file (or the demo when `file` is empty) -> overrides -> Case,
// materials checked (check_materials).
setup::Case load_case(const std::filesystem::path& file, const std::vector<std::string>& set_args);

// The built-in demo: a reduced paper case (src/io/demo_case.cpp, identical to cases/demo.toml).
std::string_view builtin_demo_case_text();

}  // namespace scribesph::io
