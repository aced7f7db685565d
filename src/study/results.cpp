#include "study/results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace scribesph::study {
namespace {

std::optional<double> number(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

std::string md_number(const std::optional<double>& v, double scale = 1.0, int digits = 4) {
  return v ? fmt::format("{:.{}g}", *v * scale, digits) : "–";
}

std::string orientation_name(const setup::FiberSettings& f) {
  switch (f.orientation) {
    case setup::FiberOrientation::transversal: return "transversal";
    case setup::FiberOrientation::normal: return "normal";
    case setup::FiberOrientation::longitudinal: return "longitudinal";
    case setup::FiberOrientation::vector: break;
  }
  return fmt::format("[{:.4g} {:.4g} {:.4g}]", f.axis.x, f.axis.y, f.axis.z);
}

}  // namespace

std::string cell(const std::optional<double>& v) { return v ? fmt::format("{}", *v) : ""; }

std::string csv_safe(std::string s) {
  std::replace(s.begin(), s.end(), ',', ';');
  return s;
}

ResultRow make_row(const ResolvedVariant& variant, const VariantResult& result) {
  ResultRow row;
  row.name = variant.variant.name;
  row.values = variant.values;
  const setup::Case& c = variant.resolved;
  if (const setup::GrainSettings* grain = c.first_grain()) {
    row.speed = grain->speed;
    row.depth_of_cut = grain->start ? -grain->start->z : grain->depth_of_cut;
  }
  if (c.workpiece.fibers) row.orientation = orientation_name(*c.workpiece.fibers);
  row.peak_fn = number(result.summary, "peak_fn_N");
  row.mean_fn = number(result.summary, "mean_fn_N");
  row.peak_ft = number(result.summary, "peak_ft_N");
  row.mean_ft = number(result.summary, "mean_ft_N");
  row.p95_fn = number(result.summary, "p95_fn_N");
  row.peak_fn_1mhz = number(result.summary, "peak_fn_1mhz_N");
  row.level = variant.variant.level;
  row.ensemble_of = variant.variant.ensemble_of;
  row.realisation = variant.variant.realisation;
  row.wall_seconds = number(result.summary, "wall_s");
  row.particles = number(result.summary, "particles");
  row.status = std::string(status_name(result.status));
  return row;
}

std::vector<GroupRegression> regress_on_depth(const std::vector<std::string>& columns,
                                              const std::vector<ResultRow>& rows) {
  // The depth of cut varies if two rows differ in it.
  std::vector<double> depths;
  for (const ResultRow& r : rows) {
    if (r.depth_of_cut && std::find(depths.begin(), depths.end(), *r.depth_of_cut) == depths.end()) {
      depths.push_back(*r.depth_of_cut);
    }
  }
  if (depths.size() < 2) return {};

  struct Group {
    GroupRegression info;
    std::vector<double> x, y;
    bool complete = true;
  };
  std::vector<Group> groups;
  for (const ResultRow& r : rows) {
    if (!r.depth_of_cut) continue;
    std::string key;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c] == depth_key) continue;
      key += fmt::format("{}{}={}", key.empty() ? "" : ", ", columns[c], r.values[c]);
    }
    key += fmt::format("{}speed={:g} m/s", key.empty() ? "" : ", ", r.speed.value_or(0.0));
    if (!r.orientation.empty()) key += fmt::format(", orientation={}", r.orientation);
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.info.group == key; });
    if (it == groups.end()) {
      groups.push_back({GroupRegression{key, r.speed, r.orientation, {}}, {}, {}, true});
      it = groups.end() - 1;
    }
    if (!r.peak_fn) {
      it->complete = false;  // a missing run would bias the line: no line for this group
      continue;
    }
    it->x.push_back(*r.depth_of_cut);
    it->y.push_back(*r.peak_fn);
  }
  std::vector<GroupRegression> out;
  for (Group& g : groups) {
    if (!g.complete) continue;
    if (auto fit = analysis::fit_line(g.x, g.y)) {
      g.info.fit = *fit;
      out.push_back(g.info);
    }
  }
  return out;
}

std::string study_csv(const StudyTable& t) {
  std::string out = "variant";
  // (Appending ',' and the cell separately: "," + string trips a false -Wrestrict in g++ 12.)
  for (const std::string& c : t.columns) out.append(1, ',').append(csv_safe(c));
  out += ",speed_m_per_s,orientation,depth_of_cut_m,peak_fn_N,mean_fn_N,peak_ft_N,mean_ft_N,wall_s,particles,status,"
         "p95_fn_N,ensemble_variant,realisation\n";
  for (const ResultRow& r : t.rows) {
    out += r.name;
    for (const std::string& v : r.values) out.append(1, ',').append(csv_safe(v));
    out += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{}\n", cell(r.speed), csv_safe(r.orientation),
                       cell(r.depth_of_cut), cell(r.peak_fn), cell(r.mean_fn), cell(r.peak_ft), cell(r.mean_ft),
                       cell(r.wall_seconds), cell(r.particles), r.status, cell(r.p95_fn), r.ensemble_of,
                       r.realisation > 0 ? std::to_string(r.realisation) : std::string());
  }
  return out;
}

std::string regression_csv(const StudyTable& t) {
  std::string out = "group,speed_m_per_s,orientation,points,slope_N_per_m,intercept_N,r_squared\n";
  for (const GroupRegression& g : t.regressions) {
    out += fmt::format("{},{},{},{},{},{},{}\n", csv_safe(g.group), cell(g.speed), csv_safe(g.orientation),
                       g.fit.points, g.fit.slope, g.fit.intercept, g.fit.r_squared);
  }
  return out;
}

std::string study_markdown(const StudyTable& t, const std::string& title, const std::string& description) {
  std::string out = fmt::format("# Study: {}\n\n", title);
  if (!description.empty()) out += description + "\n\n";
  out += "| variant |";
  std::string rule = "|---|";
  for (const std::string& c : t.columns) out += fmt::format(" `{}` |", c), rule += "---|";
  out += " peak F_n (N) | mean F_n (N) | peak F_t (N) | mean F_t (N) | wall (s) | particles | status |\n";
  rule += "---|---|---|---|---|---|---|\n";
  out += rule;
  for (const ResultRow& r : t.rows) {
    out += fmt::format("| {} |", r.name);
    for (const std::string& v : r.values) out += fmt::format(" {} |", v.empty() ? "–" : v);
    out += fmt::format(" {} | {} | {} | {} | {} | {} | {} |\n", md_number(r.peak_fn), md_number(r.mean_fn),
                       md_number(r.peak_ft), md_number(r.mean_ft), md_number(r.wall_seconds, 1.0, 3),
                       md_number(r.particles, 1.0, 9), r.status);
  }
  if (!t.regressions.empty()) {
    out += "\n## Peak F_n against depth of cut\n\nLeast-squares lines F_n = slope · d_c + intercept, one per "
           "group of the other varied values.\n\n| group | points | slope (N/µm) | intercept (N) | R² |\n"
           "|---|---|---|---|---|\n";
    for (const GroupRegression& g : t.regressions) {
      out += fmt::format("| {} | {} | {:.4g} | {:.4g} | {:.4f} |\n", g.group, g.fit.points, g.fit.slope * 1e-6,
                         g.fit.intercept, g.fit.r_squared);
    }
  }
  return out;
}

}  // namespace scribesph::study
