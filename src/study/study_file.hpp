#pragma once
// Study files: a base case plus sweep axes or named variants -> the list of runs. The format is
// docs/studies.md. Every error is an InputError "<file>:<line>: <key>: <reason>", as for cases.
//
//   [study]   name, description, base (a case file, relative to the study file), output, jobs,
//             threads, columns (extra case keys to report)
//   [set]     case keys set in every variant (how a study is reduced, e.g. workpiece.spacing)
//   [sweep]   case keys with lists of values: one axis each, the runs are their Cartesian product
//   [[linked]] several keys with lists of equal length that step together (one axis), with
//             optional labels, e.g. tool.speed with the grain measured for that speed
//   [[variant]] name, optional base and set: explicit runs (each then crossed with the axes);
//             continue_from = "NAME": the variant's runs continue the end state of an earlier
//             variant's (`scribesph run --continue-from`)
//   [ensemble] realisations, vary, seed, jitter: every variant run as that many realisations of its
//             microstructure (study/ensemble.hpp), `<variant>_r<k>`, with common random numbers
//   [trends]  decreasing, insensitive, margin: what `study --trends` tests (study/trends.hpp)
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "geometry/settings.hpp"

namespace scribesph::study {

struct Variant {
  std::string name;                   // unique, usable as a folder name
  std::filesystem::path base;         // the case file
  std::vector<std::string> set;       // --set arguments, in the order they apply
  std::vector<std::string> values;    // the axes' value labels; run_study recomputes every column
  std::vector<std::size_t> level;     // per Study::axes: the index of this variant's value
  std::size_t line = 0;               // the study file's line that defined it, for messages
  // A realisation of an ensemble (study/ensemble.hpp): the variant it realises and k from 1; empty
  // and 0 for a variant of a study without [ensemble].
  std::string ensemble_of;
  int realisation = 0;
  // A pass continued on the end state of another run of the study (`[[variant]] continue_from`,
  // docs/studies.md): that run's name (the source variant's run with the same axis values and
  // realisation), run first with output.final_state = true; empty for a run on a fresh workpiece.
  std::string continue_from;
};

// One axis of the study's product, as the trends see it: a [sweep] key, a [[linked]] group (named
// by its first key), or "variant" for two or more [[variant]] tables; its values in the file's order.
struct StudyAxis {
  std::string key;
  std::vector<std::string> labels;
};

// [ensemble]: what each realisation varies. fiber_offset shifts the fibre array by a stratified
// fraction of the pitch, pore_seed draws new pores, jitter displaces the particles off the lattice.
enum class EnsembleVary { fiber_offset, pore_seed, jitter };
inline constexpr double default_ensemble_jitter = geometry::recommended_jitter;  // of the spacing
struct Ensemble {
  int realisations = 0;
  std::vector<EnsembleVary> vary;
  unsigned long long seed = 1;        // the master seed: every realisation's values derive from it
  double jitter = default_ensemble_jitter;
  std::size_t line = 0;
};

// [trends]: the expected direction of each axis (later values larger unless listed as decreasing),
// the axes expected not to matter, and the equivalence margin (a fraction of the reference mean).
struct TrendSettings {
  std::vector<std::string> decreasing, insensitive;
  double margin = 0.10;
  std::size_t line = 0;
};

struct Study {
  std::string source;              // the study file, for messages
  std::string name;
  std::string description;
  std::filesystem::path output;    // folder of the study's results
  int jobs = 1;                    // variants run at once
  int threads = 1;                 // OpenMP threads per variant
  std::vector<std::string> columns;  // reported case keys: the swept ones, then [study] columns
  std::vector<Variant> variants;     // without the realisations: resolve_variants expands them
  std::vector<StudyAxis> axes;
  std::optional<Ensemble> ensemble;
  TrendSettings trends;
  std::filesystem::path measured;    // [study] measured: a measured-peaks table for the figure
  std::filesystem::path archive;     // [study] archive: the committed results (study/archive.hpp)
};

// Reads the study file; `extra_set` (the command's --set) is applied to every variant last.
Study read_study(const std::filesystem::path& file, const std::vector<std::string>& extra_set = {});

// The same from a parsed table; `folder` is where relative base paths start.
Study parse_study(const toml::table& table, const std::string& source, const std::filesystem::path& folder,
                  const std::vector<std::string>& extra_set = {});

// A TOML value as TOML text ("\"15 um\"", "0.3", "[1, 0, 0]"), the form --set reads back.
std::string toml_text(const toml::node& value);
// A value as a short label for names and tables: strings unquoted, numbers in shortest form.
std::string value_label(const toml::node& value);
// A text usable in a folder name: letters, digits, '.', '-', '_' kept, the rest become '_'
// ("15 um" -> "15um", "20 m/s" -> "20m_s").
std::string safe_name(std::string_view text);

}  // namespace scribesph::study
