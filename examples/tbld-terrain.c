/* tbld-terrain --grid FILE | --contours FILE -o OUT: an elevation grid (full resolution or adaptive) or
 * contour lines to a terrain shell. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: tbld-terrain --grid FILE -o OUT [options]\n"
    "       tbld-terrain --contours FILE -o OUT [options]\n"
    "Triangulates an elevation grid or contour lines into a terrain shell (label terrain, normals up). Output\n"
    "format from the extension of OUT: .ply, .obj, .stl, .off, .wrl.\n" CLI_GRID_HELP
    CLI_TERRAIN_HELP CLI_CONTOUR_HELP
    "  --origin X,Y,Z|auto   subtract a local origin in the output file (recorded there)\n"
    "  -o OUT             output mesh (written whole or not at all)\n"
    "  -q, --quiet        only errors on stderr\n"
    "  -h, --help         this text\n"
    "The result is checked (2-manifold, oriented; for --max-error, the true error at every sample).\n"
    "Exit status: 0 done, 1 the result failed its check, 2 bad usage or input, 3 an internal failure.\n";

/* Contours to a terrain shell, checked and written. */
static int from_contours(cli *c, const char *path, const tbld_contours_read_options *ro,
                         const tbld_contour_terrain_options *to, const tbld_write_options *wo_in, const char *origin,
                         const char *outp) {
  tbld_contours *ct = NULL;
  tbld_mesh *m = NULL;
  tbld_write_options wo = *wo_in;
  tbld_contour_terrain_report rep = TBLD_CONTOUR_TERRAIN_REPORT_INIT;
  tbld_check_options co = TBLD_CHECK_OPTIONS_INIT;
  co.self_intersections = 0; /* the TIN projects one-to-one onto the plane */
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  double t0 = cli_now();
  int rc = tbld_contours_read(c->ctx, path, ro, &ct);
  if (rc == TBLD_OK && (rc = tbld_terrain_from_contours(c->ctx, ct, to, &m, &rep)) != TBLD_OK) {
    cli_fail(c, "%s: %s", path, tbld_context_errmsg(c->ctx)); /* the file, then what is wrong in it */
    tbld_contours_free(ct);
    return CLI_BAD_INPUT;
  }
  double secs = cli_now() - t0;
  if (rc == TBLD_OK) rc = tbld_mesh_check(c->ctx, m, &co, &r);
  if (rc == TBLD_OK) rc = cli_origin(c, m, origin, &wo, NULL);
  if (rc == TBLD_OK && r.valid) rc = cli_write(c, m, outp, &wo, NULL);
  if (rc != TBLD_OK) {
    int e = cli_fail_ctx(c);
    tbld_mesh_free(m), tbld_contours_free(ct);
    return e;
  }
  cli_info(c, "%s: %zu contours (%zu after cleaning: %zu joined, %zu closed, %zu open, %zu dangling), %zu spot "
           "heights, interval %g -> %zu vertices, %zu triangles, %llu border loop(s); %zu flat triangles found, %zu "
           "left, %zu points inserted; %zu regions (%zu one-level, %zu ambiguous); %.3f s -> %s", path,
           rep.contours_in, rep.contours, rep.joined, rep.closed, rep.open, rep.dangling, rep.spots, rep.interval,
           tbld_mesh_num_vertices(c->ctx, m), tbld_mesh_num_triangles(c->ctx, m),
           (unsigned long long)r.boundary_loops, rep.flat_found, rep.flat_left, rep.inserted, rep.regions, rep.summits,
           rep.ambiguous, secs, outp);
  int status = CLI_OK;
  if (!r.valid) status = CLI_FAILED_CHECK, cli_fail(c, "the terrain is not a valid 2-manifold (run tbld-check); nothing written");
  tbld_mesh_free(m), tbld_contours_free(ct);
  return status;
}

int main(int argc, char **argv) {
  argv = cli_args(&argc, argv);
  cli_grid_args ga = CLI_GRID_ARGS_INIT;
  tbld_terrain_options to = TBLD_TERRAIN_OPTIONS_INIT;
  cli_contour_args ca = CLI_CONTOUR_ARGS_INIT;
  const char *outp = NULL, *origin = NULL;
  int quiet = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int g = cli_grid_option(argc, argv, &i, &ga, "tbld-terrain");
    if (g == 0) g = cli_contour_option(argc, argv, &i, &ca, "tbld-terrain");
    if (g == 0) g = cli_terrain_option(argc, argv, &i, &to, "tbld-terrain");
    if (g < 0) return CLI_BAD_INPUT;
    if (g) continue;
    const char *v = NULL;
    int c = cli_common_arg(argc, argv, &i, "tbld-terrain", usage, &quiet, &v);
    if (c == CLI_ARG_HELP) return CLI_OK;
    if (c == CLI_ARG_BAD) return CLI_BAD_INPUT;
    if (c == CLI_ARG_TAKEN) continue;
    if (!strcmp(a, "-o")) outp = v;
    else if (!strcmp(a, "--origin")) origin = v;
    else {
      fprintf(stderr, "tbld-terrain: unknown option '%s' (see --help)\n", a);
      return CLI_BAD_INPUT;
    }
  }
  if (!ga.path == !ca.path || !outp) {
    fputs(usage, stderr);
    return CLI_BAD_INPUT;
  }
  if (!cli_output_format_ok("tbld-terrain", outp)) return CLI_BAD_INPUT;
  tbld_write_options wo = TBLD_WRITE_OPTIONS_INIT;
  if (!cli_origin_ok("tbld-terrain", origin)) return CLI_BAD_INPUT;
  cli c;
  if (cli_init(&c, "tbld-terrain", quiet) != CLI_OK) return CLI_INTERNAL;
  if (ca.path) {
    int st = from_contours(&c, ca.path, &ca.read, &ca.terrain, &wo, origin, outp);
    cli_contour_args_free(&ca);
    cli_done(&c);
    return st;
  }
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
  if (rc == TBLD_OK) rc = cli_origin(&c, m, origin, &wo, NULL);
  if (rc == TBLD_OK) rc = cli_write(&c, m, outp, &wo, NULL);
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
