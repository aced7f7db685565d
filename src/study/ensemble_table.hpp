#pragma once
// ensemble.csv (docs/studies.md, "Ensembles"): one row per variant of a study with [ensemble], the
// mean of each force figure over the variant's finished realisations and the half-width of its
// two-sided 95 % Student-t interval with n - 1 degrees of freedom (empty below two realisations).
#include <optional>
#include <string>
#include <vector>

#include "study/results.hpp"

namespace scribesph::study {

struct EnsembleRow {
  std::string variant;                  // Variant::ensemble_of
  std::vector<std::string> values;      // per column, as the realisations' rows
  std::optional<double> speed, depth_of_cut;
  std::string orientation;
  int realisations = 0;                 // finished ones, that the statistics use
  int planned = 0;                      // rows of the variant
  std::array<std::optional<double>, quantities.size()> mean, ci95;
};

// The realisations' rows grouped by their variant, in the order of first appearance; a realisation
// enters a quantity's statistics when it has that figure.
std::vector<EnsembleRow> summarise_ensembles(const std::vector<ResultRow>& rows);

std::string ensemble_csv(const std::vector<std::string>& columns, const std::vector<EnsembleRow>& rows);
// A section for study.md: the means ± intervals.
std::string ensemble_markdown(const std::vector<std::string>& columns, const std::vector<EnsembleRow>& rows);

}  // namespace scribesph::study
