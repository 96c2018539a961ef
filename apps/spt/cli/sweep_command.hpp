#pragma once
// The `sweep` and `merge` commands of mcmotion-spt (docs/sweeps.md). Compiled on their own; the study
// itself (checking a configuration against the model and Ipopt, solving a case) comes in as Hooks from
// mcmotion_spt.cpp, so this file needs neither.
#include <CLI/CLI.hpp>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <mcmotion/spt/config.hpp>
#include <mcmotion/spt/sweep_run.hpp>

namespace mcmotion::spt {
namespace sweep {

struct Hooks {
  /// Every check of a configuration before anything runs (spt::check_config); throws std::invalid_argument.
  std::function<void(const Config&)> check;
  /// Runs the study of one case into `folder`, with start files per scenario; returns the study's exit
  /// code. `stop` turning true (SIGTERM, SIGINT: scancel, a Slurm time limit) ends the solve at its next
  /// iteration and skips the scenarios not started.
  std::function<int(const Config&, const std::vector<std::string>& scenarios, const std::string& folder,
                    const std::map<std::string, std::string>& initial_for, bool quiet,
                    const std::function<bool()>& stop)>
      run_case;
};

struct Command {
  CLI::App* sweep = nullptr;
  CLI::App* merge = nullptr;
  std::string file, output;
  int jobs = 1;
  std::optional<int> threads;
  std::optional<long> case_index;  ///< checked >= 0 (CLI11 would wrap -1 into a size_t)
  std::optional<std::string> warm_from;
  std::optional<long> warm_from_case;  ///< the source by index (-1: none): what the runner and Slurm pass
  bool slurm = false, chain = false, yes = false, dry_run = false, rerun_failed = false, quiet = false,
       no_figures = false;
  std::size_t max_cases = 500;
  SlurmOptions slurm_options;
  std::string merge_dir;
  std::string heatmap;  ///< "A,B": the heat map's two axes (plot_sweep.py --heatmap)
};

/// Adds `sweep` and `merge` to the program's command line.
void add_commands(CLI::App& app, Command& cmd);
/// Runs the command that was parsed (sweep or merge); returns the exit code.
int run_command(const Command& cmd, const Hooks& hooks);

}  // namespace sweep
}  // namespace mcmotion::spt
