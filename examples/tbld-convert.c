/* tbld-convert IN -o OUT: mesh format conversion keeping labels, object ids and materials where the format can;
 * OUT.xml writes a Sionna RT / Mitsuba 3 scene. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: tbld-convert IN -o OUT [options]\n"
    "Converts a mesh; formats follow the extensions: .ply (binary, double, label/object/material), .obj\n"
    "(with its .mtl), .stl, .off, .wrl (VRML 2.0, output only), .xml (a Sionna RT / Mitsuba 3 scene: the XML,\n"
    "meshes/*.ply beside it, one per material, and a .json sidecar; output only), .glb (glTF 2.0 binary, one\n"
    "primitive per material with its colour; output only).\n"
    "Input: PLY (ASCII/binary), OBJ, OFF, STL (ASCII/binary).\n"
    "  -o OUT             output file (written whole or not at all)\n"
    "  --weld             merge exactly coincident vertices of the input\n"
    "  --float32          PLY: store vertex coordinates as float32\n"
    "  --origin X,Y,Z     subtract this local origin and record it in the file\n"
    "  --origin auto      the same with the rounded minimum corner of the bounding box (a scene: the\n"
    "                     centre of the bounding box in x, y rounded to the metre, z 0, its default)\n"
    CLI_SCENE_HELP
    "  --edges FILE       also the diffraction edges (wedge angle off flat by more than 10 degrees), .csv or\n"
    "                     .json\n"
    "  -q, --quiet        only errors on stderr\n"
    "  -h, --help         this text\n"
    "Exit status: 0 done, 2 bad usage or input, 3 an internal failure.\n";

int main(int argc, char **argv) {
  argv = cli_args(&argc, argv);
  const char *in = NULL, *outp = NULL, *origin = NULL, *edges = NULL;
  int weld = 0, f32 = 0, quiet = 0;
  tbld_scene_options so = TBLD_SCENE_OPTIONS_INIT;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int k = cli_scene_option(argc, argv, &i, &so, "tbld-convert");
    if (k < 0) return CLI_BAD_INPUT;
    if (k) continue;
    if (cli_help_or_version(a, "tbld-convert", usage)) {
      return CLI_OK;
    } else if (!strcmp(a, "-o") || !strcmp(a, "--origin") || !strcmp(a, "--edges")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "tbld-convert: %s needs a value\n", a);
        return CLI_BAD_INPUT;
      }
      if (a[1] == 'o') outp = argv[++i];
      else if (a[2] == 'e') edges = argv[++i];
      else origin = argv[++i];
    } else if (!strcmp(a, "--weld")) weld = 1;
    else if (!strcmp(a, "--float32")) f32 = 1;
    else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) quiet = 1;
    else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "tbld-convert: unknown option '%s' (see --help)\n", a);
      return CLI_BAD_INPUT;
    } else if (in) {
      fprintf(stderr, "tbld-convert: one input at a time ('%s' and '%s')\n", in, a);
      return CLI_BAD_INPUT;
    } else in = a;
  }
  if (!in || !outp) {
    fputs(usage, stderr);
    return CLI_BAD_INPUT;
  }
  if (!cli_origin_ok("tbld-convert", origin)) return CLI_BAD_INPUT;
  cli c;
  if (cli_init(&c, "tbld-convert", quiet) != CLI_OK) return CLI_INTERNAL;
  tbld_write_options wo = TBLD_WRITE_OPTIONS_INIT;
  wo.float32 = f32;
  if (tbld_format_from_path(outp) == TBLD_FORMAT_AUTO && !cli_is_scene(outp)) {
    cli_fail(&c, "%s: unknown output format (use .ply, .obj, .stl, .off, .wrl, .xml or .glb)", outp);
    cli_done(&c);
    return CLI_BAD_INPUT;
  }
  tbld_read_options ro = TBLD_READ_OPTIONS_INIT;
  ro.weld = weld;
  tbld_mesh *m = NULL;
  int rc = tbld_mesh_read(c.ctx, in, &ro, &m);
  if (rc == TBLD_OK) rc = cli_origin(&c, m, origin, &wo, &so);
  if (rc == TBLD_OK) rc = cli_write(&c, m, outp, &wo, &so);
  size_t nedges = 0;
  if (rc == TBLD_OK && edges) rc = cli_write_edges(&c, m, edges, &nedges);
  if (rc != TBLD_OK) {
    int e = cli_fail_ctx(&c);
    tbld_mesh_free(m);
    cli_done(&c);
    return e;
  }
  cli_info(&c, "%s: %zu vertices, %zu triangles -> %s", in, tbld_mesh_num_vertices(c.ctx, m),
           tbld_mesh_num_triangles(c.ctx, m), outp);
  tbld_mesh_free(m);
  cli_done(&c);
  return CLI_OK;
}
