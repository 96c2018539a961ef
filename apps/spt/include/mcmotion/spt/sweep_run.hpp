#pragma once
// Running a sweep's cases (docs/sweeps.md): locks, child processes (`--jobs`, one `--case I` process per
// case), the Slurm array and merge job (`--slurm`), and the merge (summary, CSV, figures). POSIX only.
#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>

#include <mcmotion/spt/sweep_summary.hpp>

extern char** environ;

namespace mcmotion::spt {
namespace sweep {

/// This program's own file (what children and Slurm tasks run).
std::string self_executable();

/// The full path of `program` on the PATH; empty when it is not there.
std::string find_on_path(const std::string& program);

std::string shell_quote(const std::string& s);

/// The environment variable that tells a `--case` process the pid of the sweep runner that started it:
/// the case then asks for SIGTERM when that parent dies (kill -9 of the runner stops its cases too).
inline const char* kParentVariable = "MCMOTION_SWEEP_PARENT";

/// \brief In a `--case` process started by run_local: SIGTERM when the runner dies (prctl
/// PR_SET_PDEATHSIG). Returns false when the runner is already gone (the case must not start).
bool follow_parent();

/// Starts `args` with stdout and stderr into `log` (truncated), its environment this process's plus
/// kParentVariable; returns the child's pid.
pid_t spawn_logged(const std::vector<std::string>& args, const std::string& log);

/// Runs a command through the shell and returns its standard output and exit status (stderr passes).
std::pair<std::string, int> run_capture(const std::vector<std::string>& args);

std::string clock_text(double seconds);

/// The `--warm-from-case` argument of a planned case: its source's index, or -1.
inline std::string warm_from_arg(const PlanEntry& e) { return std::to_string(e.source); }

/// What a child's exit code means for its case.
std::string outcome(int code);

namespace detail {
inline volatile std::sig_atomic_t g_stop = 0;
inline void on_stop_signal(int) { g_stop = 1; }
}  // namespace detail

/// \brief Runs the planned cases, `jobs` at a time, each as `self sweep SWEEP -o DIR --case I --warm-from-case J
/// --threads T` with its output in DIR/logs/<case>.log, a case whose source runs too (`--chain`) after
/// that source ended; prints a progress line with an ETA after each.
/// SIGINT/SIGTERM stop the children (SIGTERM: they end their solve and write no record, so their cases
/// stay missing); so does this process's death, even by kill -9 (follow_parent). Returns the number of
/// cases that did not end with exit 0, 1 or 4 (running in another process: not a failure); -1 when
/// interrupted.
long run_local(const std::vector<Case>& cases, const std::vector<PlanEntry>& plan, const std::string& dir, int jobs,
               int threads, bool quiet);

/// Slurm settings of `--slurm` (sbatch options; empty: Slurm's defaults).
struct SlurmOptions {
  std::string partition, time, mem, job_name = "mcmotion-sweep";
  int max_parallel = 0;  ///< the array's %M (0: no limit)
  std::vector<std::string> extra;
};

/// Checks `--slurm` before anything is written: sbatch on the PATH and options that sbatch can take as
/// one argument each. Returns sbatch's path.
std::string check_slurm(const SlurmOptions& o);

/// A folder as the literal part of an sbatch filename pattern: '%' doubled (sbatch expands %A, %j, ...).
/// A backslash would turn the pattern's expansion off altogether: check_slurm_folder refuses it.
std::string slurm_pattern_literal(const std::string& s);

/// The sweep folder of `--slurm`, checked before anything is written: sbatch takes it in --output.
void check_slurm_folder(const std::string& folder);

struct Submitted {
  std::string array_job, merge_job;
  std::size_t tasks = 0;
};

/// The job id `sbatch --parsable` printed ("123" or "123;cluster").
std::string job_id(const std::string& out);

/// The planned cases as array tasks: one case each, or with `--chain` one chain each (a case and the cases
/// that wait for it, in order).
std::vector<std::vector<const PlanEntry*>> array_tasks(const std::vector<PlanEntry>& plan);

/// \brief Writes DIR/slurm/{sweep_array.sh, sweep_merge.sh}, submits the array (one task per entry of
/// array_tasks: a case, or a chain of cases run in order) and the merge job after it (afterany), records
/// both in DIR/slurm/jobs.json. Throws std::runtime_error when sbatch refuses (its message is on stderr).
Submitted submit_slurm(const std::string& sbatch, const std::vector<Case>& cases, const std::vector<PlanEntry>& plan,
                       const std::string& folder, int threads, const SlurmOptions& o, bool figures,
                       const std::string& heatmap);

/// `--heatmap A,B`: two axis keys of the sweep (empty: plot_sweep.py chooses).
void check_heatmap(const Spec& s, const std::string& heatmap);

/// The figure script: next to this program (build tree) or in ../share/mcmotion (installed).
std::string plot_script();

/// \brief Writes DIR/sweep_summary.json and .csv (under DIR/.merge.lock: one merge at a time) and, with
/// `figures`, runs plot_sweep.py. Returns the summary; `errors` gets what could not be written or drawn.
json merge(const Spec& s, const std::vector<Case>& cases, const std::string& dir, bool figures,
           const std::string& heatmap, std::vector<std::string>& errors);

}  // namespace sweep
}  // namespace mcmotion::spt
