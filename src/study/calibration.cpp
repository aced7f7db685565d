#include "study/calibration.hpp"

#include <fmt/format.h>
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analysis/csv_table.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/json_writer.hpp"

namespace scribesph::study {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void fail(const std::string& source, const toml::node* n, const std::string& key,
                       const std::string& reason) {
  if (n != nullptr && n->source().begin.line > 0) {
    throw InputError(fmt::format("{}:{}: {}: {}", source, n->source().begin.line, key, reason));
  }
  throw InputError(fmt::format("{}: {}: {}", source, key, reason));
}

double number_at(const std::string& source, const toml::table& t, std::string_view key, const std::string& name,
                 std::optional<double> fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (fallback) return *fallback;
    fail(source, &t, name, "missing");
  }
  if (const auto* i = n->as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n->as_floating_point(); f != nullptr && std::isfinite(f->get())) return f->get();
  fail(source, n, name, "expected a finite number (the unit, if any, goes in 'unit')");
}

std::string string_at(const std::string& source, const toml::table& t, std::string_view key, const std::string& name,
                      const std::string& fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return fallback;
  if (const auto* s = n->as_string()) return s->get();
  fail(source, n, name, "expected a string");
}

template <class E>
E choice_at(const std::string& source, const toml::table& t, std::string_view key, const std::string& name,
            std::initializer_list<std::pair<std::string_view, E>> choices, E fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return fallback;
  const std::string text = string_at(source, t, key, name, "");
  std::string list;
  for (const auto& [word, value] : choices) {
    if (word == text) return value;
    list += fmt::format("{}'{}'", list.empty() ? "" : ", ", word);
  }
  fail(source, n, name, fmt::format("unknown value '{}'; expected one of {}", text, list));
}

void allow_only(const std::string& source, const toml::table& t, const std::string& section,
                std::initializer_list<std::string_view> keys) {
  for (auto&& [k, v] : t) {
    if (std::find(keys.begin(), keys.end(), k.str()) != keys.end()) continue;
    std::string list;
    for (std::string_view allowed : keys) list += fmt::format("{}'{}'", list.empty() ? "" : ", ", allowed);
    fail(source, &v, section + "." + std::string(k.str()), fmt::format("unknown key '{}'; expected one of {}", k.str(), list));
  }
}

bool close(double a, double b, double rel) { return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)); }

std::string orientation_of(const setup::Case& c) {
  if (!c.workpiece.fibers) return "";
  switch (c.workpiece.fibers->orientation) {
    case setup::FiberOrientation::transversal: return "transversal";
    case setup::FiberOrientation::normal: return "normal";
    case setup::FiberOrientation::longitudinal: return "longitudinal";
    case setup::FiberOrientation::vector: break;
  }
  return "vector";
}

std::string csv_header(const Calibration& c, const std::vector<ResolvedVariant>& cases) {
  std::string h = "evaluation";
  for (const Parameter& p : c.settings.parameters) h += "," + p.key;
  h += ",objective,status";
  for (const ResolvedVariant& v : cases) h += "," + v.variant.name + "_" + c.settings.metric;
  return h;
}

std::string csv_text(const Calibration& c, const std::vector<ResolvedVariant>& cases,
                     const std::vector<Evaluation>& evaluations) {
  std::string out = "# scribesph calibrate: one row per evaluation; parameters in their units (see the file's\n"
                    "# [[parameter]] unit), simulated values per case. A rerun replays these rows.\n";
  out += csv_header(c, cases) + "\n";
  for (const Evaluation& e : evaluations) {
    out += fmt::format("{}", e.index);
    for (double p : e.parameters) out += fmt::format(",{}", p);
    out += fmt::format(",{},{}", e.objective, e.status == "replayed" ? "done" : e.status);
    for (const auto& s : e.simulated) out += s ? fmt::format(",{}", *s) : ",";
    out += "\n";
  }
  return out;
}

std::vector<Evaluation> read_recorded(const fs::path& file, const Calibration& c, const std::vector<ResolvedVariant>& cases) {
  std::vector<Evaluation> recorded;
  if (!fs::exists(file)) return recorded;
  const analysis::CsvTable t = analysis::CsvTable::read(file);
  std::string header;
  for (const std::string& col : t.columns()) header += (header.empty() ? "" : ",") + col;
  if (header != csv_header(c, cases)) {
    throw InputError(fmt::format("{}: recorded by a calibration with other parameters or cases (header '{}'); move "
                                 "it away or choose another --out", file.string(), header));
  }
  const std::size_t n = c.settings.parameters.size();
  for (std::size_t r = 0; r < t.rows(); ++r) {
    Evaluation e;
    e.index = static_cast<int>(t.number(r, 0));
    for (std::size_t i = 0; i < n; ++i) e.parameters.push_back(t.number(r, 1 + i));
    e.objective = t.number(r, 1 + n);
    e.status = t.text(r, 2 + n);
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const std::size_t col = 3 + n + k;
      e.simulated.push_back(t.text(r, col).empty() ? std::nullopt : std::optional<double>(t.number(r, col)));
    }
    recorded.push_back(std::move(e));
  }
  return recorded;
}

std::string result_markdown(const Calibration& c, const CalibrationResult& r, const std::vector<ResolvedVariant>& cases) {
  const Evaluation& best = r.evaluations[r.best];
  std::string out = fmt::format("# Calibration: {}\n\n{} evaluations ({}); best: evaluation {}, objective {} = {:.6g}{}.\n\n",
                                c.study.name, r.evaluations.size(), r.stop_reason, best.index,
                                c.settings.objective == Objective::rms ? "RMS error" : "mean relative error",
                                best.objective, c.settings.objective == Objective::rms ? " N" : "");
  out += "| parameter | min | max | start | best |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < c.settings.parameters.size(); ++i) {
    const Parameter& p = c.settings.parameters[i];
    const std::string u = p.unit.empty() ? "" : " " + p.unit;
    out += fmt::format("| `{}` | {:g}{} | {:g}{} | {:g}{} | {:.6g}{} |\n", p.key, p.min, u, p.max, u, p.start, u,
                       best.parameters[i], u);
  }
  out += fmt::format("\n| case | measured F_n (N) | rows | simulated {} | error (N) | relative error |\n|---|---|---|---|---|---|\n",
                     c.settings.metric);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const CaseTarget& t = r.targets[k];
    const std::optional<double> s = best.simulated[k];
    if (s) {
      out += fmt::format("| {} | {:.4g} | {} | {:.4g} | {:+.4g} | {:+.2f} % |\n", t.variant, t.measured_fn, t.rows, *s,
                         *s - t.measured_fn, 100.0 * (*s - t.measured_fn) / t.measured_fn);
    } else {
      out += fmt::format("| {} | {:.4g} | {} | – (failed) | – | – |\n", t.variant, t.measured_fn, t.rows);
    }
  }
  return out;
}

}  // namespace

std::string Parameter::set_argument(double value) const {
  if (unit.empty()) return fmt::format("{}={}", key, value);
  return fmt::format("{}=\"{} {}\"", key, value, unit);
}

Calibration read_calibration(const fs::path& file, const std::vector<std::string>& extra_set) {
  Calibration c;
  c.study = read_study(file, extra_set);
  const toml::table root = toml::parse_file(file.string());  // read_study has checked the syntax
  const std::string source = file.string();
  const toml::node* head_node = root.get("calibration");
  if (head_node == nullptr || !head_node->is_table()) {
    fail(source, head_node, "calibration", "missing; a calibration file needs a [calibration] table");
  }
  const toml::table& head = *head_node->as_table();
  allow_only(source, head, "calibration", {"measured", "objective", "algorithm", "max_evaluations", "x_tolerance", "metric"});
  CalibrationSettings& s = c.settings;
  const std::string measured = string_at(source, head, "measured", "calibration.measured", "");
  if (measured.empty()) fail(source, &head, "calibration.measured", "missing; name the table of measured peaks");
  s.measured = file.parent_path() / measured;
  s.objective = choice_at(source, head, "objective", "calibration.objective",
                          {{"rms", Objective::rms}, {"mean_relative", Objective::mean_relative}}, Objective::rms);
  s.algorithm = choice_at(source, head, "algorithm", "calibration.algorithm",
                          {{"bobyqa", Algorithm::bobyqa}, {"nelder_mead", Algorithm::nelder_mead}}, Algorithm::bobyqa);
  const double max_eval = number_at(source, head, "max_evaluations", "calibration.max_evaluations", 30.0);
  if (max_eval < 1 || max_eval != std::floor(max_eval)) {
    fail(source, head.get("max_evaluations"), "calibration.max_evaluations", "expected a whole number >= 1");
  }
  s.max_evaluations = static_cast<int>(max_eval);
  s.x_tolerance = number_at(source, head, "x_tolerance", "calibration.x_tolerance", 1e-3);
  if (!(s.x_tolerance > 0.0 && s.x_tolerance < 1.0)) {
    fail(source, head.get("x_tolerance"), "calibration.x_tolerance", "must be in (0, 1) (a fraction of each range)");
  }
  s.metric = string_at(source, head, "metric", "calibration.metric", "peak_fn_N");

  const toml::node* params = root.get("parameter");
  const toml::array* list = params ? params->as_array() : nullptr;
  if (list == nullptr || !list->is_array_of_tables() || list->empty()) {
    fail(source, params, "parameter", "missing; give one [[parameter]] table per parameter to identify");
  }
  std::size_t index = 0;
  for (const toml::node& entry : *list) {
    const std::string name = fmt::format("parameter[{}]", index++);
    const toml::table& t = *entry.as_table();
    allow_only(source, t, name, {"key", "min", "max", "start", "unit"});
    Parameter p;
    p.key = string_at(source, t, "key", name + ".key", "");
    if (p.key.empty()) fail(source, &entry, name + ".key", "missing; the case key to identify, e.g. \"tool.friction\"");
    p.min = number_at(source, t, "min", name + ".min", std::nullopt);
    p.max = number_at(source, t, "max", name + ".max", std::nullopt);
    if (!(p.max > p.min)) fail(source, t.get("max"), name + ".max", "must be greater than min");
    p.start = number_at(source, t, "start", name + ".start", 0.5 * (p.min + p.max));
    if (p.start < p.min || p.start > p.max) fail(source, t.get("start"), name + ".start", "must lie between min and max");
    p.unit = string_at(source, t, "unit", name + ".unit", "");
    s.parameters.push_back(std::move(p));
  }
  c.measured = analysis::read_measured_peaks(s.measured);
  return c;
}

std::vector<CaseTarget> match_cases(const std::vector<ResolvedVariant>& cases,
                                    const std::vector<analysis::MeasuredPeak>& measured, const std::string& source) {
  std::vector<CaseTarget> targets;
  for (const ResolvedVariant& v : cases) {
    const setup::Case& c = v.resolved;
    if (c.grains.empty()) {
      throw InputError(fmt::format("{}: variant '{}': the case has no [tool], so no force to compare", source, v.variant.name));
    }
    const setup::GrainSettings& grain = c.grains.front();
    const double speed = grain.speed;
    const double depth = grain.start ? -grain.start->z : grain.depth_of_cut;
    const std::string orientation = orientation_of(c);
    CaseTarget t;
    t.variant = v.variant.name;
    double sum = 0.0;
    for (const analysis::MeasuredPeak& m : measured) {
      if (!close(m.speed, speed, 1e-6) || !close(m.depth_of_cut, depth, 1e-3)) continue;
      if (!m.orientation.empty() && !orientation.empty() && m.orientation != orientation) continue;
      sum += m.fn;
      ++t.rows;
    }
    if (t.rows == 0) {
      throw InputError(fmt::format("{}: variant '{}' (speed {:g} m/s, depth of cut {:g} um{}{}) matches no row of the "
                                   "measured table", source, v.variant.name, speed, depth * 1e6,
                                   orientation.empty() ? "" : ", orientation ", orientation));
    }
    t.measured_fn = sum / t.rows;
    targets.push_back(t);
  }
  return targets;
}

double objective_value(Objective objective, const std::vector<double>& simulated, const std::vector<double>& measured) {
  double sum = 0.0;
  for (std::size_t k = 0; k < simulated.size(); ++k) {
    const double e = simulated[k] - measured[k];
    sum += objective == Objective::rms ? e * e : std::abs(e) / std::abs(measured[k]);
  }
  const double mean = sum / static_cast<double>(simulated.size());
  return objective == Objective::rms ? std::sqrt(mean) : mean;
}

namespace {

// The study's cases with the parameters set to `values` (in their units).
std::vector<ResolvedVariant> cases_at(const Calibration& c, const std::vector<double>& values) {
  const std::vector<Parameter>& params = c.settings.parameters;
  Study s = c.study;
  for (Variant& v : s.variants) {
    for (std::size_t i = 0; i < params.size(); ++i) v.set.push_back(params[i].set_argument(values[i]));
  }
  return resolve_variants(s);
}

// The objective at a point of the unit cube the optimiser works in: replayed from calibration.csv
// when an earlier run of the calibration recorded it, else computed by running all the cases, and
// recorded. Every evaluation is appended to result.evaluations.
class Evaluator {
 public:
  Evaluator(const Calibration& c, const fs::path& out, const RunnerOptions& runner,
            const std::vector<ResolvedVariant>& start_cases, CalibrationResult& result)
      : c_(c), params_(c.settings.parameters), out_(out), record_file_(out / "calibration.csv"),
        start_cases_(start_cases), result_(result), runner_(runner) {
    for (const CaseTarget& t : result.targets) measured_.push_back(t.measured_fn);
    // A failed evaluation gets a penalty above anything seen, so the optimiser turns away from it
    // without the infinities that would break BOBYQA's quadratic model.
    zero_error_ = objective_value(c.settings.objective, std::vector<double>(measured_.size(), 0.0), measured_);
    recorded_ = read_recorded(record_file_, c, start_cases);
    runner_.quiet = true;
    runner_.plot_runs = false;  // an evaluation's runs are looked at through the tables, not one by one
  }

  double operator()(const double* x) {
    std::vector<double> values(params_.size());
    for (std::size_t i = 0; i < params_.size(); ++i) {
      values[i] = params_[i].min + x[i] * (params_[i].max - params_[i].min);
    }
    const std::size_t k = result_.evaluations.size();
    return k < recorded_.size() ? replay(recorded_[k], values) : run(static_cast<int>(k + 1), values);
  }

 private:
  double replay(Evaluation e, const std::vector<double>& values) {
    for (std::size_t i = 0; i < params_.size(); ++i) {
      if (!close(e.parameters[i], values[i], 1e-12)) {
        throw InputError(fmt::format("{}: evaluation {} was recorded at {} = {}, but the optimiser now asks for "
                                     "{}: the settings changed; move the file away or choose another --out",
                                     record_file_.string(), e.index, params_[i].key, e.parameters[i], values[i]));
      }
    }
    e.status = "replayed";
    result_.evaluations.push_back(e);
    std::fprintf(stderr, "scribesph calibrate: evaluation %d replayed from %s: objective %.6g\n", e.index,
                 record_file_.c_str(), e.objective);
    return e.objective;
  }

  double run(int index, const std::vector<double>& values) {
    Evaluation e;
    e.index = index;
    e.parameters = values;
    const std::vector<VariantResult> runs =
        run_variants(cases_at(c_, values), out_ / "evaluations" / fmt::format("{:04}", e.index), runner_);
    std::vector<double> simulated;
    bool ok = true;
    for (const VariantResult& r : runs) {
      const std::string& metric = c_.settings.metric;
      std::optional<double> v;
      if (r.summary.is_object() && r.summary.contains(metric) && r.summary[metric].is_number()) {
        v = r.summary[metric].get<double>();
      }
      ok = ok && v.has_value();
      e.simulated.push_back(v);
      simulated.push_back(v.value_or(0.0));
    }
    if (ok) {
      e.objective = objective_value(c_.settings.objective, simulated, measured_);
      e.status = "done";
    } else {
      double worst = zero_error_;
      for (const Evaluation& prior : result_.evaluations) worst = std::max(worst, prior.objective);
      e.objective = 2.0 * worst;
      e.status = "failed";
    }
    result_.evaluations.push_back(e);
    io::write_file_atomically(record_file_, csv_text(c_, start_cases_, result_.evaluations));
    std::string text;
    for (std::size_t i = 0; i < params_.size(); ++i) {
      text += fmt::format("{}{} = {:.6g}", i ? ", " : "", params_[i].key, values[i]);
    }
    std::fprintf(stderr, "scribesph calibrate: evaluation %d: %s: objective %.6g%s\n", e.index, text.c_str(),
                 e.objective, ok ? "" : " (a run failed: penalised)");
    return e.objective;
  }

  const Calibration& c_;
  const std::vector<Parameter>& params_;
  fs::path out_, record_file_;
  const std::vector<ResolvedVariant>& start_cases_;
  CalibrationResult& result_;
  RunnerOptions runner_;
  std::vector<double> measured_;
  double zero_error_ = 0.0;
  std::vector<Evaluation> recorded_;
};

// Minimises `evaluate` over the unit cube from `x` (which ends at the optimum) with NLopt; an
// exception of `evaluate` stops the optimiser and is rethrown here.
nlopt_result minimise(const CalibrationSettings& s, int max_evaluations, Evaluator& evaluate, std::vector<double>& x) {
  struct Context {
    Evaluator* f;
    std::exception_ptr error;
    nlopt_opt opt;
    bool squared;
  };
  const std::size_t n = x.size();
  // BOBYQA needs at least two variables; with one, Nelder-Mead (a 1-D simplex) does the work.
  nlopt_algorithm algorithm = s.algorithm == Algorithm::bobyqa && n >= 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_NELDERMEAD;
  nlopt_opt opt = nlopt_create(algorithm, static_cast<unsigned>(n));
  Context ctx{&evaluate, nullptr, opt, s.objective == Objective::rms};
  const std::vector<double> lower(n, 0.0), upper(n, 1.0), step(n, 0.25);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_initial_step(opt, step.data());
  nlopt_set_xtol_abs1(opt, s.x_tolerance);
  nlopt_set_maxeval(opt, max_evaluations);
  nlopt_set_min_objective(
      opt,
      [](unsigned, const double* x, double*, void* data) -> double {
        auto* context = static_cast<Context*>(data);
        try {
          const double value = (*context->f)(x);
          // The RMS error is minimised as its square, the mean squared error: the same minimiser, but
          // smooth at a perfect fit, where BOBYQA's quadratic model then is exact.
          return context->squared ? value * value : value;
        } catch (...) {
          // Exceptions must not cross NLopt's C frames: keep it and stop the optimiser.
          context->error = std::current_exception();
          nlopt_force_stop(context->opt);
          return 0.0;
        }
      },
      &ctx);
  double best_value = 0.0;
  const nlopt_result status = nlopt_optimize(opt, x.data(), &best_value);
  nlopt_destroy(opt);
  if (ctx.error) std::rethrow_exception(ctx.error);
  return status;
}

// Why the optimiser stopped, for result.md; RunError when it failed.
std::string stop_reason(nlopt_result status) {
  switch (status) {
    case NLOPT_MAXEVAL_REACHED: return "stopped at the evaluation limit";
    case NLOPT_XTOL_REACHED: return "converged: the parameters moved less than x_tolerance";
    case NLOPT_FTOL_REACHED: return "converged: the objective changed less than its tolerance";
    case NLOPT_SUCCESS: return "converged";
    default:
      if (status < 0) throw RunError(fmt::format("the optimiser failed: {}", nlopt_result_to_string(status)));
      return nlopt_result_to_string(status);
  }
}

// calibration.csv (what the optimiser asked for, replayed rows included: they stay as they were),
// result.md and calibration.json.
void write_results(const Calibration& c, const fs::path& out, const CalibrationResult& result,
                   const std::vector<ResolvedVariant>& start_cases) {
  const std::vector<Parameter>& params = c.settings.parameters;
  io::write_file_atomically(out / "calibration.csv", csv_text(c, start_cases, result.evaluations));
  io::write_file_atomically(out / "result.md", result_markdown(c, result, start_cases));
  nlohmann::json j;
  const Evaluation& best = result.evaluations[result.best];
  j["best_evaluation"] = best.index;
  j["objective"] = best.objective;
  j["objective_kind"] = c.settings.objective == Objective::rms ? "rms_N" : "mean_relative";
  j["evaluations"] = result.evaluations.size();
  j["stop_reason"] = result.stop_reason;
  for (std::size_t i = 0; i < params.size(); ++i) j["parameters"][params[i].key] = best.parameters[i];
  io::write_json(out / "calibration.json", j);
}

}  // namespace

CalibrationResult calibrate(const Calibration& c, const CalibrationOptions& options) {
  const fs::path out = options.output.empty() ? c.study.output : options.output;
  fs::create_directories(out);
  const std::vector<Parameter>& params = c.settings.parameters;

  // The cases at the start values: checked, and matched to the table, before anything runs.
  std::vector<double> start;
  for (const Parameter& p : params) start.push_back(p.start);
  const std::vector<ResolvedVariant> start_cases = cases_at(c, start);
  CalibrationResult result;
  result.targets = match_cases(start_cases, c.measured, c.study.source);
  Evaluator evaluate(c, out, options.runner, start_cases, result);

  std::vector<double> x(params.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = (params[i].start - params[i].min) / (params[i].max - params[i].min);
  const int max_evaluations = options.max_evaluations.value_or(c.settings.max_evaluations);
  result.stop_reason = stop_reason(minimise(c.settings, max_evaluations, evaluate, x));
  if (result.evaluations.empty()) throw RunError("the optimiser made no evaluation");
  for (std::size_t k = 1; k < result.evaluations.size(); ++k) {
    if (result.evaluations[k].objective < result.evaluations[result.best].objective) result.best = k;
  }
  write_results(c, out, result, start_cases);
  return result;
}

}  // namespace scribesph::study
