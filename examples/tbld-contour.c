/* tbld-contour --grid FILE --interval DZ -o OUT: contour lines by slicing the grid's full-resolution TIN. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: tbld-contour --grid FILE --interval DZ [--base Z0] -o OUT.dxf|.txt|.geojson [options]\n"
    "Contour lines at Z0 + k*DZ by slicing the full-resolution TIN of the grid; each polyline is closed or\n"
    "ends on the border of the data, with higher ground on its left.\n" CLI_GRID_HELP
    "  --interval DZ      contour interval (> 0)\n"
    "  --base Z0          a level every contour interval is counted from (default 0)\n"
    "  --voids holes|fill as for tbld-terrain (default holes)\n"
    "  -o OUT             .dxf (LWPOLYLINE with elevation), .txt (docs/formats.md), .geojson\n"
    "  -q, --quiet        only errors on stderr\n"
    "  -h, --help         this text\n"
    "Exit status: 0 done, 2 bad usage or input, 3 an internal failure.\n";

int main(int argc, char **argv) {
  argv = cli_args(&argc, argv);
  cli_grid_args ga = CLI_GRID_ARGS_INIT;
  tbld_terrain_options to = TBLD_TERRAIN_OPTIONS_INIT;
  const char *outp = NULL;
  double dz = 0, z0 = 0;
  int quiet = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int g = cli_grid_option(argc, argv, &i, &ga, "tbld-contour");
    if (g < 0) return CLI_BAD_INPUT;
    if (g) continue;
    const char *v = NULL;
    int c = cli_common_arg(argc, argv, &i, "tbld-contour", usage, &quiet, &v);
    if (c == CLI_ARG_HELP) return CLI_OK;
    if (c == CLI_ARG_BAD) return CLI_BAD_INPUT;
    if (c == CLI_ARG_TAKEN) continue;
    if (!strcmp(a, "-o")) outp = v;
    else if (!strcmp(a, "--interval") || !strcmp(a, "--base")) {
      double d;
      if (!cli_parse_double(v, &d) || !isfinite(d) || (a[2] == 'i' && !(d > 0))) {
        fprintf(stderr, "tbld-contour: %s wants a %snumber, got '%s'\n", a, a[2] == 'i' ? "positive " : "", v);
        return CLI_BAD_INPUT;
      }
      if (a[2] == 'i') dz = d;
      else z0 = d;
    } else if (!strcmp(a, "--voids")) {
      if (!strcmp(v, "holes") || !strcmp(v, "fill")) to.voids = v[0] == 'f' ? TBLD_VOIDS_FILL : TBLD_VOIDS_HOLES;
      else {
        fprintf(stderr, "tbld-contour: --voids wants holes or fill, got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
    } else {
      fprintf(stderr, "tbld-contour: unknown option '%s' (see --help)\n", a);
      return CLI_BAD_INPUT;
    }
  }
  if (!ga.path || !outp || !(dz > 0)) {
    fputs(usage, stderr);
    return CLI_BAD_INPUT;
  }
  cli c;
  if (cli_init(&c, "tbld-contour", quiet) != CLI_OK) return CLI_INTERNAL;
  tbld_grid *g = NULL;
  tbld_mesh *m = NULL;
  tbld_contours *k = NULL;
  int rc = tbld_grid_read(c.ctx, ga.path, &ga.opts, &g);
  if (rc == TBLD_OK) rc = tbld_terrain_from_grid(c.ctx, g, &to, &m);
  if (rc == TBLD_OK) rc = tbld_mesh_slice(c.ctx, m, z0, dz, &k);
  if (rc == TBLD_OK) {
    const char *crs = tbld_grid_crs(c.ctx, g);
    rc = tbld_contours_write(c.ctx, k, outp, TBLD_CONTOURS_AUTO, *crs ? crs : NULL);
  }
  if (rc != TBLD_OK) {
    int e = cli_fail_ctx(&c);
    tbld_contours_free(k), tbld_mesh_free(m), tbld_grid_free(g);
    cli_done(&c);
    return e;
  }
  size_t n = tbld_contours_count(c.ctx, k), closed = 0, pts = 0;
  for (size_t i = 0; i < n; i++) {
    size_t np;
    tbld_contours_points(c.ctx, k, i, &np);
    pts += np;
    closed += (size_t)tbld_contours_is_closed(c.ctx, k, i);
  }
  cli_info(&c, "%s: %zu polylines (%zu closed, %zu ending on the border), %zu points -> %s", ga.path, n, closed,
           n - closed, pts, outp);
  tbld_contours_free(k), tbld_mesh_free(m), tbld_grid_free(g);
  cli_done(&c);
  return CLI_OK;
}
