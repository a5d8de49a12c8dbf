/* tbld-check MESH: the validity report as JSON on stdout; exit 0 valid, 1 invalid, 2 bad input. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: tbld-check [options] MESH\n"
    "Checks a mesh (PLY, OBJ, OFF, STL) and prints a JSON report on stdout.\n"
    "Exit status: 0 valid, 1 invalid (the JSON names each defect), 2 bad usage or unreadable input, 3 an internal failure.\n"
    "  --no-weld                 check the vertices as stored (default: merge exactly coincident ones\n"
    "                            first, as independent checkers do; the count merged is reported)\n"
    "  --no-self-intersections   skip the exact self-intersection test\n"
    "  --closed                  also fail (exit 1) when the mesh is not closed\n"
    "  --single-border           also fail (exit 1) unless the mesh has exactly one boundary loop\n"
    "  -q, --quiet               no progress bar\n"
    "  -h, --help                this text\n";

int main(int argc, char **argv) {
  argv = cli_args(&argc, argv);
  const char *path = NULL;
  int weld = 1, self = 1, need_closed = 0, need_single = 0, quiet = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (cli_help_or_version(a, "tbld-check", usage)) {
      return CLI_OK;
    } else if (!strcmp(a, "--no-weld")) weld = 0;
    else if (!strcmp(a, "--no-self-intersections")) self = 0;
    else if (!strcmp(a, "--closed")) need_closed = 1;
    else if (!strcmp(a, "--single-border")) need_single = 1;
    else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) quiet = 1;
    else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "tbld-check: unknown option '%s' (see --help)\n", a);
      return CLI_BAD_INPUT;
    } else if (path) {
      fprintf(stderr, "tbld-check: one mesh at a time ('%s' and '%s')\n", path, a);
      return CLI_BAD_INPUT;
    } else path = a;
  }
  if (!path) {
    fputs(usage, stderr);
    return CLI_BAD_INPUT;
  }
  cli c;
  if (cli_init(&c, "tbld-check", quiet) != CLI_OK) return CLI_INTERNAL;
  tbld_read_options ro = TBLD_READ_OPTIONS_INIT;
  ro.weld = 0;
  tbld_mesh *raw = NULL, *mesh = NULL;
  int rc = tbld_mesh_read(c.ctx, path, &ro, &raw);
  if (rc != TBLD_OK) {
    int e = cli_fail_ctx(&c);
    cli_done(&c);
    return e;
  }
  if (weld) rc = tbld_mesh_append(c.ctx, raw, NULL, TBLD_APPEND_WELD, &mesh);
  if (rc != TBLD_OK) {
    int e = cli_fail_ctx(&c);
    tbld_mesh_free(raw);
    cli_done(&c);
    return e;
  }
  const tbld_mesh *m = weld ? mesh : raw;
  tbld_check_options co = TBLD_CHECK_OPTIONS_INIT;
  co.self_intersections = self;
  tbld_check_report rep = TBLD_CHECK_REPORT_INIT;
  char *json = NULL;
  rc = tbld_mesh_check(c.ctx, m, &co, &rep);
  if (rc == TBLD_OK) rc = tbld_check_report_json(c.ctx, &rep, &json);
  if (rc != TBLD_OK) {
    int e = cli_fail_ctx(&c);
    tbld_mesh_free(raw);
    tbld_mesh_free(mesh);
    cli_done(&c);
    return e;
  }
  char *file = cli_json_string(path);
  size_t merged = tbld_mesh_num_vertices(c.ctx, raw) - tbld_mesh_num_vertices(c.ctx, m);
  printf("{\"file\":%s,\"merged_vertices\":%zu,%s\n", file ? file : "null", merged, json + 1);
  free(file);
  tbld_free(json);
  tbld_mesh_free(raw);
  tbld_mesh_free(mesh);
  cli_done(&c);
  if (!rep.valid || (need_closed && !rep.closed) || (need_single && !rep.single_border)) return CLI_FAILED_CHECK;
  return CLI_OK;
}
