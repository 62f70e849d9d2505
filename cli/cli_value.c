/* cli_value.c — see cli_value.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "cli_value.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "input_error.h"

static void range_text(cli_range r, char *buf, size_t len) {
  snprintf(buf, len, "%s %g and <= %g%s%s", r.lo_open ? ">" : ">=", r.lo, r.hi,
           r.unit && r.unit[0] ? " " : "", r.unit ? r.unit : "");
}

static int inside(double v, cli_range r) {
  return (r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi;
}

/* the longest shown text of a bad value */
#define SHOWN 80

int cli_in_range(const char *who, const char *what, double v, cli_range r) {
  if (inside(v, r)) return 0;
  char rt[160];
  range_text(r, rt, sizeof rt);
  return cli_input_error(who, "%s must be %s (got %g)", what, rt, v);
}

/* a number at s, up to end; 0 or -1 */
static int number_at(const char *s, char **end, double *v) {
  while (*s == ' ') ++s;
  errno = 0;
  *v = strtod(s, end);
  if (*end == s || errno == ERANGE || !isfinite(*v)) return -1;
  while (**end == ' ') ++*end;
  return 0;
}

int cli_number(const char *who, const char *opt, const char *text, cli_range r, double *out) {
  char rt[160];
  range_text(r, rt, sizeof rt);
  if (!text) return cli_input_error(who, "%s needs a number %s", opt, rt);
  char *end;
  double v;
  if (number_at(text, &end, &v) || *end || !inside(v, r))
    return cli_input_error(who, "%s must be %s (a number; got %.*s)", opt, rt, SHOWN, text);
  *out = v;
  return 0;
}

int cli_integer(const char *who, const char *opt, const char *text, long long lo, long long hi,
                long long *out) {
  if (!text) return cli_input_error(who, "%s needs an integer from %lld to %lld", opt, lo, hi);
  const char *s = text;
  int ok = *s && (*s != '-' || lo < 0) && *s != '+' && *s != ' ';
  char *end = NULL;
  errno = 0;
  long long v = ok ? strtoll(s, &end, 10) : 0;
  if (!ok || end == s || *end || errno == ERANGE || v < lo || v > hi)
    return cli_input_error(who, "%s must be an integer from %lld to %lld (got %.*s)", opt, lo, hi,
                           SHOWN, text);
  *out = v;
  return 0;
}

int cli_list(const char *who, const char *opt, const char *text, cli_range r, int min_n,
             int max_n, double *out, int *n) {
  char rt[160];
  range_text(r, rt, sizeof rt);
  if (!text)
    return cli_input_error(who, "%s needs %d to %d numbers separated by commas, each %s", opt,
                           min_n, max_n, rt);
  *n = 0;
  const char *p = text;
  for (;;) {
    char *end;
    double v;
    if (number_at(p, &end, &v) || (*end && *end != ','))
      return cli_input_error(who, "%s needs finite numbers separated by commas (got %.*s)", opt, SHOWN,
                             text);
    if (*n >= max_n)
      return cli_input_error(who, "%s takes at most %d numbers (got more: %.*s)", opt, max_n,
                             SHOWN, text);
    if (!inside(v, r))
      return cli_input_error(who, "%s: each number must be %s (got %g in %.*s)", opt, rt, v, SHOWN,
                             text);
    out[(*n)++] = v;
    if (!*end) break;
    p = end + 1;
  }
  if (*n < min_n)
    return cli_input_error(who, "%s needs at least %d numbers (got %d)", opt, min_n, *n);
  return 0;
}

int cli_rack(const char *who, const char *text, double rack[3]) {
  int n, rc;
  if ((rc = cli_list(who, "--rack HA,HF,RHO", text, (cli_range){0, 2, 0, ""}, 3, 3, rack, &n)))
    return rc;
  if ((rc = cli_in_range(who, "--rack HA (the addendum)", rack[0], CLI_RACK_HA)) ||
      (rc = cli_in_range(who, "--rack HF (the dedendum)", rack[1], CLI_RACK_HF)) ||
      (rc = cli_in_range(who, "--rack RHO (the root radius)", rack[2], CLI_RACK_RHO)))
    return rc;
  return 0;
}
