/* values.c — see values.h. strtod/strtol by hand around errno and the end
 * pointer: the C library has no strict "the whole text is one number".
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "values.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "input_error.h"

static const char *num_text(double v, char *buf, size_t len) {
  snprintf(buf, len, "%.15g", v);
  return buf;
}

const char *cli_limits_text(const cli_limits *l, int integer, char *buf, unsigned len) {
  char a[40], b[40];
  int has_lo = isfinite(l->lo), has_hi = isfinite(l->hi);
  (void)integer;
  if (has_lo && has_hi && !l->lo_open && !l->hi_open)
    snprintf(buf, len, "from %s to %s", num_text(l->lo, a, sizeof a), num_text(l->hi, b, sizeof b));
  else if (has_lo && has_hi)
    snprintf(buf, len, "%s %s and %s %s", l->lo_open ? ">" : ">=", num_text(l->lo, a, sizeof a),
             l->hi_open ? "<" : "<=", num_text(l->hi, b, sizeof b));
  else if (has_lo)
    snprintf(buf, len, "%s %s", l->lo_open ? ">" : ">=", num_text(l->lo, a, sizeof a));
  else if (has_hi)
    snprintf(buf, len, "%s %s", l->hi_open ? "<" : "<=", num_text(l->hi, b, sizeof b));
  else
    snprintf(buf, len, "any finite number");
  return buf;
}

static int within(const cli_limits *l, double v) {
  if (l->lo_open ? !(v > l->lo) : !(v >= l->lo)) return 0;
  if (l->hi_open ? !(v < l->hi) : !(v <= l->hi)) return 0;
  return 1;
}

/* one number at s, up to end (NULL: the whole string); 0 or -1 */
static int read_number(const char *s, const char **end, double *out) {
  char *e;
  errno = 0;
  double v = strtod(s, &e);
  if (e == s || errno == ERANGE || !isfinite(v)) return -1;
  /* strtod takes leading blanks; an option value has none */
  if (s[0] == ' ' || s[0] == '\t' || s[0] == '\n') return -1;
  *out = v;
  *end = e;
  return 0;
}

int cli_parse_number(const char *who, const char *opt, const char *text, const cli_limits *l,
                     double *out) {
  double v;
  const char *end;
  if (!text || read_number(text, &end, &v) || *end)
    return cli_input_error(who, "%s needs a number (got %s)", opt, text ? text : "nothing");
  if (!within(l, v)) {
    char r[120];
    return cli_input_error(who, "%s must be %s (got %s)", opt, cli_limits_text(l, 0, r, sizeof r),
                           text);
  }
  *out = v;
  return 0;
}

int cli_parse_integer(const char *who, const char *opt, const char *text, const cli_limits *l,
                      long *out) {
  char r[120];
  cli_limits_text(l, 1, r, sizeof r);
  char *end;
  errno = 0;
  long v = text ? strtol(text, &end, 10) : 0;
  if (!text || !*text || end == text || *end || errno || text[0] == ' ' || !within(l, (double)v))
    return cli_input_error(who, "%s must be an integer %s (got %s)", opt, r,
                           text ? text : "nothing");
  *out = v;
  return 0;
}

int cli_parse_list(const char *who, const char *opt, const char *text, const cli_limits *l,
                   int min_n, int max_n, int decreasing, double *out, int *n) {
  *n = 0;
  if (!text || !*text)
    return cli_input_error(who, "%s needs numbers separated by commas (got %s)", opt,
                           text ? "nothing" : "nothing");
  const char *p = text;
  for (;;) {
    double v;
    const char *end;
    if (read_number(p, &end, &v) || (*end && *end != ','))
      return cli_input_error(who, "%s needs numbers separated by commas (got %s)", opt, text);
    if (*n >= max_n) return cli_input_error(who, "%s: at most %d values (got more)", opt, max_n);
    if (!within(l, v)) {
      char r[120];
      return cli_input_error(who, "%s: value %d must be %s (got %.*s in %s)", opt, *n + 1,
                             cli_limits_text(l, 0, r, sizeof r), (int)(end - p), p, text);
    }
    if (decreasing && *n && !(v < out[*n - 1]))
      return cli_input_error(who, "%s must decrease strictly, first gear first (got %s)", opt,
                             text);
    out[(*n)++] = v;
    if (!*end) break;
    p = end + 1;
    if (!*p) return cli_input_error(who, "%s needs numbers separated by commas (got %s)", opt, text);
  }
  if (*n < min_n)
    return cli_input_error(who, "%s needs %d value%s (got %s)", opt, min_n, min_n == 1 ? "" : "s",
                           text);
  return 0;
}

int cli_parse_gears(const char *who, const char *opt, const char *text, int max, int *lo,
                    int *hi) {
  char *end;
  long a = -1, b = -1;
  int ok = 0;
  if (text && *text >= '0' && *text <= '9') {
    errno = 0;
    a = strtol(text, &end, 10), b = a;
    ok = !errno;
    if (ok && *end == '-') {
      const char *t = end + 1;
      ok = *t >= '0' && *t <= '9';
      if (ok) b = strtol(t, &end, 10), ok = !errno;
    }
    ok = ok && !*end && a >= 1 && b >= a && b <= max;
  }
  if (!ok)
    return cli_input_error(who, "%s must be N or A-B with 1 <= A <= B <= %d (got %s)", opt, max,
                           text ? text : "nothing");
  *lo = (int)a, *hi = (int)b;
  return 0;
}
