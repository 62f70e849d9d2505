/* input_error.c — see input_error.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "input_error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int cli_input_error(const char *who, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "%s: ", who);
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n(see dogbox --help); nothing was written\n");
  va_end(ap);
  return 2;
}

int cli_shared_arg(const char *who, int argc, char **argv, int *k, const char **car,
                   io_override *sets, int *n_sets, int max_sets) {
  const char *s = argv[*k];
  if (!strcmp(s, "--set")) {
    if (*k + 1 >= argc) return cli_input_error(who, "--set needs KEY=VALUE");
    if (*n_sets >= max_sets) return cli_input_error(who, "too many --set options");
    sets[(*n_sets)++].assignment = argv[++*k];
    return 1;
  }
  if (s[0] == '-' && s[1]) return 0; /* an option: the command's own */
  if (*car) return cli_input_error(who, "unexpected argument %s (one car file only)", s);
  *car = s;
  return 1;
}

int cli_exit_status(dogbox_status st) {
  return st == DOGBOX_OK ? 0 : st == DOGBOX_BAD_INPUT ? EXIT_INPUT : 1;
}

const char *cli_error_text(const dogbox_error *e, const io_car_where *where, char *buf,
                           size_t len) {
  return where ? io_car_error_text(where, e, buf, len) : dogbox_error_text(e, buf, len);
}

/* the design's steps as the log numbers them; the drum is not numbered */
static int numbered(const char *stage) {
  return !strcmp(stage, "analytic") || !strcmp(stage, "optimiser") || !strcmp(stage, "pairs") ||
         !strcmp(stage, "rating") || !strcmp(stage, "bodies") || !strcmp(stage, "laps");
}

static void close_line(cli_log *l) {
  if (l->open) fputc('\n', l->log), l->open = 0;
}

static void print_progress(void *user, const char *stage, long done, long total,
                           const char *text) {
  cli_log *l = user;
  FILE *f = l->log;
  if (!f) return;
  if (!strcmp(stage, "search")) { /* one search of the optimiser */
    if (total == 0) {
      close_line(l);
      fprintf(f, "%s\n", text);
    } else if (done > 0 && done < total && l->tty) {
      int w = 30, n = (int)((long)w * done / total);
      fprintf(f, "\r[%.*s%*s] %ld/%ld  %s", n, "##############################", w - n, "", done,
              total, text);
    } else if (done > 0 && done == total) {
      if (l->tty) fprintf(f, "\r[##############################] done\n");
      else fprintf(f, "%s\n", text);
    }
    fflush(f);
    return;
  }
  if (total == 0) { /* a note */
    close_line(l);
    fprintf(f, "%s\n", text);
  } else if (!strcmp(stage, "bodies")) { /* one line per body */
    if (done == 1) ++l->stage;
    fprintf(f, "[%d/%d] %s\n", l->stage, l->n_stages, text);
  } else if (done == 0) { /* a step starts */
    close_line(l);
    if (numbered(stage)) fprintf(f, "[%d/%d] ", ++l->stage, l->n_stages);
    else fprintf(f, "      ");
    if (!strcmp(stage, "optimiser")) {
      fprintf(f, "%s\n", text); /* its searches print below */
    } else {
      fprintf(f, "%s ... ", text);
      l->open = 1;
    }
  } else if (done == total) { /* it ended */
    if (l->open) fprintf(f, "%s\n", text), l->open = 0;
    else fprintf(f, "[%d/%d] %s\n", l->stage, l->n_stages, text);
  }
  fflush(f);
}

void cli_ctx_init(dogbox_ctx *ctx, cli_log *log, int n_stages) {
  dogbox_ctx_init(ctx);
  log->log = stderr;
  log->tty = isatty(fileno(stderr));
  log->stage = 0, log->n_stages = n_stages, log->open = 0;
  ctx->progress = print_progress;
  ctx->progress_user = log;
}
