#pragma once
/// @file Resident memory and CPU use of this process (Linux /proc), for health reports.
namespace ftwire::dds {

/// Resident set size of this process, MiB.
double resident_mib();
/// Resident set size of process `pid` (Linux /proc/<pid>/statm), MiB; NaN when it cannot be read
/// (no such process, not permitted).
double resident_mib(int pid);
/// Total CPU time (user + system) consumed by this process so far, s.
double cpu_seconds();

}  // namespace ftwire::dds
