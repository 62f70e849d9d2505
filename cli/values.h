/* values.h — the value of a command-line option, one parser per type: a
 * number with a range, an integer with a range, a list of numbers, and a
 * gearbox size or range (N or A-B). The option table (cli_table.h) calls
 * these, so every option of every command is read and refused the same way:
 * the whole text must be the value ("12x" is refused), numbers must be
 * finite, and the message says what was expected and what was given
 * ("dogbox lap: --laps must be an integer from 1 to 50 (got 0)").
 * Each returns 0, or 2 (the bad-input exit status) after the message on
 * stderr.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_CLI_VALUES_H
#define DOGBOX_CLI_VALUES_H

/* The limits of a value: lo..hi (±HUGE_VAL: open), either end exclusive. */
typedef struct {
  double lo, hi;
  int lo_open, hi_open; /* 1: the end itself is refused (> lo, < hi) */
} cli_limits;

/* "from 1 to 50", "> 0", "at least 4", "any" (no unit) */
const char *cli_limits_text(const cli_limits *l, int integer, char *buf, unsigned len);

/* who: "dogbox lap"; opt: "--laps" (for the message) */
int cli_parse_number(const char *who, const char *opt, const char *text, const cli_limits *l,
                     double *out);
int cli_parse_integer(const char *who, const char *opt, const char *text, const cli_limits *l,
                      long *out);
/* "a,b,c": min_n..max_n numbers, each within l; decreasing: strictly, first
 * to last (total ratios, first gear first). */
int cli_parse_list(const char *who, const char *opt, const char *text, const cli_limits *l,
                   int min_n, int max_n, int decreasing, double *out, int *n);
/* "N" or "A-B" with 1 <= A <= B <= max */
int cli_parse_gears(const char *who, const char *opt, const char *text, int max, int *lo,
                    int *hi);

#endif
