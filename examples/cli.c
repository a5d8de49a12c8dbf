/* Shared helpers of the command-line drivers: exit codes, messages, progress bar, JSON strings. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>

/* One bar per stage on stderr: drawn again as its fraction grows, left with its time when the stage ends (1) or
 * another one starts. */
static struct {
  char stage[64];
  int shown; /* a bar is on the line */
  double t0, fraction;
} bar;

static void bar_draw(double fraction, int done) {
  int width = 30, filled = (int)(fraction * width + 0.5);
  fprintf(stderr, "\r%-24.24s [", bar.stage);
  for (int i = 0; i < width; i++) fputc(i < filled ? '#' : '.', stderr);
  fprintf(stderr, "] %3d%%", (int)(fraction * 100 + 0.5));
  if (done) fprintf(stderr, " %.2f s\n", cli_now() - bar.t0);
  fflush(stderr);
  bar.shown = !done, bar.fraction = fraction;
}

static int progress_bar(void *user, double fraction, const char *stage) {
  (void)user;
  if (strncmp(bar.stage, stage, sizeof bar.stage - 1)) { /* a new stage: the last one's bar stays as it was */
    if (bar.shown) bar_draw(bar.fraction, 1);
    snprintf(bar.stage, sizeof bar.stage, "%s", stage);
    bar.t0 = cli_now();
  }
  bar_draw(fraction, fraction >= 1.0);
  if (fraction >= 1.0) bar.stage[0] = 0;
  return 0;
}

/* A line under the bar (which is drawn again at the next progress). */
static void bar_clear(void) {
  if (bar.shown) fprintf(stderr, "\r%*s\r", 72, ""), bar.shown = 0;
}

/* Warnings and notes of the library on stderr (errors come back through the context instead). */
static void log_line(void *user, int level, const char *msg) {
  const cli *c = user;
  if (level == TBLD_LOG_ERROR) return;
  bar_clear();
  fprintf(stderr, "%s: %s%s\n", c->prog, level == TBLD_LOG_WARNING ? "warning: " : "", msg);
}

int cli_init(cli *c, const char *prog, int quiet) {
  c->prog = prog;
  c->quiet = quiet;
  c->ctx = NULL;
  if (tbld_context_new(&c->ctx) != TBLD_OK) {
    fprintf(stderr, "%s: out of memory\n", prog);
    return CLI_INTERNAL;
  }
  c->bars = !quiet && isatty(2);
  if (c->bars) tbld_context_set_progress(c->ctx, progress_bar, NULL);
  /* TBLD_VERBOSE=1 in the environment adds the library's debug lines (time per stage, say) */
  const char *verbose = getenv("TBLD_VERBOSE");
  int level = verbose && *verbose && strcmp(verbose, "0") ? TBLD_LOG_DEBUG : TBLD_LOG_INFO;
  if (!quiet) tbld_context_set_log(c->ctx, log_line, c, level);
  /* TBLD_THREADS=N caps the worker threads (default: all cores) */
  const char *threads = getenv("TBLD_THREADS");
  if (threads && *threads) tbld_context_set_threads(c->ctx, atoi(threads));
  return CLI_OK;
}

static struct {
  const char *stage;
  int percent;
} own;

void cli_bar_begin(cli *c, const char *stage) {
  if (!c->bars) return;
  tbld_context_set_progress(c->ctx, NULL, NULL);
  own.stage = stage, own.percent = -1;
  cli_bar(c, 0);
}

void cli_bar(cli *c, double fraction) {
  int p = (int)(fraction * 100);
  if (!c->bars || !own.stage || p == own.percent) return;
  own.percent = p;
  progress_bar(NULL, fraction, own.stage);
}

void cli_bar_end(cli *c, int done) {
  if (!c->bars || !own.stage) return;
  own.percent = -1;
  if (done) cli_bar(c, 1);
  else bar_clear(), bar.stage[0] = 0;
  own.stage = NULL;
  tbld_context_set_progress(c->ctx, progress_bar, NULL);
}

void cli_done(cli *c) {
  tbld_context_free(c->ctx);
  c->ctx = NULL;
}

static void vmessage(const cli *c, const char *fmt, va_list ap) {
  bar_clear();
  fprintf(stderr, "%s: ", c->prog);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
}

int cli_fail(const cli *c, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vmessage(c, fmt, ap);
  va_end(ap);
  return CLI_BAD_INPUT;
}

int cli_fail_ctx(const cli *c) {
  int code = tbld_context_errcode(c->ctx);
  if (code == TBLD_EINTERNAL) return cli_fail_stage(c, NULL);
  cli_fail(c, "%s (%s)", tbld_context_errmsg(c->ctx), tbld_strerror(code));
  return code == TBLD_ENOMEM ? CLI_INTERNAL : CLI_BAD_INPUT;
}

int cli_fail_stage(const cli *c, const char *stage) {
  int code = tbld_context_errcode(c->ctx);
  if (code == TBLD_ECANCELED || code == TBLD_EIO || code == TBLD_ENOMEM) return cli_fail_ctx(c);
  fprintf(stderr, "%s: internal failure%s%s (please report, with the command and its input): %s (%s)\n", c->prog,
          stage ? " in " : "", stage ? stage : "", tbld_context_errmsg(c->ctx), tbld_strerror(code));
  return CLI_INTERNAL;
}

void cli_info(const cli *c, const char *fmt, ...) {
  if (c->quiet) return;
  va_list ap;
  va_start(ap, fmt);
  vmessage(c, fmt, ap);
  va_end(ap);
}

int cli_parse_xyz(const char *s, double v[3]) {
  char tail;
  return sscanf(s, "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &tail) == 3;
}

char *cli_json_string(const char *s) {
  size_t n = strlen(s);
  char *o = malloc(6 * n + 3), *p = o;
  if (!o) return NULL;
  *p++ = '"';
  for (const unsigned char *q = (const unsigned char *)s; *q; q++) {
    if (*q == '"' || *q == '\\') {
      *p++ = '\\';
      *p++ = (char)*q;
    } else if (*q < 0x20) {
      p += sprintf(p, "\\u%04x", *q);
    } else {
      *p++ = (char)*q;
    }
  }
  *p++ = '"';
  *p = '\0';
  return o;
}

int cli_grid_option(int argc, char **argv, int *i, cli_grid_args *g, const char *prog) {
  const char *a = argv[*i];
  static const char *const with_value[] = {"--grid", "--grid-crs", "--crs", "--band"};
  for (size_t k = 0; k < sizeof with_value / sizeof *with_value; k++) {
    if (strcmp(a, with_value[k])) continue;
    if (*i + 1 >= argc) {
      fprintf(stderr, "%s: %s needs a value\n", prog, a);
      return -1;
    }
    const char *v = argv[++*i];
    if (k == 0) g->path = v;
    else if (k == 1) g->opts.assume_crs = v;
    else if (k == 2) g->opts.target_crs = v;
    else {
      char *end;
      long b = strtol(v, &end, 10);
      if (*end || b < 1 || b > 65535) {
        fprintf(stderr, "%s: --band wants a band number from 1, got '%s'\n", prog, v);
        return -1;
      }
      g->opts.band = (int)b;
    }
    return 1;
  }
  if (!strcmp(a, "--terrain-rgb")) {
    g->opts.terrain_rgb = 1;
    return 1;
  }
  return 0;
}

int cli_parse_double(const char *s, double *out) {
  char *end;
  double v = strtod(s, &end);
  if (end == s || *end || !(v == v)) return 0;
  *out = v;
  return 1;
}

int cli_parse_ground(const char *v, tbld_extrude_options *o) {
  static const char *const names[] = {"min", "mean", "max", "median"};
  for (int k = 0; k < 4; k++)
    if (!strcmp(v, names[k])) return o->ground = k, 1;
  if (!strcmp(v, "absolute")) return o->ground = TBLD_GROUND_ABSOLUTE, 1;
  double p;
  if (v[0] == 'p' && cli_parse_double(v + 1, &p) && p >= 0 && p <= 100)
    return o->ground = TBLD_GROUND_PERCENTILE, o->percentile = p, 1;
  return 0;
}

int cli_help_or_version(const char *a, const char *prog, const char *usage) {
  if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
    fputs(usage, stdout);
    return 1;
  }
  if (!strcmp(a, "--version")) {
    printf("%s (libterrabld) %s\n", prog, tbld_version_string());
    return 1;
  }
  return 0;
}

/* Whether flag a appears in the usage text as a flag (followed by a blank, ',', '=' or ')'). */
static int documented(const char *usage, const char *a) {
  size_t n = strlen(a);
  for (const char *p = strstr(usage, a); p; p = strstr(p + 1, a)) {
    char before = p == usage ? ' ' : p[-1], after = p[n];
    if ((before == ' ' || before == '(' || before == ',' || before == '|') &&
        (after == ' ' || after == ',' || after == '=' || after == ')' || after == '\n' || after == '|'))
      return 1;
  }
  return 0;
}

static char **split_argv;
static char *operand_copy[64]; /* the operands as_operand() made ("./-name"), freed with split_argv */
static int noperand_copies;
static void free_split_argv(void) {
  free(split_argv);
  for (int i = 0; i < noperand_copies; i++) free(operand_copy[i]);
}

/* An operand after "--" that starts with '-': the same path with "./" before it, so no tool takes it for an
 * option (operands are paths). Kept for the process's life, as argv is. */
static char *as_operand(char *a) {
  if (a[0] != '-' || noperand_copies == (int)(sizeof operand_copy / sizeof *operand_copy)) return a;
  size_t n = strlen(a);
  char *p = malloc(n + 3);
  if (!p) return a;
  memcpy(p, "./", 2), memcpy(p + 2, a, n + 1);
  return operand_copy[noperand_copies++] = p;
}

char **cli_args(int *argc, char **argv) {
  int n = 0;
  for (int i = 0; i < *argc; i++) n += 1 + (i && !strncmp(argv[i], "--", 2) && strchr(argv[i], '=') != NULL);
  char **v = malloc(((size_t)n + 1) * sizeof *v);
  if (!v) return argv;
  int k = 0, operands = 0;
  for (int i = 0; i < *argc; i++) {
    if (operands) { /* after "--": operands only, even those that start with '-' */
      v[k++] = as_operand(argv[i]);
      continue;
    }
    if (i && !strcmp(argv[i], "--")) {
      operands = 1;
      continue;
    }
    char *eq = i && !strncmp(argv[i], "--", 2) ? strchr(argv[i], '=') : NULL;
    v[k++] = argv[i];
    if (eq) *eq = '\0', v[k++] = eq + 1; /* --opt=value: the flag, then its value */
  }
  v[k] = NULL;
  free(split_argv), split_argv = v;
  atexit(free_split_argv);
  *argc = k;
  return v;
}

int cli_common_arg(int argc, char **argv, int *i, const char *prog, const char *usage, int *quiet, const char **value) {
  const char *a = argv[*i];
  if (cli_help_or_version(a, prog, usage)) return CLI_ARG_HELP;
  if (a[0] == '-' && a[1] && !documented(usage, a)) {
    fprintf(stderr, "%s: unknown option '%s' (see --help)\n", prog, a);
    return CLI_ARG_BAD;
  }
  if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
    *quiet = 1;
    return CLI_ARG_TAKEN;
  }
  if (a[0] != '-' || *i + 1 >= argc) {
    fprintf(stderr, "%s: %s '%s' (see --help)\n", prog, a[0] == '-' ? "missing value for" : "unexpected", a);
    return CLI_ARG_BAD;
  }
  *value = argv[++*i];
  return CLI_ARG_VALUE;
}

double cli_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int cli_output_format_ok(const char *prog, const char *path) {
  if (tbld_format_from_path(path) != TBLD_FORMAT_AUTO || cli_is_scene(path)) return 1;
  fprintf(stderr, "%s: %s: unknown output format (use .ply, .obj, .stl, .off, .wrl, .xml or .glb)\n", prog, path);
  return 0;
}

/* "a,b,c,..." into n doubles (malloc'd); NULL if malformed. */
static double *parse_list(const char *s, size_t *n) {
  *n = 1;
  for (const char *p = s; *p; p++) *n += *p == ',';
  double *v = malloc((*n + 1) * sizeof *v);
  char *end;
  for (size_t k = 0; v && k < *n; k++) {
    v[k] = strtod(s, &end);
    if (end == s || (k + 1 < *n ? *end != ',' : *end != 0) || !isfinite(v[k])) {
      free(v);
      return NULL;
    }
    s = end + 1;
  }
  return v;
}

int cli_contour_option(int argc, char **argv, int *i, cli_contour_args *c, const char *prog) {
  const char *a = argv[*i];
  if (!strcmp(a, "--keep-flat")) {
    c->terrain.remove_flat = 0;
    return 1;
  }
  static const char *const with_value[] = {"--contours", "--layer", "--elev-attr", "--bounds", "--boundary",
                                           "--snap", "--densify"};
  size_t k = 0;
  while (k < sizeof with_value / sizeof *with_value && strcmp(a, with_value[k])) k++;
  if (k == sizeof with_value / sizeof *with_value) return 0;
  if (*i + 1 >= argc) {
    fprintf(stderr, "%s: %s needs a value\n", prog, a);
    return -1;
  }
  const char *v = argv[++*i];
  size_t n = 0;
  double *list = NULL, d;
  switch (k) {
    case 0: c->path = v; return 1;
    case 1: c->read.layer = v; return 1;
    case 2: c->read.elev_attr = v; return 1;
    case 3:
      list = parse_list(v, &n);
      if (!list || n != 4 || !(list[0] < list[2] && list[1] < list[3])) {
        free(list);
        fprintf(stderr, "%s: --bounds wants X0,Y0,X1,Y1 with X0 < X1 and Y0 < Y1, got '%s'\n", prog, v);
        return -1;
      }
      memcpy(c->terrain.bounds, list, 4 * sizeof(double));
      c->terrain.use_bounds = 1;
      free(list);
      return 1;
    case 4:
      list = parse_list(v, &n);
      if (!list || n % 2 || n < 6) {
        free(list);
        fprintf(stderr, "%s: --boundary wants X0,Y0,X1,Y1,X2,Y2,... (3 or more points), got '%s'\n", prog, v);
        return -1;
      }
      free(c->polygon);
      c->polygon = list, c->terrain.boundary = list, c->terrain.boundary_points = n / 2;
      return 1;
    default:
      if (!cli_parse_double(v, &d) || !(d >= 0) || isinf(d)) {
        fprintf(stderr, "%s: %s wants a number >= 0, got '%s'\n", prog, a, v);
        return -1;
      }
      *(k == 5 ? &c->terrain.snap : &c->terrain.densify) = d;
      return 1;
  }
}

void cli_contour_args_free(cli_contour_args *c) {
  free(c->polygon);
  c->polygon = NULL;
}

const char *cli_material_names(void) {
  static char list[256];
  if (!list[0])
    for (int k = 1; k < TBLD_MATERIAL_COUNT; k++)
      snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", k > 1 ? ", " : "", tbld_material_name(k));
  return list;
}

int cli_scene_option(int argc, char **argv, int *i, tbld_scene_options *o, const char *prog) {
  const char *a = argv[*i];
  if (strcmp(a, "--group") && strcmp(a, "--thickness")) return 0;
  if (*i + 1 >= argc) {
    fprintf(stderr, "%s: %s needs a value\n", prog, a);
    return -1;
  }
  const char *v = argv[++*i];
  double d = 0;
  if (!strcmp(a, "--group") && (!strcmp(v, "material") || !strcmp(v, "object"))) {
    o->group = v[0] == 'o' ? TBLD_GROUP_OBJECT : TBLD_GROUP_MATERIAL;
  } else if (!strcmp(a, "--thickness") && cli_parse_double(v, &d) && d > 0 && isfinite(d)) {
    o->thickness = d;
  } else {
    fprintf(stderr, "%s: %s wants %s, got '%s'\n", prog, a, a[2] == 'g' ? "material or object" : "a length > 0", v);
    return -1;
  }
  return 1;
}

static int ends_with(const char *s, const char *tail) {
  size_t n = strlen(s), k = strlen(tail);
  return n > k && !strcmp(s + n - k, tail);
}

int cli_is_scene(const char *path) { return ends_with(path, ".xml") || ends_with(path, ".glb"); }

int cli_write(const cli *c, const tbld_mesh *m, const char *path, const tbld_write_options *wo,
              const tbld_scene_options *so) {
  if (ends_with(path, ".xml")) return tbld_scene_write_mitsuba(c->ctx, m, path, so);
  if (ends_with(path, ".glb")) return tbld_scene_write_gltf(c->ctx, m, path, so);
  return tbld_mesh_write(c->ctx, m, path, wo);
}

int cli_write_edges(const cli *c, const tbld_mesh *m, const char *path, size_t *n) {
  tbld_edges *e = NULL;
  int rc = tbld_mesh_edges(c->ctx, m, NULL, &e);
  if (rc == TBLD_OK) *n = tbld_edges_count(c->ctx, e), rc = tbld_edges_write(c->ctx, e, path);
  tbld_edges_free(e);
  return rc;
}

int cli_same_output(const char *prog, const char *a, const char *flag_a, const char *b, const char *flag_b) {
  if (!a || !b) return 0;
  struct stat sa, sb;
  int same = !strcmp(a, b) || (stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino);
  if (same) fprintf(stderr, "%s: %s and %s name the same file (%s): one would replace the other\n", prog, flag_a, flag_b, b);
  return same;
}
