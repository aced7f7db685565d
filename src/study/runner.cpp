#include "study/runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>

#include "core/error.hpp"
#include "driver/continuation.hpp"
#include "io/atomic_file.hpp"
#include "io/case_reader.hpp"
#include "io/checkpoint.hpp"
#include "io/json_writer.hpp"
#include "study/archive.hpp"
#include "study/ensemble.hpp"

extern char** environ;

namespace scribesph::study {
namespace fs = std::filesystem;
namespace {

std::string column_value(const toml::table& table, const std::string& key) {
  const toml::node_view<const toml::node> n = table.at_path(key);
  if (!n) return "";
  return value_label(*n.node());
}

nlohmann::json record_of(const Variant& v) {
  nlohmann::json j;
  j["name"] = v.name;
  j["base"] = fs::weakly_canonical(v.base).string();
  j["set"] = v.set;
  return j;
}

struct Child {
  pid_t pid = -1;
  std::size_t index = 0;
  std::chrono::steady_clock::time_point start;
};

// A fresh run: the base case with the variant's overrides into `dir`. A resumed one: the checkpoint
// in `dir` continued (its case is the checkpoint's own, checked by can_resume), the log appended to.
pid_t spawn_run(const fs::path& program, const ResolvedVariant& rv, const fs::path& dir, const fs::path& log,
                int threads, bool plot, bool resume, const fs::path& continue_from) {
  std::vector<std::string> args{program.string(), "run"};
  if (resume) {
    args.insert(args.end(), {"--restart", dir.string()});
  } else {
    args.insert(args.end(), {rv.variant.base.string(), "--out", dir.string()});
    if (!continue_from.empty()) args.insert(args.end(), {"--continue-from", continue_from.string()});
  }
  args.insert(args.end(), {"--threads", std::to_string(threads), "--quiet"});
  if (!plot) args.push_back("--no-plot");
  for (const std::string& s : resume ? std::vector<std::string>{} : rv.variant.set) {
    args.push_back("--set");
    args.push_back(s);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | (resume ? O_APPEND : O_TRUNC),
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int err = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) {
    throw RunError(fmt::format("cannot start '{}': {}", program.string(), std::strerror(err)));
  }
  return pid;
}

}  // namespace

namespace {

// A variant finished in its folder or in the archive: `r` takes its summary (and the archive a copy
// of a finished run it lacks). False when the variant must run.
bool take_if_done(const ResolvedVariant& v, const RunnerOptions& options, VariantResult& r) {
  const bool archiving = !options.archive.empty();
  if (is_finished(r.directory, v.variant)) {
    if (archiving && !is_archived(options.archive, v)) archive_run(options.archive, v, r.directory);
    if (!options.quiet) std::fprintf(stderr, "scribesph study: %s: finished before, skipped\n", r.name.c_str());
  } else if (archiving && is_archived(options.archive, v)) {
    r.directory = options.archive / r.name;
    if (!options.quiet) std::fprintf(stderr, "scribesph study: %s: in the archive, skipped\n", r.name.c_str());
  } else {
    return false;
  }
  r.status = VariantStatus::skipped;
  r.summary = read_json(r.directory / "summary.json");
  return true;
}

}  // namespace

std::string_view status_name(VariantStatus s) {
  switch (s) {
    case VariantStatus::done: return "done";
    case VariantStatus::skipped: return "skipped";
    case VariantStatus::failed: return "failed";
  }
  return "failed";
}

fs::path self_executable() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RunError("cannot find this program's path (/proc/self/exe); pass --runner");
  return p;
}

namespace {

ResolvedVariant resolve(const Study& study, const Variant& v) {
  ResolvedVariant rv;
  rv.variant = v;
  try {
    toml::table table = io::load_case_table(v.base);
    io::apply_overrides(table, v.set, v.base.string());
    for (const std::string& key : study.columns) rv.values.push_back(column_value(table, key));
    rv.resolved = io::read_case(table, v.base.string());
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}:{}: variant '{}': {}", study.source, v.line, v.name, e.what()));
  }
  return rv;
}

// Realisation r of one variant (study/ensemble.hpp): its own run `<variant>_r<k>`.
ResolvedVariant realisation_of(const Study& study, const ResolvedVariant& base, const Realisation& r) {
  Variant v = base.variant;
  v.name = fmt::format("{}_r{}", base.variant.name, r.k);
  v.ensemble_of = base.variant.name;
  v.realisation = r.k;
  if (!v.continue_from.empty()) v.continue_from = fmt::format("{}_r{}", v.continue_from, r.k);
  const std::vector<std::string> set = realisation_set(*study.ensemble, r, base.resolved);
  v.set.insert(v.set.end(), set.begin(), set.end());
  return resolve(study, v);
}

}  // namespace

namespace {

// The runs other runs continue (`continue_from`) write their end state, and each continued run's
// case may continue its source's (driver::check_continues), checked before anything runs.
void link_passes(const Study& study, std::vector<ResolvedVariant>& runs) {
  for (ResolvedVariant& next : runs) {
    if (next.variant.continue_from.empty()) continue;
    const std::size_t s = source_index(runs, next);
    ResolvedVariant& first = runs[s];
    if (!first.resolved.output.final_state) {
      Variant v = first.variant;
      v.set.push_back("output.final_state=true");
      first = resolve(study, v);
    }
    try {
      driver::check_continues(first.resolved, next.resolved, first.variant.base.string());
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}:{}: variant '{}' (continue_from = \"{}\"): {}", study.source, next.variant.line,
                                   next.variant.name, first.variant.name, e.what()));
    }
  }
}

}  // namespace

std::size_t source_index(const std::vector<ResolvedVariant>& runs, const ResolvedVariant& next) {
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].variant.name == next.variant.continue_from) return i;
  }
  throw std::logic_error("source_index: the study has no run '" + next.variant.continue_from + "'");
}

// With [ensemble], realisation by realisation (r1 of every variant, then r2, ...): a study stopped at
// any point holds complete pairs for the trends, and the intervals narrow as it goes on.
std::vector<ResolvedVariant> resolve_variants(const Study& study) {
  std::vector<ResolvedVariant> base;
  for (const Variant& v : study.variants) base.push_back(resolve(study, v));
  if (!study.ensemble) {
    link_passes(study, base);
    return base;
  }
  for (const ResolvedVariant& b : base) {
    try {
      check_realisations(*study.ensemble, b.resolved);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}:{}: variant '{}': {}", study.source, study.ensemble->line, b.variant.name,
                                   e.what()));
    }
  }
  std::vector<ResolvedVariant> out;
  for (const Realisation& r : make_realisations(*study.ensemble)) {
    for (const ResolvedVariant& b : base) out.push_back(realisation_of(study, b, r));
  }
  link_passes(study, out);
  return out;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

nlohmann::json read_summary(const fs::path& directory) { return read_json(directory / "summary.json"); }

bool is_finished(const fs::path& directory, const Variant& variant) {
  const nlohmann::json record = read_json(directory / variant_record_name);
  if (record.is_null() || record != record_of(variant)) return false;
  return read_json(directory / "summary.json").is_object();
}

bool can_resume(const fs::path& directory, const ResolvedVariant& variant) {
  std::error_code ec;
  if (!fs::is_regular_file(directory / io::checkpoint_file_name, ec)) return false;
  const std::string written = read_text(directory / "case.toml");
  if (written.empty()) return false;
  // The run writes its resolved case with the output folder it was given (--out): compare like that.
  setup::Case c = variant.resolved;
  c.output.directory = directory.string();
  return written == io::write_resolved_case(c);
}

namespace {

// Which runs may start: each continued pass after the run it continues, which must have left its
// end state; a source found finished without it (an archived run keeps no final_state.bin) runs
// again, into the study's folder.
class Schedule {
 public:
  Schedule(const std::vector<ResolvedVariant>& variants, const fs::path& output, const RunnerOptions& options,
           std::vector<VariantResult>& results)
      : results_(results), source_(variants.size()), waiting_(variants.size(), false) {
    for (std::size_t i = 0; i < variants.size(); ++i) {
      results[i].name = variants[i].variant.name;
      results[i].directory = output / results[i].name;
      if (!variants[i].variant.continue_from.empty()) source_[i] = source_index(variants, variants[i]);
      waiting_[i] = options.rerun || !take_if_done(variants[i], options, results[i]);
    }
    for (std::size_t i = variants.size(); i-- > 0;) {
      if (!waiting_[i] || !source_[i]) continue;
      const std::size_t s = *source_[i];
      std::error_code ec;
      if (!waiting_[s] && !fs::is_regular_file(results[s].directory / io::final_state_file_name, ec)) {
        waiting_[s] = true;
        results[s].directory = output / results[s].name;
        results[s].status = VariantStatus::failed;
      }
    }
  }

  // The next run to start (in the study's order), or none while every waiting one waits for a run
  // still going. A pass whose source failed fails without running.
  std::optional<std::size_t> next(const std::vector<bool>& running) {
    for (std::size_t i = 0; i < waiting_.size(); ++i) {
      if (!waiting_[i]) continue;
      if (source_[i]) {
        const std::size_t s = *source_[i];
        if (waiting_[s] || running[s]) continue;
        if (results_[s].status == VariantStatus::failed) {
          waiting_[i] = false;
          results_[i].status = VariantStatus::failed;
          std::fprintf(stderr, "scribesph study: %s: not run: the run it continues (%s) failed\n",
                       results_[i].name.c_str(), results_[s].name.c_str());
          continue;
        }
      }
      waiting_[i] = false;
      return i;
    }
    return std::nullopt;
  }
  bool any_waiting() const { return std::find(waiting_.begin(), waiting_.end(), true) != waiting_.end(); }
  // The folder a continued pass starts from (empty: a fresh workpiece).
  fs::path continue_from(std::size_t i) const { return source_[i] ? results_[*source_[i]].directory : fs::path(); }

 private:
  std::vector<VariantResult>& results_;
  std::vector<std::optional<std::size_t>> source_;
  std::vector<bool> waiting_;
};

// A finished child: its status, its record and archive copy, the line on stderr.
void finish(const ResolvedVariant& variant, const fs::path& output, const RunnerOptions& options, int status,
            double wall, VariantResult& r) {
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.summary = read_json(r.directory / "summary.json");
  if (r.exit_code == 0 && r.summary.is_object()) {
    r.status = VariantStatus::done;
    io::write_json(r.directory / variant_record_name, record_of(variant.variant));
    if (!options.archive.empty()) archive_run(options.archive, variant, r.directory);
  } else {
    r.status = VariantStatus::failed;
    r.summary = nullptr;
  }
  if (!options.quiet) {
    std::fprintf(stderr, "scribesph study: %s: %s in %.1f s%s\n", r.name.c_str(),
                 r.status == VariantStatus::done ? "finished" : "FAILED", wall,
                 r.status == VariantStatus::done
                     ? ""
                     : fmt::format(" (exit {}; see {})", r.exit_code, (output / "logs" / (r.name + ".log")).string())
                           .c_str());
  }
}

}  // namespace

std::vector<VariantResult> run_variants(const std::vector<ResolvedVariant>& variants, const fs::path& output,
                                        const RunnerOptions& options) {
  const fs::path program = options.program.empty() ? self_executable() : options.program;
  fs::create_directories(output / "logs");
  std::vector<VariantResult> results(variants.size());
  Schedule schedule(variants, output, options, results);
  std::map<pid_t, Child> running;
  std::vector<bool> is_running(variants.size(), false);
  const int jobs = std::max(1, options.jobs);
  while (schedule.any_waiting() || !running.empty()) {
    while (static_cast<int>(running.size()) < jobs) {
      const std::optional<std::size_t> next = schedule.next(is_running);
      if (!next) break;
      const std::size_t i = *next;
      VariantResult& r = results[i];
      // A folder without a matching record holds an interrupted or outdated run: an interrupted run of
      // the same case continues from its checkpoint, anything else starts afresh.
      const bool resume = !options.rerun && can_resume(r.directory, variants[i]);
      if (!resume) {
        std::error_code ec;
        fs::remove_all(r.directory, ec);
        if (ec) throw RunError(fmt::format("cannot clear '{}': {}", r.directory.string(), ec.message()));
      }
      const fs::path log = output / "logs" / (r.name + ".log");
      Child c{spawn_run(program, variants[i], r.directory, log, options.threads, options.plot_runs, resume,
                        schedule.continue_from(i)),
              i, std::chrono::steady_clock::now()};
      if (!options.quiet) {
        std::fprintf(stderr, "scribesph study: %s: %s (log %s)\n", r.name.c_str(),
                     resume ? "resumed from its checkpoint" : "started", log.c_str());
      }
      running[c.pid] = c;
      is_running[i] = true;
    }
    if (running.empty()) break;  // every waiting run waits on one that failed
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw RunError(fmt::format("waiting for the runs: {}", std::strerror(errno)));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    const Child c = it->second;
    running.erase(it);
    is_running[c.index] = false;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
    finish(variants[c.index], output, options, status, wall, results[c.index]);
  }
  return results;
}

}  // namespace scribesph::study
