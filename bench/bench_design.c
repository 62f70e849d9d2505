/* bench_design.c — `dogbox design -o DIR` as a user runs it (issue 17: the
 * default car's design in at most 60 s wall on this 2-core machine, idle),
 * stage by stage: the wall and CPU seconds of each stage as the design
 * records them (results.json meta.stage_times), the whole process's wall
 * and CPU (user + system, from wait4) and what lies outside the stages
 * (reading the car and tracks, report.pdf, the folder's commit), with the
 * load average before and after.
 *
 * On a shared machine the wall times mean little; the CPU seconds do. The
 * column "idle est." is what a stage would take on the idle machine: its
 * CPU seconds spread over the threads it runs on (the optimiser's rounds,
 * the gear bodies and the gear solids run on a team of `threads`, the others
 * on one thread), a lower bound that assumes no thread ever waits.
 * Not a test: it asserts nothing about time.
 *
 * The machine may be a virtual one whose host is shared: its load average
 * near 0 and still only one core's worth of CPU for two busy threads. So
 * the cores this process gets (bench_cores_available: one busy thread per
 * core for 1 s) are printed before and after; a stage's cpu/wall is its
 * parallel efficiency only when they are the machine's cores.
 *
 *   build/bench/bench_design [car=PATH] [set=KEY=VALUE]... [pdf=no]
 *                            [threads=N] [keep=DIR] [exe=DOGBOX]
 * keep=DIR leaves the design folder at DIR (for scripts/compare-results.py);
 * otherwise it is made in the build tree's test-tmp and removed. exe=DOGBOX
 * runs another build's dogbox (an old one beside the new, in one session).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _GNU_SOURCE
#include <fcntl.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "load.h"
#include "test_util.h" /* test_scratch_dir, test_rm_rf */

#define MAX_ARGS 64

/* stages that run on the team of threads (design/run.c, io/write.c) */
static int on_team(const char *stage) {
  return !strcmp(stage, "optimiser") || !strcmp(stage, "bodies") || !strcmp(stage, "write");
}

int main(int argc, char **argv) {
  const char *car = NULL, *keep = NULL, *exe = DOGBOX_EXE;
  const char *sets[MAX_ARGS];
  int n_sets = 0, pdf = 1, threads = 0;
  for (int i = 1; i < argc; ++i) {
    if (!strncmp(argv[i], "car=", 4)) car = argv[i] + 4;
    else if (!strncmp(argv[i], "set=", 4) && n_sets < MAX_ARGS) sets[n_sets++] = argv[i] + 4;
    else if (!strcmp(argv[i], "pdf=no")) pdf = 0;
    else if (!strncmp(argv[i], "threads=", 8)) threads = atoi(argv[i] + 8);
    else if (!strncmp(argv[i], "keep=", 5)) keep = argv[i] + 5;
    else if (!strncmp(argv[i], "exe=", 4)) exe = argv[i] + 4;
    else {
      fprintf(stderr,
              "usage: %s [car=PATH] [set=KEY=VALUE]... [pdf=no] [threads=N] [keep=DIR] "
              "[exe=DOGBOX]\n",
              argv[0]);
      return 2;
    }
  }
  char scratch[512], dir[600], log[700];
  if (keep) {
    snprintf(dir, sizeof dir, "%s", keep);
  } else {
    if (test_scratch_dir(scratch, sizeof scratch, "bench-design"))
      return perror("bench_design: scratch folder"), 1;
    snprintf(dir, sizeof dir, "%s/out", scratch);
  }
  snprintf(log, sizeof log, "%s.log", dir);
  const char *args[2 * MAX_ARGS + 8];
  int na = 0;
  args[na++] = exe;
  args[na++] = "design";
  if (car) args[na++] = car;
  args[na++] = "-o";
  args[na++] = dir;
  if (!pdf) args[na++] = "--no-pdf";
  for (int k = 0; k < n_sets; ++k) args[na++] = "--set", args[na++] = sets[k];
  args[na] = NULL;
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  int team = threads > 0 ? threads : (int)(cores > 0 ? cores : 1);
  if (team > cores && cores > 0) team = (int)cores; /* more threads than cores gain nothing */

  printf("bench_design:");
  for (int k = 0; k < na; ++k) printf(" %s", args[k]);
  printf("\n(%ld cores; %s%d threads; progress in %s)\n", cores,
         threads > 0 ? "OMP_NUM_THREADS=" : "default ", threads > 0 ? threads : (int)cores, log);
  char la0[64], la1[64];
  double cores0 = bench_cores_available((int)cores, 1.0);
  bench_loadavg(la0, sizeof la0);
  double t0 = bench_now_s();
  pid_t pid = fork();
  if (pid < 0) return perror("bench_design: fork"), 1;
  if (pid == 0) {
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int nul = open("/dev/null", O_WRONLY);
    if (nul >= 0) dup2(nul, 1);
    if (fd >= 0) dup2(fd, 2);
    if (threads > 0) {
      char t[16];
      snprintf(t, sizeof t, "%d", threads);
      setenv("OMP_NUM_THREADS", t, 1);
    }
    execv(exe, (char *const *)args);
    _exit(127);
  }
  int status;
  struct rusage ru;
  if (wait4(pid, &status, 0, &ru) != pid) return perror("bench_design: wait4"), 1;
  double wall = bench_now_s() - t0;
  double cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
               (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
  bench_loadavg(la1, sizeof la1);
  double cores1 = bench_cores_available((int)cores, 1.0);
  if (!WIFEXITED(status) || WEXITSTATUS(status)) {
    fprintf(stderr, "bench_design: the design failed (status %d); see %s\n",
            WIFEXITED(status) ? WEXITSTATUS(status) : -1, log);
    return 1;
  }
  char path[700];
  snprintf(path, sizeof path, "%s/results.json", dir);
  json_error_t je;
  json_t *root = json_load_file(path, 0, &je);
  json_t *times = json_object_get(json_object_get(root, "meta"), "stage_times");
  if (!json_is_array(times)) {
    fprintf(stderr, "bench_design: no meta.stage_times in %s\n", path);
    json_decref(root);
    return 1;
  }
  json_t *opt = json_object_get(root, "optimiser");
  if (opt)
    printf("optimiser: %lld evaluations, objective %.4f s\n",
           (long long)json_integer_value(json_object_get(opt, "evaluations")),
           json_real_value(json_object_get(opt, "objective_s")));
  printf("load average before: %s; cores available: %.2f of %ld\n", la0, cores0, cores);
  printf("%-12s %9s %9s %8s %10s\n", "stage", "wall_s", "cpu_s", "cpu/wall", "idle est.");
  double sw = 0, sc = 0, se = 0;
  for (size_t k = 0; k < json_array_size(times); ++k) {
    json_t *t = json_array_get(times, k);
    const char *stage = json_string_value(json_object_get(t, "stage"));
    double w = json_real_value(json_object_get(t, "wall_s"));
    double c = json_real_value(json_object_get(t, "cpu_s"));
    double est = c / (stage && on_team(stage) ? team : 1);
    printf("%-12s %9.2f %9.2f %8.2f %10.2f\n", stage ? stage : "?", w, c, w > 0 ? c / w : 0, est);
    sw += w, sc += c, se += est;
  }
  printf("%-12s %9.2f %9.2f %8s %10.2f\n", "stages", sw, sc, "", se);
  printf("%-12s %9.2f %9.2f %8s %10.2f   (reading, report.pdf, commit)\n", "outside",
         wall - sw, cpu - sc, "", cpu - sc);
  printf("%-12s %9.2f %9.2f %8.2f %10.2f\n", "process", wall, cpu, cpu / wall,
         se + (cpu - sc));
  printf("load average after: %s; cores available: %.2f of %ld\n", la1, cores1, cores);
  json_decref(root);
  if (!keep) test_rm_rf(scratch);
  return 0;
}
