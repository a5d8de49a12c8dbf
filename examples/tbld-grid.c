/* tbld-grid --contours FILE --cell SIZE -o OUT.asc|.tif: contour lines to an elevation grid (TIN or kriging). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: tbld-grid --contours FILE --cell SIZE -o OUT.asc|OUT.tif [options]\n"
    "An elevation grid from contour lines: samples every SIZE from the south-west corner of the boundary.\n"
    "  --method tin|kriging  tin (default): the contour TIN at each sample; kriging: ordinary kriging with a\n"
    "                     fitted variogram over the TIN's points\n"
    "  --neighbours N     kriging: points per quadrant (1 to 8, default 4)\n"
    CLI_CONTOUR_HELP "                     (--bounds is also the grid's extent; outside --boundary the samples are voids)\n"
    "  -o OUT             .asc (ESRI ASCII grid) or .tif (GeoTIFF, needs GDAL); written whole or not at all\n"
    "  -q, --quiet        only errors on stderr\n"
    "  -h, --help         this text\n"
    "Exit status: 0 done, 2 bad usage or input, 3 an internal failure.\n";

int main(int argc, char **argv) {
  argv = cli_args(&argc, argv);
  cli_contour_args ca = CLI_CONTOUR_ARGS_INIT;
  tbld_contours_grid_options go = TBLD_CONTOURS_GRID_OPTIONS_INIT;
  const char *outp = NULL;
  int quiet = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int k = cli_contour_option(argc, argv, &i, &ca, "tbld-grid");
    if (k < 0) return CLI_BAD_INPUT;
    if (k) continue;
    const char *v = NULL;
    int c = cli_common_arg(argc, argv, &i, "tbld-grid", usage, &quiet, &v);
    if (c == CLI_ARG_HELP) return CLI_OK;
    if (c == CLI_ARG_BAD) return CLI_BAD_INPUT;
    if (c == CLI_ARG_TAKEN) continue;
    double d;
    if (!strcmp(a, "-o")) outp = v;
    else if (!strcmp(a, "--method")) {
      if (!strcmp(v, "tin")) go.method = TBLD_GRID_BY_TIN;
      else if (!strcmp(v, "kriging")) go.method = TBLD_GRID_BY_KRIGING;
      else {
        fprintf(stderr, "tbld-grid: --method wants tin or kriging, got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
    } else if (!strcmp(a, "--cell")) {
      if (!cli_parse_double(v, &d) || !(d > 0) || isinf(d)) {
        fprintf(stderr, "tbld-grid: --cell wants a positive number, got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
      go.cell = d;
    } else if (!strcmp(a, "--neighbours")) {
      if (!cli_parse_double(v, &d) || !(d >= 1 && d <= 8) || d != floor(d)) {
        fprintf(stderr, "tbld-grid: --neighbours wants a whole number from 1 to 8, got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
      go.neighbours = (size_t)d;
    } else {
      fprintf(stderr, "tbld-grid: unknown option '%s' (see --help)\n", a);
      return CLI_BAD_INPUT;
    }
  }
  const char *src = ca.path;
  go.terrain = &ca.terrain;
  if (ca.terrain.use_bounds) go.use_bounds = 1, memcpy(go.bounds, ca.terrain.bounds, sizeof go.bounds);
  if (!src || !outp || !(go.cell > 0)) {
    fputs(usage, stderr);
    return CLI_BAD_INPUT;
  }
  cli c;
  if (cli_init(&c, "tbld-grid", quiet) != CLI_OK) return CLI_INTERNAL;
  tbld_contours *ct = NULL;
  tbld_grid *g = NULL;
  tbld_contours_grid_report rep = TBLD_CONTOURS_GRID_REPORT_INIT;
  int rc = tbld_contours_read(c.ctx, src, &ca.read, &ct);
  if (rc == TBLD_OK && (rc = tbld_contours_to_grid(c.ctx, ct, &go, &g, &rep)) != TBLD_OK) {
    cli_fail(&c, "%s: %s", src, tbld_context_errmsg(c.ctx));
    tbld_contours_free(ct);
    cli_contour_args_free(&ca);
    cli_done(&c);
    return CLI_BAD_INPUT;
  }
  if (rc == TBLD_OK) rc = tbld_grid_write(c.ctx, g, outp);
  if (rc != TBLD_OK) {
    int e = cli_fail_ctx(&c);
    tbld_grid_free(g), tbld_contours_free(ct);
    cli_contour_args_free(&ca);
    cli_done(&c);
    return e;
  }
  static const char *const models[] = {"spherical", "exponential", "power"};
  if (go.method == TBLD_GRID_BY_KRIGING)
    cli_info(&c, "%s: %zu x %zu samples by kriging %zu points (%s variogram: nugget %.4g, sill %.4g, range %.4g, "
             "exponent %.3g), %zu voids, %.3f s -> %s", src, rep.nx, rep.ny, rep.points, models[rep.model % 3],
             rep.nugget, rep.sill, rep.range, rep.exponent, tbld_grid_num_voids(c.ctx, g), rep.seconds, outp);
  else
    cli_info(&c, "%s: %zu x %zu samples from the contour TIN (%zu points), %zu voids, %.3f s -> %s", src, rep.nx,
             rep.ny, rep.points, tbld_grid_num_voids(c.ctx, g), rep.seconds, outp);
  tbld_grid_free(g), tbld_contours_free(ct);
  cli_contour_args_free(&ca);
  cli_done(&c);
  return CLI_OK;
}
