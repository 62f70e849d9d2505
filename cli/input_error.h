/* input_error.h — the one way a command refuses bad input ("WHO: message",
 * a pointer to --help, the promise that nothing was written, exit status 2),
 * the arguments every command shares, and the context of a command (GSL's
 * handler off, the progress of the design on stderr).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_CLI_INPUT_ERROR_H
#define DOGBOX_CLI_INPUT_ERROR_H

#include <stdio.h>

#include "io.h"

#define EXIT_INPUT 2
#define MAX_SETS 64

/* Prints to stderr and returns 2 (the CLI's bad-input status). */
int cli_input_error(const char *who, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* If argv[*k] is `--set KEY=VALUE` (appended to sets, at most max_sets) or
 * the one positional car file (*car), takes it (and its value: *k moves on)
 * and returns 1; returns 0 for any other argument, or 2 after reporting bad
 * input as WHO. */
int cli_shared_arg(const char *who, int argc, char **argv, int *k, const char **car,
                   io_override *sets, int *n_sets, int max_sets);

/* The exit status of a failed call: 2 for bad input (DOGBOX_BAD_INPUT), 1
 * for every other failure (a computation, memory, a file that could not be
 * written), 0 for DOGBOX_OK. */
int cli_exit_status(dogbox_status st);

/* "place: message" of an error (with the file position of a car key). */
const char *cli_error_text(const dogbox_error *e, const io_car_where *where, char *buf,
                           size_t len);

/* A context whose progress is printed on stderr as the design's log
 * ("[1/6] analytical ratio optimum, 3-6 gears ... 0.520 s"); n_stages numbers
 * the steps. */
typedef struct {
  FILE *log;
  int tty;      /* the optimiser's bar instead of its summary line */
  int stage, n_stages;
  int open;     /* a "... " waits for its end */
} cli_log;
void cli_ctx_init(dogbox_ctx *ctx, cli_log *log, int n_stages);

#endif
