#include "study/ensemble_table.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "analysis/statistics.hpp"

namespace scribesph::study {

std::vector<EnsembleRow> summarise_ensembles(const std::vector<ResultRow>& rows) {
  std::vector<EnsembleRow> out;
  std::vector<std::vector<const ResultRow*>> members;
  for (const ResultRow& r : rows) {
    if (r.ensemble_of.empty()) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const EnsembleRow& e) { return e.variant == r.ensemble_of; });
    if (it == out.end()) {
      EnsembleRow e;
      e.variant = r.ensemble_of;
      e.values = r.values;
      e.speed = r.speed;
      e.depth_of_cut = r.depth_of_cut;
      e.orientation = r.orientation;
      out.push_back(std::move(e));
      members.emplace_back();
      it = out.end() - 1;
    }
    members[static_cast<std::size_t>(it - out.begin())].push_back(&r);
  }
  for (std::size_t v = 0; v < out.size(); ++v) {
    EnsembleRow& e = out[v];
    e.planned = static_cast<int>(members[v].size());
    e.realisations = static_cast<int>(std::count_if(members[v].begin(), members[v].end(),
                                                    [](const ResultRow* r) { return r->status != "failed"; }));
    for (std::size_t q = 0; q < quantities.size(); ++q) {
      std::vector<double> y;
      for (const ResultRow* r : members[v]) {
        if (const std::optional<double>& value = r->*(quantities[q].member)) y.push_back(*value);
      }
      if (y.empty()) continue;
      e.mean[q] = analysis::describe(y).mean;
      if (const auto ci = analysis::mean_interval(y, 0.95)) e.ci95[q] = ci->half_width();
    }
  }
  return out;
}

std::string ensemble_csv(const std::vector<std::string>& columns, const std::vector<EnsembleRow>& rows) {
  std::string out = "variant";
  for (const std::string& c : columns) out.append(1, ',').append(csv_safe(c));
  out += ",speed_m_per_s,orientation,depth_of_cut_m,realisations";
  for (const Quantity& q : quantities) out += fmt::format(",{0}_mean_N,{0}_ci95_N", q.name);
  out += '\n';
  for (const EnsembleRow& e : rows) {
    out += e.variant;
    for (const std::string& v : e.values) out.append(1, ',').append(csv_safe(v));
    out += fmt::format(",{},{},{},{}", cell(e.speed), csv_safe(e.orientation), cell(e.depth_of_cut), e.realisations);
    for (std::size_t q = 0; q < quantities.size(); ++q) out += fmt::format(",{},{}", cell(e.mean[q]), cell(e.ci95[q]));
    out += '\n';
  }
  return out;
}

std::string ensemble_markdown(const std::vector<std::string>& columns, const std::vector<EnsembleRow>& rows) {
  if (rows.empty()) return {};
  std::string out = "\n## Ensembles\n\nMeans over the finished realisations ± the half-width of the two-sided 95 % "
                    "Student-t interval (n − 1 degrees of freedom); ensemble.csv has the numbers.\n\n| variant |";
  std::string rule = "|---|";
  for (const std::string& c : columns) out += fmt::format(" `{}` |", c), rule += "---|";
  out += " realisations |";
  rule += "---|";
  for (const Quantity& q : quantities) out += fmt::format(" {} (N) |", q.label), rule += "---|";
  out += "\n" + rule + "\n";
  for (const EnsembleRow& e : rows) {
    out += fmt::format("| {} |", e.variant);
    for (const std::string& v : e.values) out += fmt::format(" {} |", v.empty() ? "–" : v);
    out += fmt::format(" {} of {} |", e.realisations, e.planned);
    for (std::size_t q = 0; q < quantities.size(); ++q) {
      if (!e.mean[q]) {
        out += " – |";
      } else if (!e.ci95[q]) {
        out += fmt::format(" {:.4g} |", *e.mean[q]);
      } else {
        out += fmt::format(" {:.4g} ± {:.2g} |", *e.mean[q], *e.ci95[q]);
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace scribesph::study
