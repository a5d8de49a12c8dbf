/* tbld-terrain --grid FILE -o OUT: an elevation grid to a terrain shell (full resolution or adaptive). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: tbld-terrain --grid FILE -o OUT [options]\n"
    "Triangulates an elevation grid into a terrain shell (label terrain, normals up). Output format from\n"
    "the extension of OUT: .ply, .obj, .stl, .off, .wrl.\n" CLI_GRID_HELP
    "  --max-error M      adaptive: every sample within M (vertical) of the mesh; default full resolution\n"
    "  --max-triangles N  adaptive: stop at N triangles\n"
    "  --voids holes|fill holes (default): a void is a hole; fill: voids filled smoothly, one border\n"
    "  --window X0,Y0,X1,Y1  keep the samples inside this rectangle (grid CRS, after reprojection)\n"
    "  --origin X,Y,Z|auto   subtract a local origin in the output file (recorded there)\n"
    "  -o OUT             output mesh (written whole or not at all)\n"
    "  -q, --quiet        only errors on stderr\n"
    "  -h, --help         this text\n"
    "The result is checked (2-manifold, oriented; for --max-error, the true error at every sample).\n"
    "Exit status: 0 done, 1 the result failed its check, 2 bad usage or input.\n";

static int parse_window(const char *s, double w[4]) {
  char *end;
  for (int k = 0; k < 4; k++) {
    w[k] = strtod(s, &end);
    if (end == s || (k < 3 && *end != ',') || (k == 3 && *end)) return 0;
    s = end + 1;
  }
  return 1;
}

int main(int argc, char **argv) {
  cli_grid_args ga = CLI_GRID_ARGS_INIT;
  tbld_terrain_options to = TBLD_TERRAIN_OPTIONS_INIT;
  const char *outp = NULL, *origin = NULL;
  int quiet = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int g = cli_grid_option(argc, argv, &i, &ga, "tbld-terrain");
    if (g < 0) return CLI_BAD_INPUT;
    if (g) continue;
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      fputs(usage, stdout);
      return CLI_OK;
    }
    if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
      quiet = 1;
      continue;
    }
    if (a[0] != '-' || i + 1 >= argc) {
      fprintf(stderr, "tbld-terrain: %s '%s' (see --help)\n", a[0] == '-' ? "missing value for" : "unexpected", a);
      return CLI_BAD_INPUT;
    }
    const char *v = argv[++i];
    double d;
    if (!strcmp(a, "-o")) outp = v;
    else if (!strcmp(a, "--origin")) origin = v;
    else if (!strcmp(a, "--max-error")) {
      if (!cli_parse_double(v, &d) || !(d > 0) || isinf(d)) {
        fprintf(stderr, "tbld-terrain: --max-error wants a positive number, got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
      to.max_error = d;
    } else if (!strcmp(a, "--max-triangles")) {
      if (!cli_parse_double(v, &d) || !(d >= 2) || d > 4e9 || d != floor(d)) {
        fprintf(stderr, "tbld-terrain: --max-triangles wants a whole number >= 2, got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
      to.max_triangles = (size_t)d;
    } else if (!strcmp(a, "--voids")) {
      if (!strcmp(v, "holes")) to.voids = TBLD_VOIDS_HOLES;
      else if (!strcmp(v, "fill")) to.voids = TBLD_VOIDS_FILL;
      else {
        fprintf(stderr, "tbld-terrain: --voids wants holes or fill, got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
    } else if (!strcmp(a, "--window")) {
      if (!parse_window(v, to.window)) {
        fprintf(stderr, "tbld-terrain: --window wants X0,Y0,X1,Y1, got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
      to.use_window = 1;
    } else {
      fprintf(stderr, "tbld-terrain: unknown option '%s' (see --help)\n", a);
      return CLI_BAD_INPUT;
    }
  }
  if (!ga.path || !outp) {
    fputs(usage, stderr);
    return CLI_BAD_INPUT;
  }
  if (!cli_output_format_ok("tbld-terrain", outp)) return CLI_BAD_INPUT;
  tbld_write_options wo = TBLD_WRITE_OPTIONS_INIT;
  if (origin && strcmp(origin, "auto")) {
    if (!cli_parse_xyz(origin, wo.origin)) {
      fprintf(stderr, "tbld-terrain: --origin wants X,Y,Z or auto, got '%s'\n", origin);
      return CLI_BAD_INPUT;
    }
    wo.use_origin = 1;
  }
  cli c;
  if (cli_init(&c, "tbld-terrain", quiet) != CLI_OK) return CLI_BAD_INPUT;
  tbld_grid *g = NULL;
  tbld_mesh *m = NULL;
  int rc = tbld_grid_read(c.ctx, ga.path, &ga.opts, &g);
  if (rc == TBLD_OK) rc = tbld_terrain_from_grid(c.ctx, g, &to, &m);
  /* Check before writing: the topology, and for the adaptive mode the bound at every sample. */
  tbld_check_options co = TBLD_CHECK_OPTIONS_INIT;
  co.self_intersections = 0; /* a grid TIN projects one-to-one onto the plane */
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  tbld_grid_deviation dev = TBLD_GRID_DEVIATION_INIT;
  if (rc == TBLD_OK) rc = tbld_mesh_check(c.ctx, m, &co, &r);
  if (rc == TBLD_OK) rc = tbld_grid_deviation_measure(c.ctx, g, m, &dev);
  if (rc == TBLD_OK && origin && !strcmp(origin, "auto")) {
    double b[6];
    rc = tbld_mesh_bbox(c.ctx, m, b);
    for (int k = 0; k < 3; k++) wo.origin[k] = floor(b[k] / 1000.0) * 1000.0;
    wo.use_origin = 1;
  }
  if (rc == TBLD_OK) rc = tbld_mesh_write(c.ctx, m, outp, &wo);
  if (rc != TBLD_OK) {
    int e = cli_fail_ctx(&c);
    tbld_mesh_free(m), tbld_grid_free(g);
    cli_done(&c);
    return e;
  }
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  tbld_grid_get_geometry(c.ctx, g, &G);
  cli_info(&c, "%s: %zu x %zu samples (%zu voids) -> %zu vertices, %zu triangles, %llu border loop(s), "
           "max error %.6g at the samples -> %s", ga.path, G.nx, G.ny, tbld_grid_num_voids(c.ctx, g),
           tbld_mesh_num_vertices(c.ctx, m), tbld_mesh_num_triangles(c.ctx, m),
           (unsigned long long)r.boundary_loops, dev.max_error, outp);
  int status = CLI_OK;
  if (!r.valid) status = CLI_FAILED_CHECK, cli_fail(&c, "the terrain is not a valid 2-manifold (run tbld-check)");
  if (to.max_error > 0 && !to.max_triangles && dev.max_error > to.max_error * (1 + 1e-9))
    status = CLI_FAILED_CHECK, cli_fail(&c, "max error %.9g exceeds --max-error %g", dev.max_error, to.max_error);
  tbld_mesh_free(m), tbld_grid_free(g);
  cli_done(&c);
  return status;
}
