/* tbld-simplify IN -o OUT: near-coplanar faces clustered into flat polygons and triangulated again. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char *usage =
    "usage: tbld-simplify IN -o OUT [--tol M] [--tol-terrain M] [--tol-buildings M] [--angle DEG] [--any-object]\n"
    "                    [--min-angle DEG] [--max-area M2] [--max-edge M] [--terrain-planes]\n"
    "Clusters the faces of a valid shell into flat polygons (same label and object, normals within --angle of\n"
    "the polygon's plane, corners within --tol / 2 of it) and terrain height fields, simplifies the contours\n"
    "between corners within --tol / 2 and triangulates each polygon again on what stays (constrained Delaunay;\n"
    "terrain: a greedy TIN within --tol / 2 vertically), refined to --min-angle: neighbours keep sharing every\n"
    "vertex. The output is checked before it is written.\n"
    "  --tol M        the deviation allowed (0.1)\n"
    "  --tol-terrain M, --tol-buildings M\n"
    "                 the same for terrain faces, for walls, roofs and bases (default: --tol)\n"
    "  --angle DEG    largest angle of a face's normal to its polygon's plane (2)\n"
    "  --any-object   let faces of different objects share a polygon\n"
    "  --min-angle DEG  refine until new angles are at least DEG where the input allows (default 1; 0: none)\n"
    "  --max-area M2, --max-edge M  largest new face, longest new edge (terrain: in plan; default no limit)\n"
    "  --terrain-planes  cluster terrain in planes too, rather than as a TIN\n"
    "  -o OUT         output mesh\n"
    "  -q, --quiet    only errors on stderr\n"
    "  -h, --help     this text\n"
    "Exit status: 0 done, 1 the result is not valid (run tbld-check), 2 bad usage or input, 3 an internal failure.\n";

int main(int argc, char **argv) {
  argv = cli_args(&argc, argv);
  const char *in = NULL, *outp = NULL;
  int quiet = 0;
  tbld_cluster_options co = TBLD_CLUSTER_OPTIONS_INIT, *o = &co;
  tbld_triangulate_options qo = TBLD_TRIANGULATE_OPTIONS_INIT;
  tbld_simplify_options so = {TBLD_SIMPLIFY_OPTIONS_VERSION, &co, &qo};
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (cli_help_or_version(a, "tbld-simplify", usage)) {
      return CLI_OK;
    } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) quiet = 1;
    else if (!strcmp(a, "--any-object")) o->by_object = 0;
    else if (!strcmp(a, "--terrain-planes")) o->terrain_tin = 0;
    else if (!strcmp(a, "-o") || !strcmp(a, "--tol") || !strcmp(a, "--angle") || !strcmp(a, "--tol-terrain") ||
             !strcmp(a, "--tol-buildings") || !strcmp(a, "--min-angle") || !strcmp(a, "--max-area") ||
             !strcmp(a, "--max-edge")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "tbld-simplify: %s needs a value\n", a);
        return CLI_BAD_INPUT;
      }
      const char *v = argv[++i];
      double *dst = !strcmp(a, "--tol") ? &o->dist_tol : !strcmp(a, "--angle") ? &o->angle_tol
                    : !strcmp(a, "--tol-terrain") ? &o->label_tol[TBLD_LABEL_TERRAIN]
                    : !strcmp(a, "--min-angle") ? &qo.min_angle : !strcmp(a, "--max-area") ? &qo.max_area
                    : !strcmp(a, "--max-edge") ? &qo.max_edge : &o->label_tol[TBLD_LABEL_WALL];
      int label = dst == &o->label_tol[TBLD_LABEL_TERRAIN] || dst == &o->label_tol[TBLD_LABEL_WALL];
      if (!strcmp(a, "-o")) outp = v;
      else if (!cli_parse_double(v, dst) || (label && *dst <= 0)) {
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
  o->label_tol[TBLD_LABEL_ROOF] = o->label_tol[TBLD_LABEL_BASE] = o->label_tol[TBLD_LABEL_WALL];
  if (!cli_output_format_ok("tbld-simplify", outp)) return CLI_BAD_INPUT;
  cli c;
  if (cli_init(&c, "tbld-simplify", quiet) != CLI_OK) return CLI_INTERNAL;
  tbld_mesh *m = NULL, *s = NULL;
  tbld_simplify_report sr = TBLD_SIMPLIFY_REPORT_INIT;
  int rc = tbld_mesh_read(c.ctx, in, NULL, &m);
  if (rc == TBLD_OK) rc = tbld_mesh_simplify(c.ctx, m, &so, &s, &sr);
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  if (rc == TBLD_OK) rc = tbld_mesh_check(c.ctx, s, NULL, &r);
  if (rc == TBLD_OK) rc = cli_write(&c, s, outp, NULL, NULL);
  int status = CLI_OK;
  if (rc != TBLD_OK) status = cli_fail_ctx(&c);
  else {
    cli_info(&c, "%s: %zu triangles -> %zu polygons (%zu terrain TINs), %zu contours -> %zu triangles (%.1f %%; %zu "
             "polygons kept their faces; %zu points added, smallest angle %.1f degrees, %zu faces below %g; %zu slivers "
             "below 1 degree, %zu more forced by the input; TIN error %.3f m), %llu border loop(s), %s -> %s (cluster %.2f s, triangulate %.2f s)", in, sr.faces_in,
             sr.polygons, sr.heightfields, sr.contours, sr.faces_out,
             sr.faces_in ? 100.0 * (double)sr.faces_out / (double)sr.faces_in : 0.0, sr.kept, sr.steiner,
             sr.min_angle, sr.below_min_angle, qo.min_angle, sr.slivers, sr.slivers_forced, sr.tin_max_err,
             (unsigned long long)r.boundary_loops, r.valid ? "valid" : "NOT valid", outp, sr.seconds_cluster,
             sr.seconds_triangulate);
    if (!r.valid) status = CLI_FAILED_CHECK, cli_fail(&c, "the simplified shell is not valid (run tbld-check)");
  }
  tbld_mesh_free(m), tbld_mesh_free(s);
  cli_done(&c);
  return status;
}
