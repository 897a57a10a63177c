#pragma once
// The roofline the deformers are compared with: STREAM-style copy (c = a) and triad
// (a = b + s c) over arrays far larger than the caches, at 1 and 2 threads:
//   stream_copy/tbb_threads:<T>, stream_triad/tbb_threads:<T>   (bytes_per_second)
// Bytes are counted as STREAM does (each array element read or written once, no
// write-allocate traffic), which is also how Deformer::bytes_per_vertex() counts.
// CCM_BENCH_STREAM_MIB overrides the size of each array (default 256 MiB).
namespace ccm::bench {

void register_memory_bandwidth_benchmarks();

}  // namespace ccm::bench
