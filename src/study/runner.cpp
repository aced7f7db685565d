#include "study/runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include "core/error.hpp"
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
                int threads, bool plot, bool resume) {
  std::vector<std::string> args{program.string(), "run"};
  if (resume) {
    args.insert(args.end(), {"--restart", dir.string()});
  } else {
    args.insert(args.end(), {rv.variant.base.string(), "--out", dir.string()});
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
  const std::vector<std::string> set = realisation_set(*study.ensemble, r, base.resolved);
  v.set.insert(v.set.end(), set.begin(), set.end());
  return resolve(study, v);
}

}  // namespace

// With [ensemble], realisation by realisation (r1 of every variant, then r2, ...): a study stopped at
// any point holds complete pairs for the trends, and the intervals narrow as it goes on.
std::vector<ResolvedVariant> resolve_variants(const Study& study) {
  std::vector<ResolvedVariant> base;
  for (const Variant& v : study.variants) base.push_back(resolve(study, v));
  if (!study.ensemble) return base;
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
  return out;
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nullptr;  // a torn or foreign file counts as not there
  }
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

std::vector<VariantResult> run_variants(const std::vector<ResolvedVariant>& variants, const fs::path& output,
                                        const RunnerOptions& options) {
  const fs::path program = options.program.empty() ? self_executable() : options.program;
  fs::create_directories(output / "logs");
  std::vector<VariantResult> results(variants.size());
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    results[i].name = variants[i].variant.name;
    results[i].directory = output / results[i].name;
    if (options.rerun || !take_if_done(variants[i], options, results[i])) pending.push_back(i);
  }

  std::map<pid_t, Child> running;
  std::size_t next = 0;
  const int jobs = std::max(1, options.jobs);
  while (next < pending.size() || !running.empty()) {
    while (next < pending.size() && static_cast<int>(running.size()) < jobs) {
      const std::size_t i = pending[next++];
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
      Child c{spawn_run(program, variants[i], r.directory, log, options.threads, options.plot_runs, resume), i,
              std::chrono::steady_clock::now()};
      if (!options.quiet) {
        std::fprintf(stderr, "scribesph study: %s: %s (log %s)\n", r.name.c_str(),
                     resume ? "resumed from its checkpoint" : "started", log.c_str());
      }
      running[c.pid] = c;
    }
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
    VariantResult& r = results[c.index];
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
    r.summary = read_json(r.directory / "summary.json");
    if (r.exit_code == 0 && r.summary.is_object()) {
      r.status = VariantStatus::done;
      io::write_json(r.directory / variant_record_name, record_of(variants[c.index].variant));
      if (!options.archive.empty()) archive_run(options.archive, variants[c.index], r.directory);
    } else {
      r.status = VariantStatus::failed;
      r.summary = nullptr;
    }
    if (!options.quiet) {
      std::fprintf(stderr, "scribesph study: %s: %s in %.1f s%s\n", r.name.c_str(),
                   r.status == VariantStatus::done ? "finished" : "FAILED", wall,
                   r.status == VariantStatus::done
                       ? ""
                       : fmt::format(" (exit {}; see {})", r.exit_code,
                                     (output / "logs" / (r.name + ".log")).string()).c_str());
    }
  }
  return results;
}

}  // namespace scribesph::study
