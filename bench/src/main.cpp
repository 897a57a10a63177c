// ccm-bench: every benchmark of the suite in one executable, so one run (and one JSON) holds
// the deformers, the bandwidth roofline they are compared with, validators and renderers.
#include <benchmark/benchmark.h>

#include <exception>
#include <iostream>
#include <string>
#include <thread>

#include "baseline_benchmarks.hpp"
#include "deformer_benchmarks.hpp"
#include "memory_bandwidth_benchmarks.hpp"
#include "optional_benchmarks.hpp"

int main(int argc, char** argv) {
  try {
    ccm::bench::register_memory_bandwidth_benchmarks();
    ccm::bench::register_deformer_benchmarks();
    ccm::bench::register_baseline_benchmarks();
    ccm::bench::register_optional_benchmarks();
    benchmark::AddCustomContext("hardware_threads",
                                std::to_string(std::thread::hardware_concurrency()));
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
  } catch (const std::exception& e) {
    // Scene generation or binding can reject its input; say so instead of aborting.
    std::cerr << "ccm-bench: " << e.what() << '\n';
    return 1;
  }
}
