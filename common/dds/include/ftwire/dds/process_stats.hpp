#pragma once
/// @file Resident memory and CPU use of this process (Linux /proc), for health reports.
namespace ftwire::dds {

/// Resident set size of this process, MiB.
double resident_mib();
/// Total CPU time (user + system) consumed by this process so far, s.
double cpu_seconds();

}  // namespace ftwire::dds
