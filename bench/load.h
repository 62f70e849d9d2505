/* load.h — the background load of the benchmarks: one CPU-bound process at
 * a given niceness (a busy loop, as a nice'd compiler or fuzzer would be on
 * a user's machine), started and stopped by the benchmark itself, and the
 * machine's load average to print next to every figure.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_BENCH_LOAD_H
#define DOGBOX_BENCH_LOAD_H

#include <stddef.h>
#include <sys/types.h>

/* Forks the busy loop at `nice_level` above the benchmark's own niceness
 * (10: the nice'd background job beside a program run at the default); it
 * dies with the benchmark (PR_SET_PDEATHSIG) if the benchmark dies first.
 * Returns its pid, or -1. */
pid_t bench_load_start(int nice_level);
/* Kills and reaps the process bench_load_start returned (pid <= 0: nothing). */
void bench_load_stop(pid_t pid);
/* "/proc/loadavg" without its last field: the 1, 5 and 15 min averages and
 * running/total tasks, e.g. "1.52 1.20 0.98 3/170". */
const char *bench_loadavg(char *buf, size_t len);
/* The cores this process gets right now: `threads` threads (<= 0: one per
 * online core) of plain arithmetic for `secs` seconds, the sum of their CPU
 * seconds over the wall. On a virtual machine whose host is shared, the
 * guest's load average can be near 0 while its second core is not there
 * (measured on the 2-core machine: two busy threads at 0.51 CPU s per s
 * each, nothing else running in the guest); a stage's cpu/wall is then no
 * measure of its parallel efficiency. */
double bench_cores_available(int threads, double secs);
/* Wall clock, s. */
double bench_now_s(void);

#endif
