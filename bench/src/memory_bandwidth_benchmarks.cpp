#include "memory_bandwidth_benchmarks.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <cstdlib>
#include <memory>
#include <string>

namespace ccm::bench {
namespace {

constexpr double kTriadScalar = 3.0;
const int kThreadCounts[] = {1, 2};

std::size_t stream_array_length() {
  std::size_t mib = 1024;
  if (const char* env = std::getenv("CCM_BENCH_STREAM_MIB")) {
    char* end = nullptr;
    const unsigned long parsed = std::strtoul(env, &end, 10);
    if (end == env || *end != '\0' || parsed < 1)
      throw std::invalid_argument(
          fmt::format("CCM_BENCH_STREAM_MIB='{}' is not a positive whole number of MiB", env));
    mib = parsed;
  }
  return mib * 1024 * 1024 / sizeof(double);
}

// The three arrays, allocated and first touched once. The static partitioner gives each
// thread the same contiguous block in every loop, as STREAM's OpenMP static schedule does.
struct StreamArrays {
  std::size_t length;
  std::unique_ptr<double[]> a, b, c;

  explicit StreamArrays(std::size_t n)
      : length(n), a(new double[n]), b(new double[n]), c(new double[n]) {
    for_each_block([&](std::size_t i) {
      a[i] = 0.0;
      b[i] = static_cast<double>(i % 1024) * 0.5;
      c[i] = 1.0 + static_cast<double>(i % 7);
    });
  }

  template <class Body>
  void for_each_block(const Body& body) const {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, length),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
        },
        tbb::static_partitioner());
  }
};

StreamArrays& stream_arrays() {
  static StreamArrays arrays(stream_array_length());
  return arrays;
}

void set_bandwidth_counters(benchmark::State& state, double bytes_per_element, std::size_t n,
                            int threads) {
  state.SetBytesProcessed(static_cast<std::int64_t>(static_cast<double>(state.iterations()) *
                                                    static_cast<double>(n) * bytes_per_element));
  state.counters["array_mib"] = static_cast<double>(n * sizeof(double)) / (1024.0 * 1024.0);
  state.counters["tbb_threads"] = threads;
}

void stream_copy(benchmark::State& state, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  StreamArrays& s = stream_arrays();
  double* a = s.a.get();
  double* c = s.c.get();
  for (auto _ : state) {
    s.for_each_block([=](std::size_t i) { c[i] = a[i]; });
    benchmark::ClobberMemory();
  }
  for (std::size_t i = 0; i < s.length; ++i)
    if (c[i] != a[i]) {
      state.SkipWithError(fmt::format("stream_copy: element {} was not copied", i).c_str());
      return;
    }
  set_bandwidth_counters(state, 2.0 * sizeof(double), s.length, threads);
}

void stream_triad(benchmark::State& state, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  StreamArrays& s = stream_arrays();
  double* a = s.a.get();
  const double* b = s.b.get();
  const double* c = s.c.get();
  for (auto _ : state) {
    s.for_each_block([=](std::size_t i) { a[i] = b[i] + kTriadScalar * c[i]; });
    benchmark::ClobberMemory();
  }
  for (std::size_t i = 0; i < s.length; ++i)
    if (a[i] != b[i] + kTriadScalar * c[i]) {
      state.SkipWithError(fmt::format("stream_triad: element {} is wrong", i).c_str());
      return;
    }
  set_bandwidth_counters(state, 3.0 * sizeof(double), s.length, threads);
}

}  // namespace

void register_memory_bandwidth_benchmarks() {
  for (const int threads : kThreadCounts) {
    benchmark::RegisterBenchmark(fmt::format("stream_copy/tbb_threads:{}", threads).c_str(),
                                 stream_copy, threads)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(fmt::format("stream_triad/tbb_threads:{}", threads).c_str(),
                                 stream_triad, threads)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace ccm::bench
