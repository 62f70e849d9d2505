/* bench_lapcmd.c — one `dogbox lap --track FSG --laps 4` process as a user
 * runs it (issue 17: at most 0.15 s wall), with the eq. (147) fit cache
 * (sim/fitcache.h) cold (an empty cache folder each run: the fits are
 * computed and stored) and warm (the folder of a first run: the fits are
 * read). Prints wall and CPU (user + system of the child, from wait4) per
 * run, their median and least, and the load average beside each case. The
 * cache folder is a temporary one (DOGBOX_CACHE_DIR), never the user's.
 * Not a test: it asserts nothing about time.
 *
 *   build/bench/bench_lapcmd [runs=N] [track=NAME] [laps=N] [vs=PATH]
 *
 * vs= times a second dogbox program (e.g. a copy of an older build) in the
 * same run, its runs interleaved with this build's, so that both see the
 * same load: a row "vs" beside each case. Each build keeps its own entry in
 * the shared cache folder (the key holds the code's hash).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _GNU_SOURCE
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "load.h"
#include "test_util.h" /* test_scratch_dir, test_clear_fit_cache */

/* one run of the command, its output thrown away; 0 or -1 */
static int run_once(const char *exe, const char *track, const char *laps, double *wall, double *cpu) {
  double t0 = bench_now_s();
  pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    int fd = open("/dev/null", O_WRONLY);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    execl(exe, exe, "lap", "--track", track, "--laps", laps, (char *)NULL);
    _exit(127);
  }
  int status;
  struct rusage ru;
  if (wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) || WEXITSTATUS(status)) return -1;
  *wall = bench_now_s() - t0;
  *cpu = ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec +
         1e-6 * ru.ru_stime.tv_usec;
  return 0;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* the median and least of n values (sorted in place), as a table row */
static void print_row(const char *label, double *wall, double *cpu, int n, const char *la0,
                      const char *la1) {
  qsort(wall, (size_t)n, sizeof *wall, cmp);
  qsort(cpu, (size_t)n, sizeof *cpu, cmp);
  printf("%-10s %8.3f %8.3f %8.3f %8.3f  %s | %s\n", label, wall[n / 2], wall[0], cpu[n / 2], cpu[0],
         la0, la1);
}

int main(int argc, char **argv) {
  int runs = 7;
  const char *track = "FSG", *laps = "4", *vs = NULL;
  for (int i = 1; i < argc; ++i) {
    if (!strncmp(argv[i], "runs=", 5)) runs = atoi(argv[i] + 5);
    else if (!strncmp(argv[i], "track=", 6)) track = argv[i] + 6;
    else if (!strncmp(argv[i], "laps=", 5)) laps = argv[i] + 5;
    else if (!strncmp(argv[i], "vs=", 3)) vs = argv[i] + 3;
    else {
      fprintf(stderr, "usage: %s [runs=N] [track=NAME] [laps=N] [vs=PATH]\n", argv[0]);
      return 2;
    }
  }
  if (runs < 1 || runs > 100) runs = 7;
  char dir[512]; /* the cache, in the build tree's test-tmp */
  if (test_scratch_dir(dir, sizeof dir, "bench-lapcmd")) return perror("bench_lapcmd: scratch folder"), 1;
  setenv("DOGBOX_CACHE_DIR", dir, 1);
  printf("bench_lapcmd: `dogbox lap --track %s --laps %s`, %d runs per case, wall and CPU "
         "(user + sys) s%s%s\n",
         track, laps, runs, vs ? "; vs: " : "", vs ? vs : "");
  printf("%-10s %8s %8s %8s %8s  %s\n", "cache", "wall_med", "wall_min", "cpu_med", "cpu_min",
         "load average (before, after)");
  const char *exe[2] = {DOGBOX_EXE, vs};
  int n_exe = vs ? 2 : 1, rc = 0;
  for (int warm = 0; warm < 2 && !rc; ++warm) {
    double wall[2][100], cpu[2][100];
    char la0[64], la1[64];
    bench_loadavg(la0, sizeof la0);
    if (warm) { /* the folder holds the fits of one run of each */
      double w, c;
      test_clear_fit_cache(dir);
      for (int e = 0; e < n_exe && !rc; ++e)
        if (run_once(exe[e], track, laps, &w, &c)) rc = 1;
    }
    for (int k = 0; k < runs && !rc; ++k)
      for (int e = 0; e < n_exe && !rc; ++e) { /* interleaved: the same load for both */
        if (!warm) test_clear_fit_cache(dir);
        if (run_once(exe[e], track, laps, &wall[e][k], &cpu[e][k])) rc = 1;
      }
    if (rc) break;
    bench_loadavg(la1, sizeof la1);
    for (int e = 0; e < n_exe; ++e)
      print_row(e ? (warm ? "warm vs" : "cold vs") : (warm ? "warm" : "cold"), wall[e], cpu[e], runs,
                la0, la1);
  }
  test_rm_rf(dir);
  if (rc) fprintf(stderr, "bench_lapcmd: lap --track %s failed\n", track);
  return rc;
}
