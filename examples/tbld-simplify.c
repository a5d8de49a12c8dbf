/* tbld-simplify IN -o OUT: near-coplanar faces clustered into flat polygons and triangulated again. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char *usage =
    "usage: tbld-simplify IN -o OUT [--tol M] [--tol-terrain M] [--tol-buildings M] [--angle DEG] [--any-object]\n"
    "Clusters the faces of a valid shell into flat polygons (same label and object, normals within --angle of\n"
    "the polygon's plane, corners within --tol / 2 of it), simplifies the contours between corners within\n"
    "--tol / 2 and triangulates each polygon again on what stays (constrained Delaunay): neighbours keep\n"
    "sharing every vertex. The output is checked before it is written.\n"
    "  --tol M        the deviation allowed (0.1)\n"
    "  --tol-terrain M, --tol-buildings M\n"
    "                 the same for terrain faces, for walls, roofs and bases (default: --tol)\n"
    "  --angle DEG    largest angle of a face's normal to its polygon's plane (2)\n"
    "  --any-object   let faces of different objects share a polygon\n"
    "  -o OUT         output mesh\n"
    "  -q, --quiet    only errors on stderr\n"
    "Exit status: 0 done, 1 the result is not valid (run tbld-check), 2 bad usage or input.\n";

int main(int argc, char **argv) {
  const char *in = NULL, *outp = NULL;
  int quiet = 0;
  tbld_cluster_options o = TBLD_CLUSTER_OPTIONS_INIT;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      fputs(usage, stdout);
      return CLI_OK;
    } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) quiet = 1;
    else if (!strcmp(a, "--any-object")) o.by_object = 0;
    else if (!strcmp(a, "-o") || !strcmp(a, "--tol") || !strcmp(a, "--angle") || !strcmp(a, "--tol-terrain") ||
             !strcmp(a, "--tol-buildings")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "tbld-simplify: %s needs a value\n", a);
        return CLI_BAD_INPUT;
      }
      const char *v = argv[++i];
      double *dst = !strcmp(a, "--tol") ? &o.dist_tol : !strcmp(a, "--angle") ? &o.angle_tol
                    : !strcmp(a, "--tol-terrain") ? &o.label_tol[TBLD_LABEL_TERRAIN] : &o.label_tol[TBLD_LABEL_WALL];
      if (!strcmp(a, "-o")) outp = v;
      else if (!cli_parse_double(v, dst) || (dst != &o.dist_tol && dst != &o.angle_tol && *dst <= 0)) {
        fprintf(stderr, "tbld-simplify: %s wants a number (a positive one for a label's), got '%s'\n", a, v);
        return CLI_BAD_INPUT;
      }
    } else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "tbld-simplify: unknown option '%s' (see --help)\n", a);
      return CLI_BAD_INPUT;
    } else if (!in) in = a;
    else {
      fprintf(stderr, "tbld-simplify: one input only ('%s')\n", a);
      return CLI_BAD_INPUT;
    }
  }
  if (!in || !outp) {
    fputs(usage, stderr);
    return CLI_BAD_INPUT;
  }
  o.label_tol[TBLD_LABEL_ROOF] = o.label_tol[TBLD_LABEL_BASE] = o.label_tol[TBLD_LABEL_WALL];
  if (!cli_output_format_ok("tbld-simplify", outp)) return CLI_BAD_INPUT;
  cli c;
  if (cli_init(&c, "tbld-simplify", quiet) != CLI_OK) return CLI_BAD_INPUT;
  tbld_mesh *m = NULL, *s = NULL;
  tbld_polyset *ps = NULL;
  size_t kept = 0;
  int rc = tbld_mesh_read(c.ctx, in, NULL, &m);
  double t0 = cli_now();
  if (rc == TBLD_OK) rc = tbld_mesh_cluster(c.ctx, m, &o, &ps);
  double t1 = cli_now();
  if (rc == TBLD_OK) rc = tbld_polyset_triangulate(c.ctx, ps, m, &s, &kept);
  double t2 = cli_now();
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  if (rc == TBLD_OK) rc = tbld_mesh_check(c.ctx, s, NULL, &r);
  if (rc == TBLD_OK) rc = tbld_mesh_write(c.ctx, s, outp, NULL);
  int status = CLI_OK;
  if (rc != TBLD_OK) status = cli_fail_ctx(&c);
  else {
    size_t before = tbld_mesh_num_triangles(c.ctx, m), after = tbld_mesh_num_triangles(c.ctx, s);
    cli_info(&c, "%s: %zu triangles -> %zu polygons, %zu contours -> %zu triangles (%.1f %%; %zu polygons kept their "
             "faces), %llu border loop(s), %s -> %s (cluster %.2f s, triangulate %.2f s)", in, before,
             tbld_polyset_count(c.ctx, ps), tbld_polyset_num_contours(c.ctx, ps), after,
             before ? 100.0 * (double)after / (double)before : 0.0, kept, (unsigned long long)r.boundary_loops,
             r.valid ? "valid" : "NOT valid", outp, t1 - t0, t2 - t1);
    if (!r.valid) status = CLI_FAILED_CHECK, cli_fail(&c, "the simplified shell is not valid (run tbld-check)");
  }
  tbld_polyset_free(ps);
  tbld_mesh_free(m), tbld_mesh_free(s);
  cli_done(&c);
  return status;
}
