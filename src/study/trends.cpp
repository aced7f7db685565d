#include "study/trends.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "analysis/statistics.hpp"
#include "core/error.hpp"
#include "core/units.hpp"

namespace scribesph::study {
namespace {

constexpr double level_of_confidence = 0.95;
constexpr double lack_of_fit_level = 0.05;

bool listed(const std::vector<std::string>& list, const std::string& key) {
  return std::find(list.begin(), list.end(), key) != list.end();
}

// A value label as a number in SI ("20 m/s" -> 20, "10 um" -> 1e-5), or nothing.
std::optional<double> numeric(const std::string& label) {
  try {
    return units::parse_number(label, "");
  } catch (const InputError&) {
  }
  for (units::Dimension d : {units::Dimension::length, units::Dimension::speed, units::Dimension::pressure,
                             units::Dimension::time, units::Dimension::angle, units::Dimension::rate}) {
    try {
      return units::parse(label, d, "");
    } catch (const InputError&) {
    }
  }
  return std::nullopt;
}

// The runs of one group (equal levels on every other axis), by realisation and by level of the axis.
using Cells = std::map<int, std::map<std::size_t, const ResultRow*>>;

struct Group {
  std::string label;
  Cells cells;
};

std::vector<Group> groups_of(const Study& study, std::size_t axis, const std::vector<ResultRow>& rows) {
  std::vector<std::pair<std::vector<std::size_t>, Group>> groups;
  for (const ResultRow& r : rows) {
    if (r.level.size() != study.axes.size() || r.status == "failed") continue;
    std::vector<std::size_t> key = r.level;
    key.erase(key.begin() + static_cast<std::ptrdiff_t>(axis));
    auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == key; });
    if (it == groups.end()) {
      std::string label;
      for (std::size_t a = 0; a < study.axes.size(); ++a) {
        if (a == axis) continue;
        label += fmt::format("{}{}={}", label.empty() ? "" : ", ", study.axes[a].key, study.axes[a].labels[r.level[a]]);
      }
      groups.push_back({key, Group{label, {}}});
      it = groups.end() - 1;
    }
    it->second.cells[r.realisation][r.level[axis]] = &r;
  }
  std::vector<Group> out;
  for (auto& g : groups) out.push_back(std::move(g.second));
  return out;
}

// The paired values of one quantity at levels a and b over the realisations that have both.
void pairs(const Cells& cells, std::size_t a, std::size_t b, const Quantity& q, std::vector<double>& ya,
           std::vector<double>& yb) {
  for (const auto& [k, by_level] : cells) {
    const auto ia = by_level.find(a), ib = by_level.find(b);
    if (ia == by_level.end() || ib == by_level.end()) continue;
    const std::optional<double> &va = ia->second->*(q.member), &vb = ib->second->*(q.member);
    if (va && vb) {
      ya.push_back(*va);
      yb.push_back(*vb);
    }
  }
}

std::string side_verdict(double low, double high, bool increasing) {
  if (low > 0.0) return increasing ? "holds" : "reversed";
  if (high < 0.0) return increasing ? "reversed" : "holds";
  return "undecided";
}

Trend difference(const Cells& cells, std::size_t a, std::size_t b, const Quantity& q, bool increasing) {
  Trend t;
  t.kind = TrendKind::difference;
  std::vector<double> ya, yb;
  pairs(cells, a, b, q, ya, yb);
  t.n = static_cast<int>(ya.size());
  if (const auto d = analysis::paired_difference(ya, yb, level_of_confidence)) {
    t.estimate = d->estimate;
    t.low = d->low;
    t.high = d->high;
    t.verdict = side_verdict(d->low, d->high, increasing);
  } else {
    if (t.n == 1) t.estimate = yb[0] - ya[0];
    t.verdict = "undecided";  // one pair carries no interval
  }
  return t;
}

Trend equivalence(const Cells& cells, std::size_t b, const Quantity& q, double margin) {
  Trend t;
  t.kind = TrendKind::equivalence;
  std::vector<double> ya, yb;
  pairs(cells, 0, b, q, ya, yb);
  t.n = static_cast<int>(ya.size());
  t.verdict = "not shown";
  if (ya.empty()) return t;
  const double reference = analysis::describe(ya).mean;
  t.margin = margin * std::abs(reference);
  if (const auto e = analysis::paired_equivalence(ya, yb, *t.margin, 0.05)) {
    t.estimate = e->difference.estimate;
    t.low = e->difference.low;
    t.high = e->difference.high;
    t.p = e->p;
    if (e->equivalent) t.verdict = "equivalent";
  }
  return t;
}

Trend linear(const Cells& cells, const std::vector<double>& x_of_level, const Quantity& q, bool increasing) {
  Trend t;
  t.kind = TrendKind::linear;
  std::vector<double> x, y;
  for (const auto& [k, by_level] : cells) {
    for (const auto& [level, row] : by_level) {
      if (const std::optional<double>& v = row->*(q.member)) {
        x.push_back(x_of_level[level]);
        y.push_back(*v);
      }
    }
  }
  t.n = static_cast<int>(x.size());
  t.verdict = "undecided";
  const auto fit = analysis::fit_line_with_interval(x, y, level_of_confidence);
  if (!fit) return t;
  t.estimate = fit->fit.slope;
  t.low = fit->slope_low;
  t.high = fit->slope_high;
  t.r_squared = fit->fit.r_squared;
  t.lack_of_fit_p = fit->lack_of_fit_p;
  t.verdict = side_verdict(fit->slope_low, fit->slope_high, increasing);
  if (t.verdict == "holds" && fit->lack_of_fit_p && *fit->lack_of_fit_p < lack_of_fit_level) {
    t.verdict = "holds, not linear";
  }
  return t;
}

// Every trend of one axis in one group, for every quantity.
void axis_trends(const Study& study, std::size_t axis, const Group& g, double margin, std::vector<Trend>& out) {
  const StudyAxis& a = study.axes[axis];
  const std::size_t n = a.labels.size();
  const bool increasing = !listed(study.trends.decreasing, a.key);
  std::vector<double> x(n);
  bool is_numeric = n >= 3;
  for (std::size_t i = 0; i < n && is_numeric; ++i) {
    const std::optional<double> v = numeric(a.labels[i]);
    is_numeric = v.has_value();
    if (v) x[i] = *v;
  }
  for (const Quantity& q : quantities) {
    const auto add = [&](Trend t, std::size_t from, std::size_t to) {
      t.axis = a.key;
      t.group = g.label;
      t.quantity = std::string(q.name);
      t.from = a.labels[from];
      t.to = a.labels[to];
      out.push_back(std::move(t));
    };
    if (listed(study.trends.insensitive, a.key)) {
      for (std::size_t b = 1; b < n; ++b) add(equivalence(g.cells, b, q, margin), 0, b);
    } else if (is_numeric) {
      add(linear(g.cells, x, q, increasing), 0, n - 1);
    } else {
      for (std::size_t b = 1; b < n; ++b) add(difference(g.cells, b - 1, b, q, increasing), b - 1, b);
    }
  }
}

std::string md(const std::optional<double>& v, int digits = 3) { return v ? fmt::format("{:.{}g}", *v, digits) : "–"; }

}  // namespace

std::string_view trend_kind_name(TrendKind k) {
  switch (k) {
    case TrendKind::difference: return "difference";
    case TrendKind::linear: return "linear";
    case TrendKind::equivalence: return "equivalence";
  }
  return "difference";
}

std::vector<Trend> evaluate_trends(const Study& study, const std::vector<ResultRow>& rows, double margin) {
  std::vector<Trend> out;
  for (std::size_t axis = 0; axis < study.axes.size(); ++axis) {
    if (study.axes[axis].labels.size() < 2) continue;
    for (const Group& g : groups_of(study, axis, rows)) axis_trends(study, axis, g, margin, out);
  }
  return out;
}

std::string trends_csv(const std::vector<Trend>& trends) {
  std::string out = "kind,axis,group,quantity,from,to,n,estimate,ci_low,ci_high,r_squared,lack_of_fit_p,margin_N,"
                    "p_value,verdict\n";
  for (const Trend& t : trends) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", trend_kind_name(t.kind), csv_safe(t.axis),
                       csv_safe(t.group), t.quantity, csv_safe(t.from), csv_safe(t.to), t.n, cell(t.estimate),
                       cell(t.low), cell(t.high), cell(t.r_squared), cell(t.lack_of_fit_p), cell(t.margin), cell(t.p),
                       csv_safe(t.verdict));
  }
  return out;
}

std::string trends_markdown(const std::vector<Trend>& trends, const std::string& title, double margin) {
  std::string out = fmt::format(
      "# Trends: {}\n\nPaired over common realisations; intervals two-sided 95 % Student-t (equivalence: 90 %, two "
      "one-sided tests at 5 % against ± {:g} % of the reference mean). Differences and margins in N, slopes in N "
      "per SI unit of the axis. trends.csv has the numbers.\n\n",
      title, margin * 100.0);
  if (trends.empty()) return out + "The study has no axis with two or more values: no trend to test.\n";
  out += "| trend | axis | group | quantity | values | n | estimate | 95 % interval | R² | lack of fit p | margin | "
         "p | verdict |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Trend& t : trends) {
    const std::string interval = t.low ? fmt::format("[{:.3g}, {:.3g}]", *t.low, *t.high) : "–";
    out += fmt::format("| {} | `{}` | {} | {} | {} → {} | {} | {} | {} | {} | {} | {} | {} | **{}** |\n",
                       trend_kind_name(t.kind), t.axis, t.group.empty() ? "–" : t.group, t.quantity, t.from, t.to,
                       t.n, md(t.estimate), interval, md(t.r_squared), md(t.lack_of_fit_p, 2), md(t.margin),
                       md(t.p, 2), t.verdict);
  }
  return out;
}

}  // namespace scribesph::study
