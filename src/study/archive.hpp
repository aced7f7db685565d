#pragma once
// A study's archive (docs/studies.md, "Archived runs"): the small results of its finished runs, kept
// in a folder meant to be committed (`[study] archive`), so that no finished run is computed twice,
// whatever machine or clone runs the study next. Each run's folder <archive>/<variant>/ holds
// summary.json, case.toml, groove.csv, forces.csv (at most archive_force_rows rows: every k-th
// sample, the peak's sample kept) and archive.json, the record that says what was run:
//
//   {"variant": name, "case_hash": fnv1a64 of the resolved case without its source and output folder,
//    "results_version": results_version}
//
// A variant is archived when that record matches: the same resolved case (so the same base and
// overrides, wherever the clone lies) run by code whose results_version is the same. The runner
// skips an archived variant as it skips a finished one, and archives every run it finishes.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "study/runner.hpp"

namespace scribesph::study {

// Bumped by a change that alters what a run computes (the physics, the numerics, the summary's
// figures), so that archived results of older code are not taken for current ones.
inline constexpr int results_version = 1;
inline constexpr std::size_t archive_force_rows = 2000;

// The fingerprint of what a variant runs: its resolved case without the paths that differ between
// machines.
std::string archive_key(const ResolvedVariant& v);

// Whether <archive>/<variant> holds this variant's results (the record matches, summary.json reads).
bool is_archived(const std::filesystem::path& archive, const ResolvedVariant& v);

// Copies the small results of a finished run in `run` into <archive>/<variant>/ (replacing what was
// there; written atomically file by file, the record last).
void archive_run(const std::filesystem::path& archive, const ResolvedVariant& v, const std::filesystem::path& run);

}  // namespace scribesph::study
