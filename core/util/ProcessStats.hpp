// SPDX-License-Identifier: Apache-2.0
#pragma once
// What this process costs the machine, read from the kernel (Linux): resident memory and CPU
// time. For the soak and the benchmarks; cheap enough to read every second.
#include <cstdint>
#include <map>
#include <string>

namespace wb::util {

/// Resident set size in bytes (/proc/self/statm), 0 if it cannot be read.
std::uint64_t residentBytes();
/// CPU time of the whole process, user + system (s).
double processCpuSeconds();
/// CPU time (s) of this process's threads, summed by thread name (/proc/self/task/*/stat);
/// the main thread is "main". Threads that ended are not counted.
std::map<std::string, double> threadCpuSecondsByName();
/// Name the calling thread (at most 15 characters are kept), for the breakdown above.
void nameThisThread(const char* name);

}  // namespace wb::util
