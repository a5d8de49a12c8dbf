/* tbld-buildings --footprints FILE --terrain DEM|MESH -o OUT: footprints to closed solids on the terrain. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: tbld-buildings --footprints FILE --terrain DEM|MESH|--flat-ground Z -o OUT [options]\n"
    "Extrudes building footprints (GeoJSON, Shapefile, GPKG, OSM, a .zip of them) to closed solids (walls,\n"
    "roof, base) standing on the terrain; every base lies below the terrain so each solid cuts it.\n"
    "  --footprints FILE     footprint polygons (holes allowed; MultiPolygons split into parts)\n"
    "  --footprints-crs CRS  CRS of the footprint file, overriding what it says (EPSG:N, WKT)\n"
    "  --height-attr A       height attribute (default: height, then building_height)\n"
    "  --levels-attr L       levels attribute (default: building:levels, then levels)\n"
    "  --material-attr A     the walls' radio material (e.g. building:material; values: ITU names, common OSM\n"
    "                        values such as stone or timber_framing, or those of --material-map)\n"
    "  --roof-material-attr A  the roofs' (e.g. roof:material)\n"
    "  --material-map FILE   a table of \"VALUE MATERIAL\" lines mapping attribute values to ITU names\n"
    "  --floor-height F      metres per level (3)\n"
    "  --min-height-attr M   bottom of raised parts (default: min_height)\n"
    "  --default-height H    height when no attribute gives one (default: none, such a footprint is an error)\n"
    "  --terrain FILE        a grid (.asc, .tif, ...; reprojected as for tbld-terrain) or a mesh (.ply, .obj,\n"
    "                        .off, .stl) in the footprints' CRS; footprints are reprojected to the grid's CRS\n"
    "  --flat-ground Z        no terrain file: flat ground at height Z\n"
    "  --dsm FILE            heights = a percentile of DSM - terrain inside each footprint (for those without)\n"
    "  --dsm-percentile P    that percentile (90)\n"
    "  --ground R            min | mean (default) | max | median | pNN | absolute\n"
    "  --base-margin M       base this far below the lowest terrain under the footprint (1)\n"
    "  --snap M              snap neighbours' points closer than M metres (0.01; 0: off)\n"
    "  --roof-tol M          touching roofs closer in height than M share the higher (0.1; 0: off)\n"
    "  --skip-outside        skip footprints not wholly over the terrain (default: an error)\n"
    "  --skip-invalid        skip footprints that fail validation (default: an error)\n"
    "  -o OUT                output mesh: .ply, .obj, .stl, .off, .wrl\n"
    "  --objects FILE        also write a CSV of object, id, height, rule (the faces' object is the footprint)\n"
    "  -q, --quiet           only errors on stderr\n"
    "  -h, --help            this text\n"
    "Exit status: 0 done, 1 the solids fail their check (run tbld-check), 2 bad usage or input, 3 an internal failure.\n";

static int has_mesh_ext(const char *p) {
  return tbld_format_from_path(p) != TBLD_FORMAT_AUTO;
}

int main(int argc, char **argv) {
  argv = cli_args(&argc, argv);
  tbld_footprints_read_options fo = TBLD_FOOTPRINTS_READ_OPTIONS_INIT;
  tbld_extrude_options eo = TBLD_EXTRUDE_OPTIONS_INIT;
  const char *fpath = NULL, *terrain = NULL, *dsm = NULL, *outp = NULL, *objects = NULL;
  double dsm_p = 90;
  int quiet = 0, flat = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--skip-outside")) { /* the flags without a value */
      eo.skip_outside = 1;
      continue;
    }
    if (!strcmp(a, "--skip-invalid")) {
      fo.skip_invalid = 1;
      continue;
    }
    const char *v = NULL;
    int c = cli_common_arg(argc, argv, &i, "tbld-buildings", usage, &quiet, &v);
    if (c == CLI_ARG_HELP) return CLI_OK;
    if (c == CLI_ARG_BAD) return CLI_BAD_INPUT;
    if (c == CLI_ARG_TAKEN) continue;
    double d = 0;
    int num = cli_parse_double(v, &d) && isfinite(d);
    if (!strcmp(a, "--footprints")) fpath = v;
    else if (!strcmp(a, "--footprints-crs")) fo.crs = v;
    else if (!strcmp(a, "--height-attr")) fo.height_attr = v;
    else if (!strcmp(a, "--levels-attr")) fo.levels_attr = v;
    else if (!strcmp(a, "--material-attr")) fo.material_attr = v;
    else if (!strcmp(a, "--roof-material-attr")) fo.roof_material_attr = v;
    else if (!strcmp(a, "--material-map")) fo.material_map = v;
    else if (!strcmp(a, "--min-height-attr")) fo.min_height_attr = v;
    else if (!strcmp(a, "--terrain")) terrain = v;
    else if (!strcmp(a, "--dsm")) dsm = v;
    else if (!strcmp(a, "-o")) outp = v;
    else if (!strcmp(a, "--objects")) objects = v;
    else if (!strcmp(a, "--flat-ground")) {
      if (!num) {
        fprintf(stderr, "tbld-buildings: --flat-ground wants a number, got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
      eo.flat_ground = d, flat = 1;
    } else if (!strcmp(a, "--snap")) {
      if (!num || !(d >= 0 && d < 1)) {
        fprintf(stderr, "tbld-buildings: --snap wants metres in [0, 1), got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
      eo.snap = d;
    } else if (!strcmp(a, "--roof-tol")) {
      if (!num || d < 0) {
        fprintf(stderr, "tbld-buildings: --roof-tol wants metres (0 or more), got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
      eo.roof_tol = d;
    } else if (!strcmp(a, "--ground")) {
      if (!cli_parse_ground(v, &eo)) {
        fprintf(stderr, "tbld-buildings: --ground wants min, mean, max, median, pNN or absolute, got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
    } else if (!strcmp(a, "--floor-height") || !strcmp(a, "--default-height") || !strcmp(a, "--base-margin") ||
               !strcmp(a, "--dsm-percentile")) {
      if (!num || !(d > 0) || (a[2] == 'd' && a[3] == 's' && d > 100)) {
        fprintf(stderr, "tbld-buildings: %s wants a positive number, got '%s'\n", a, v);
        return CLI_BAD_INPUT;
      }
      if (a[2] == 'f') fo.floor_height = d;
      else if (a[2] == 'b') eo.base_margin = d;
      else if (a[3] == 'e') fo.default_height = d;
      else dsm_p = d;
    } else {
      fprintf(stderr, "tbld-buildings: unknown option '%s' (see --help)\n", a);
      return CLI_BAD_INPUT;
    }

  }
  if (!fpath || !(terrain || flat) || (terrain && flat) || !outp) {
    fputs(usage, stderr);
    return CLI_BAD_INPUT;
  }
  if (!cli_output_format_ok("tbld-buildings", outp)) return CLI_BAD_INPUT;
  if (cli_same_output("tbld-buildings", outp, "-o", objects, "--objects")) return CLI_BAD_INPUT;
  cli c;
  if (cli_init(&c, "tbld-buildings", quiet) != CLI_OK) return CLI_INTERNAL;
  tbld_grid *g = NULL;
  tbld_mesh *tm = NULL, *out = NULL;
  tbld_footprints *fp = NULL;
  int rc = TBLD_OK;
  if (terrain && has_mesh_ext(terrain)) rc = tbld_mesh_read(c.ctx, terrain, NULL, &tm);
  else if (terrain) rc = tbld_grid_read(c.ctx, terrain, NULL, &g);
  if (rc == TBLD_OK && g && *tbld_grid_crs(c.ctx, g)) fo.target_crs = tbld_grid_crs(c.ctx, g);
  double fallback = fo.default_height;
  if (dsm) fo.default_height = -1; /* the surface model first, the default height only where it gives none */
  if (rc == TBLD_OK) rc = tbld_footprints_read(c.ctx, fpath, &fo, &fp);
  if (rc == TBLD_OK && dsm) rc = cli_dsm_heights(&c, fp, dsm, g, dsm_p, fallback);
  if (rc == TBLD_OK) rc = tbld_buildings_extrude(c.ctx, fp, g, tm, &eo, &out);
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  if (rc == TBLD_OK) rc = tbld_mesh_check(c.ctx, out, NULL, &r);
  if (rc == TBLD_OK) rc = cli_write(&c, out, outp, NULL, NULL);
  if (rc == TBLD_OK && objects && cli_write_objects(objects, c.ctx, fp) != 0) {
    cli_fail(&c, "%s: cannot write the object table", objects);
    rc = TBLD_EIO;
  }
  int status = CLI_OK;
  if (rc != TBLD_OK) status = *tbld_context_errmsg(c.ctx) ? cli_fail_ctx(&c) : CLI_BAD_INPUT;
  else {
    cli_info(&c, "%s: %zu footprints -> %llu solids, %zu triangles, %s -> %s", fpath, tbld_footprints_count(c.ctx, fp),
             (unsigned long long)r.components, tbld_mesh_num_triangles(c.ctx, out),
             r.closed ? "valid and closed" : "NOT valid and closed", outp);
    if (!r.closed) status = CLI_FAILED_CHECK, cli_fail(&c, "the solids are not valid closed shells (run tbld-check)");
  }
  tbld_mesh_free(out), tbld_mesh_free(tm), tbld_footprints_free(fp), tbld_grid_free(g);
  cli_done(&c);
  return status;
}
