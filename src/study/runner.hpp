#pragma once
// Runs the variants of a study, each as a child process `scribesph run` (the same binary unless
// `program` says otherwise) into <output>/<variant>/, several at once with `jobs`. A variant whose
// folder holds the record of a finished run of the same case and settings is skipped, so a study
// that was interrupted (or extended) and started again runs only what is missing; a run cut off with
// a checkpoint continues from it.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/json_writer.hpp"
#include "setup/case.hpp"
#include "study/study_file.hpp"

namespace scribesph::study {

// A variant checked before anything runs: its case as the runner will run it.
struct ResolvedVariant {
  Variant variant;
  setup::Case resolved;              // base + overrides, checked by the case reader
  std::vector<std::string> values;   // per Study::columns: the key's value after the overrides
};

// Reads and checks every variant's case (InputError naming the study file, the variant and the
// case reader's message) so a bad value stops the study before the first run.
std::vector<ResolvedVariant> resolve_variants(const Study& study);

// The run `next` continues (its Variant::continue_from) in `runs`; a logic error when it has none.
std::size_t source_index(const std::vector<ResolvedVariant>& runs, const ResolvedVariant& next);

enum class VariantStatus { done, skipped, failed };
std::string_view status_name(VariantStatus s);

struct VariantResult {
  std::string name;
  VariantStatus status = VariantStatus::failed;
  int exit_code = 0;
  std::filesystem::path directory;
  nlohmann::json summary;  // the run's summary.json (null when it failed)
};

struct RunnerOptions {
  std::filesystem::path program;  // empty: this executable (/proc/self/exe)
  int jobs = 1;
  int threads = 1;
  bool rerun = false;             // run every variant again, finished or not
  bool quiet = false;             // no line per variant on stderr
  bool plot_runs = true;          // each run draws its forces.png (about a second of matplotlib each)
  std::filesystem::path archive;  // [study] archive (study/archive.hpp): runs found there are not run
};

// The record written into a variant's folder after its run finished; a later run of the study skips
// the variant only when this matches (same base path and overrides) and summary.json reads.
inline constexpr std::string_view variant_record_name = "study-variant.json";
bool is_finished(const std::filesystem::path& directory, const Variant& variant);

// An unfinished variant whose folder holds a checkpoint of the same resolved case (its case.toml is
// the one this variant's run writes) continues from that checkpoint (`scribesph run --restart`)
// instead of starting afresh; `rerun` starts every variant afresh.
bool can_resume(const std::filesystem::path& directory, const ResolvedVariant& variant);

// Runs the variants into `output`/<name>/; logs go to `output`/logs/<name>.log. The results come in
// the order of `variants`. A failed run does not stop the others (but the passes that continue it do
// not run). A continued pass (Variant::continue_from) runs `scribesph run --continue-from` on its
// source's folder once that has finished.
std::vector<VariantResult> run_variants(const std::vector<ResolvedVariant>& variants,
                                        const std::filesystem::path& output, const RunnerOptions& options);

// A JSON file (null when it is missing or does not parse: io::read_json) and a file's bytes (empty
// when it cannot be read).
using io::read_json;
std::string read_text(const std::filesystem::path& file);
// A finished run's summary.json (null when it is missing or does not parse).
nlohmann::json read_summary(const std::filesystem::path& directory);

// This executable's path, for child runs.
std::filesystem::path self_executable();

}  // namespace scribesph::study
