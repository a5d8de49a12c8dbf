/* tbld-preview MESH -o PNG: a shaded oblique picture of a mesh, faces coloured by material or label. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: tbld-preview MESH -o PNG [options]\n"
    "A shaded oblique view of a mesh (.ply, .obj, .off, .stl), the whole mesh in the frame, lit from the\n"
    "north-west, faces coloured by their radio material (or label), written as PNG.\n"
    "  -o PNG             the picture (written whole or not at all)\n"
    "  --size WxH         pixels (default 1200x800)\n"
    "  --azimuth DEG      where the camera stands, clockwise from north (default 200: south-south-west)\n"
    "  --elevation DEG    how far it looks down (default 35; 90: a map)\n"
    "  --z-scale K        vertical exaggeration (default 1)\n"
    "  --by label         colour by label (terrain, wall, roof) instead of material\n"
    "  --frame all        the whole mesh in the frame (default: the buildings and some terrain around)\n"
    "  -q, --quiet        only errors on stderr\n"
    "  -h, --help         this text\n"
    "Exit status: 0 done, 2 bad usage or input, 3 an internal failure.\n";

/* One option with a value into o; 0 when it is not one of them or its value is bad (said). */
static int preview_option(const char *a, const char *v, tbld_preview_options *o) {
  double d = 0;
  int ok = cli_parse_double(v, &d) && isfinite(d);
  if (!strcmp(a, "--size")) {
    int w = 0, h = 0;
    char tail = 0;
    if (sscanf(v, "%dx%d%c", &w, &h, &tail) == 2 && w >= 16 && h >= 16 && w <= 8192 && h <= 8192)
      return o->width = w, o->height = h, 1;
  } else if (!strcmp(a, "--azimuth") && ok) {
    return o->azimuth_deg = d, 1;
  } else if (!strcmp(a, "--elevation") && ok && d > 0 && d <= 90) {
    return o->elevation_deg = d, 1;
  } else if (!strcmp(a, "--z-scale") && ok && d > 0) {
    return o->z_scale = d, 1;
  } else if (!strcmp(a, "--frame") && (!strcmp(v, "all") || !strcmp(v, "buildings"))) {
    return o->whole = v[0] == 'a', 1;
  } else if (!strcmp(a, "--by") && (!strcmp(v, "label") || !strcmp(v, "material"))) {
    return o->colour_by = v[0] == 'l' ? TBLD_PREVIEW_LABEL : TBLD_PREVIEW_MATERIAL, 1;
  }
  fprintf(stderr, "tbld-preview: bad option or value: %s %s (see --help)\n", a, v);
  return 0;
}

int main(int argc, char **argv) {
  argv = cli_args(&argc, argv);
  const char *in = NULL, *outp = NULL;
  int quiet = 0;
  tbld_preview_options po = TBLD_PREVIEW_OPTIONS_INIT;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = NULL;
    if (a[0] != '-' || !a[1]) {
      if (in) {
        fprintf(stderr, "tbld-preview: one mesh at a time ('%s' and '%s')\n", in, a);
        return CLI_BAD_INPUT;
      }
      in = a;
      continue;
    }
    int c = cli_common_arg(argc, argv, &i, "tbld-preview", usage, &quiet, &v);
    if (c == CLI_ARG_HELP) return CLI_OK;
    if (c == CLI_ARG_BAD) return CLI_BAD_INPUT;
    if (c == CLI_ARG_TAKEN) continue;
    if (!strcmp(a, "-o")) outp = v;
    else if (!preview_option(a, v, &po)) return CLI_BAD_INPUT;
  }
  if (!in || !outp) {
    fputs(usage, stderr);
    return CLI_BAD_INPUT;
  }
  cli c;
  if (cli_init(&c, "tbld-preview", quiet) != CLI_OK) return CLI_INTERNAL;
  tbld_mesh *m = NULL;
  double t0 = cli_now();
  int rc = tbld_mesh_read(c.ctx, in, NULL, &m);
  if (rc == TBLD_OK) rc = tbld_mesh_preview(c.ctx, m, outp, &po);
  int status = rc == TBLD_OK ? CLI_OK : cli_fail_ctx(&c);
  if (rc == TBLD_OK)
    cli_info(&c, "%s: %zu triangles drawn, %d x %d -> %s (%.2f s)", in, tbld_mesh_num_triangles(c.ctx, m), po.width,
             po.height, outp, cli_now() - t0);
  tbld_mesh_free(m);
  cli_done(&c);
  return status;
}
