// One spreading step and one selection of random networks (|FD| = |CM|, 3 preconditions
// and 3 correlations per CM on average), sparse core against the dense baseline. The
// dense baseline stops at 10,000 CMs: its matrices for 100,000 would need 90 GB.
#include <benchmark/benchmark.h>

#include "tests/robots/abba/dense_reference.hpp"

namespace {

void BM_SparseStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto net = abba::dense::random_network(n, n, 42);
  for (int i = 0; i < 3; ++i) net->spread_step();  // derive links, leave the all-zero start
  for (auto _ : state) {
    net->spread_step();
    benchmark::DoNotOptimize(net->activation(0));
  }
  state.counters["successor_links"] = static_cast<double>(net->successor_links().size());
  state.counters["conflictor_links"] = static_cast<double>(net->conflictor_links().size());
}

void BM_SparseSelect(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto net = abba::dense::random_network(n, n, 42);
  for (int i = 0; i < 3; ++i) net->spread_step();
  for (auto _ : state) {
    net->select();
    benchmark::DoNotOptimize(net->active());
  }
}

void BM_DenseStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto net = abba::dense::random_network(n, n, 42);
  auto d = abba::dense::from_network(*net);
  for (int i = 0; i < 3; ++i) d.step();
  for (auto _ : state) {
    d.step();
    benchmark::DoNotOptimize(d.A[0]);
  }
}

void BM_DenseSelect(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto net = abba::dense::random_network(n, n, 42);
  auto d = abba::dense::from_network(*net);
  for (int i = 0; i < 3; ++i) d.step();
  for (auto _ : state) benchmark::DoNotOptimize(d.select());
}

}  // namespace

BENCHMARK(BM_SparseStep)->Arg(100)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SparseSelect)->Arg(100)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DenseStep)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DenseSelect)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
