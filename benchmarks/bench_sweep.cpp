// What one `mcmotion-spt sweep --case I --warm-from W` task does before its solve, on a 100 000-case
// sweep (issue 32 item 9): today's task setup (case names, then its own case and its source built and
// validated) against the old one (every case's configuration built and validated: `expand`), same run.
#include <benchmark/benchmark.h>

#include "spt_sweep.hpp"

namespace {

const spt::sweep::Spec& big_sweep() {
  static const spt::sweep::Spec s = spt::sweep::spec_from_text(
      R"({"scenarios": ["Sc5"], "axes": {"subject.mass": {"from": 50, "to": 149, "step": 1},
          "knee_torque": {"from": 0, "to": 999, "step": 1}}})",
      "bench", ".");
  return s;
}

void BM_SweepTaskSetupNow(benchmark::State& state) {
  const auto& s = big_sweep();
  for (auto _ : state) {
    auto cases = spt::sweep::case_names(s, spt::sweep::kMaxCases, true);
    spt::sweep::build_case(s, cases[54321]);
    spt::sweep::build_case(s, cases[54322]);
    benchmark::DoNotOptimize(cases.data());
  }
  state.counters["cases"] = static_cast<double>(spt::sweep::case_count(s));
}

void BM_SweepTaskSetupValidatingEveryCase(benchmark::State& state) {
  const auto& s = big_sweep();
  for (auto _ : state) {
    auto cases = spt::sweep::expand(s, spt::sweep::kMaxCases, true);
    benchmark::DoNotOptimize(cases.data());
  }
}

}  // namespace

BENCHMARK(BM_SweepTaskSetupNow)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_SweepTaskSetupValidatingEveryCase)->Unit(benchmark::kMillisecond)->Iterations(1);
