#pragma once
// The force-history plot a run writes at its end (forces.png), drawn by scripts/plot_forces.py with
// Debian's /usr/bin/python3 and matplotlib. The plot is a convenience, not a result: when Python,
// matplotlib or the script is missing the run still succeeds and says why there is no plot.
#include <filesystem>
#include <string>
#include <vector>

namespace scribesph::driver {

// The plotting script: $SCRIBESPH_SCRIPTS/plot_forces.py, else next to the executable
// (../share/scribesph/scripts, ../scripts, ../../scripts), else the source tree's scripts/.
std::filesystem::path find_script(const std::string& name);

// Runs Debian's /usr/bin/python3 (python3 on PATH when it is missing) on scripts/<name> with `args`,
// its stdout and stderr into `log` (with an empty `log` its stdout is discarded and its stderr is
// ours, so that its error message reaches the user). Returns an empty string on
// success, otherwise the reason it did not run or did not succeed.
std::string run_python_script(const std::string& name, const std::vector<std::string>& args,
                              const std::filesystem::path& log);

// Runs the script on `forces_csv`, writing `png`. Returns an empty string on success, otherwise the
// reason there is no plot.
std::string plot_forces(const std::filesystem::path& forces_csv, const std::filesystem::path& png,
                        const std::string& title);

}  // namespace scribesph::driver
