#pragma once
// The roofline the deformers are compared with: STREAM-style copy (c = a) and triad
// (a = b + s c) over arrays far larger than the caches, at 1 and 2 threads:
//   stream_copy/tbb_threads:<T>, stream_triad/tbb_threads:<T>   (bytes_per_second)
// Bytes are counted as STREAM does (each array element read or written once, no
// write-allocate traffic), which is also how Deformer::bytes_per_vertex() counts.
// Each array is 1 GiB by default (STREAM asks for 4x the last-level cache; this VM reports a
// 508 MiB L3, and 256 MiB arrays measured twice the bandwidth of 1 GiB ones).
// CCM_BENCH_STREAM_MIB overrides the size of each array.
namespace ccm::bench {

void register_memory_bandwidth_benchmarks();

}  // namespace ccm::bench
