/* load.c — see load.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "load.h"

#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

pid_t bench_load_start(int nice_level) {
  pid_t pid = fork();
  if (pid != 0) return pid; /* the parent, or -1 */
  /* the child: only async-signal-safe calls before the loop (the parent may
   * have had threads) */
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() == 1) _exit(0);
  errno = 0;
  int base = getpriority(PRIO_PROCESS, 0);
  setpriority(PRIO_PROCESS, 0, (errno ? 0 : base) + nice_level);
  volatile double x = 1.0;
  for (;;) x = x * 1.0000001 + 1e-9;
}

void bench_load_stop(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGKILL);
  waitpid(pid, NULL, 0);
}

const char *bench_loadavg(char *buf, size_t len) {
  snprintf(buf, len, "?");
  FILE *f = fopen("/proc/loadavg", "r");
  if (!f) return buf;
  double a, b, c;
  char tasks[32];
  if (fscanf(f, "%lf %lf %lf %31s", &a, &b, &c, tasks) == 4)
    snprintf(buf, len, "%.2f %.2f %.2f %s", a, b, c, tasks);
  fclose(f);
  return buf;
}

double bench_now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct {
  double secs, cpu;
} spin_arg;

static void *spin(void *p) {
  spin_arg *a = p;
  double t0 = bench_now_s();
  volatile double x = 1.0;
  while (bench_now_s() - t0 < a->secs)
    for (int i = 0; i < 100000; ++i) x = x * 1.0000001 + 1e-9;
  struct timespec c;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c);
  a->cpu = (double)c.tv_sec + 1e-9 * (double)c.tv_nsec;
  return NULL;
}

double bench_cores_available(int threads, double secs) {
  enum { MAX = 64 };
  if (threads <= 0) threads = (int)sysconf(_SC_NPROCESSORS_ONLN);
  if (threads < 1) threads = 1;
  if (threads > MAX) threads = MAX;
  pthread_t th[MAX];
  spin_arg a[MAX];
  int n = 0;
  double t0 = bench_now_s();
  for (; n < threads; ++n) {
    a[n].secs = secs, a[n].cpu = 0;
    if (pthread_create(&th[n], NULL, spin, &a[n])) break;
  }
  double cpu = 0;
  for (int k = 0; k < n; ++k) pthread_join(th[k], NULL), cpu += a[k].cpu;
  double wall = bench_now_s() - t0;
  return wall > 0 ? cpu / wall : 0;
}
