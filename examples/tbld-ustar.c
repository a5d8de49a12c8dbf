/* tbld-ustar A B -o OUT: U* of two shells (terrain + buildings: --keep-a pos --keep-b pos). */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: tbld-ustar A B -o OUT [--keep-a pos|neg] [--keep-b pos|neg]\n"
    "Joins two shells (meshes: .ply, .obj, .off, .stl) by U*: keeps the part of A on the chosen side of B and\n"
    "the part of B on the chosen side of A (pos: where the other's normals point), stitched along the\n"
    "intersection curves. Terrain + buildings: A = terrain, B = solids, both pos (the default).\n"
    "  --keep-a pos|neg   part of A kept (pos)\n"
    "  --keep-b pos|neg   part of B kept (pos)\n"
    "  -o OUT             output mesh (checked before it is written)\n"
    "  -q, --quiet        only errors on stderr\n"
    "  -h, --help         this text\n"
    "Exit status: 0 done, 1 the result is not valid (run tbld-check), 2 bad usage or input, 3 an internal failure.\n";

static int side(const char *v, int *out) {
  if (!strcmp(v, "pos")) return *out = TBLD_SIDE_POS, 1;
  if (!strcmp(v, "neg")) return *out = TBLD_SIDE_NEG, 1;
  return 0;
}

int main(int argc, char **argv) {
  argv = cli_args(&argc, argv);
  const char *in[2] = {NULL, NULL}, *outp = NULL;
  int keep[2] = {TBLD_SIDE_POS, TBLD_SIDE_POS}, quiet = 0, nin = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (cli_help_or_version(a, "tbld-ustar", usage)) {
      return CLI_OK;
    } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
      quiet = 1;
    } else if (!strcmp(a, "-o") || !strcmp(a, "--keep-a") || !strcmp(a, "--keep-b")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "tbld-ustar: %s needs a value\n", a);
        return CLI_BAD_INPUT;
      }
      const char *v = argv[++i];
      if (a[1] == 'o') outp = v;
      else if (!side(v, &keep[a[7] == 'b'])) {
        fprintf(stderr, "tbld-ustar: %s wants pos or neg, got '%s'\n", a, v);
        return CLI_BAD_INPUT;
      }
    } else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "tbld-ustar: unknown option '%s' (see --help)\n", a);
      return CLI_BAD_INPUT;
    } else if (nin < 2) {
      in[nin++] = a;
    } else {
      fprintf(stderr, "tbld-ustar: two shells only ('%s')\n", a);
      return CLI_BAD_INPUT;
    }
  }
  if (nin != 2 || !outp) {
    fputs(usage, stderr);
    return CLI_BAD_INPUT;
  }
  if (!cli_output_format_ok("tbld-ustar", outp)) return CLI_BAD_INPUT;
  cli c;
  if (cli_init(&c, "tbld-ustar", quiet) != CLI_OK) return CLI_INTERNAL;
  tbld_mesh *m[2] = {NULL, NULL}, *u = NULL;
  int rc = tbld_mesh_read(c.ctx, in[0], NULL, &m[0]);
  if (rc == TBLD_OK) rc = tbld_mesh_read(c.ctx, in[1], NULL, &m[1]);
  tbld_ustar_report rep = TBLD_USTAR_REPORT_INIT;
  double t0 = cli_now();
  if (rc == TBLD_OK) rc = tbld_ustar(c.ctx, m[0], m[1], keep[0], keep[1], &u, &rep);
  double t1 = cli_now();
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  if (rc == TBLD_OK) rc = tbld_mesh_check(c.ctx, u, NULL, &r);
  double t2 = cli_now();
  if (rc == TBLD_OK) rc = cli_write(&c, u, outp, NULL, NULL);
  int status = CLI_OK;
  if (rc != TBLD_OK) status = cli_fail_ctx(&c);
  else {
    cli_info(&c, "%s + %s: kept %zu faces of A, %zu of B -> %zu triangles, %llu component(s), %llu border loop(s), "
             "%s -> %s (U* %.3f s, check %.3f s)", in[0], in[1], rep.faces_a, rep.faces_b,
             tbld_mesh_num_triangles(c.ctx, u), (unsigned long long)r.components, (unsigned long long)r.boundary_loops,
             r.valid ? "valid" : "NOT valid", outp, t1 - t0, t2 - t1);
    if (!r.valid) status = CLI_FAILED_CHECK, cli_fail(&c, "the joined shell is not valid (run tbld-check)");
  }
  tbld_mesh_free(m[0]), tbld_mesh_free(m[1]), tbld_mesh_free(u);
  cli_done(&c);
  return status;
}
