// What one `mcmotion-spt sweep --case I` task does before its solve, on a 100 000-case sweep (issue 32
// item 9): today's task setup (its own case and its source built and validated; by name, every case's
// name first) against the old one (every case's configuration built and validated: `expand`), same run.
#include <benchmark/benchmark.h>

#include <mcmotion/spt/sweep.hpp>

namespace spt = mcmotion::spt;

namespace {

const spt::sweep::Spec& big_sweep() {
  static const spt::sweep::Spec s = spt::sweep::spec_from_text(
      R"({"scenarios": ["Sc5"], "axes": {"subject.mass": {"from": 50, "to": 149, "step": 1},
          "knee_torque": {"from": 0, "to": 999, "step": 1}}})",
      "bench", ".");
  return s;
}

spt::sweep::Case one_case(const spt::sweep::Spec& s, std::size_t i) {
  spt::sweep::Case c = spt::sweep::case_at(s, i);
  spt::sweep::build_case(s, c);
  return c;
}

// --case I --warm-from-case J (the runner, the Slurm script): cases I and J only.
void BM_SweepTaskSetupByIndex(benchmark::State& state) {
  const auto& s = big_sweep();
  for (auto _ : state) {
    auto own = one_case(s, 54321), source = one_case(s, 54322);
    benchmark::DoNotOptimize(own.hash);
    benchmark::DoNotOptimize(source.hash);
  }
  state.counters["cases"] = static_cast<double>(spt::sweep::case_count(s));
}

// --case I --warm-from NAME (by hand): every case's name, then cases I and J.
void BM_SweepTaskSetupByName(benchmark::State& state) {
  const auto& s = big_sweep();
  for (auto _ : state) {
    auto names = spt::sweep::case_names(s, spt::sweep::kMaxCases, true);
    auto own = one_case(s, 54321), source = one_case(s, 54322);
    benchmark::DoNotOptimize(names.data());
    benchmark::DoNotOptimize(own.hash);
  }
}

// What every task did before: every case built and validated (`expand`).
void BM_SweepTaskSetupValidatingEveryCase(benchmark::State& state) {
  const auto& s = big_sweep();
  for (auto _ : state) {
    auto cases = spt::sweep::expand(s, spt::sweep::kMaxCases, true);
    benchmark::DoNotOptimize(cases.data());
  }
}

}  // namespace

BENCHMARK(BM_SweepTaskSetupByIndex)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SweepTaskSetupByName)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_SweepTaskSetupValidatingEveryCase)->Unit(benchmark::kMillisecond)->Iterations(1);
