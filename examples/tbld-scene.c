/* tbld-scene: the whole pipeline, DEM or contours + footprints -> terrain, buildings, U*, check, one shell. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"

#ifndef TBLD_DEMO_DIR
#define TBLD_DEMO_DIR "examples/data/capetown"
#endif

static const char usage[] =
    "usage: tbld-scene --dem FILE --footprints FILE [options] (-o OUT | --sionna DIR)\n"
    "       tbld-scene --contours FILE --footprints FILE [options] (-o OUT | --sionna DIR)\n"
    "       tbld-scene --flat-ground Z --footprints FILE [options] (-o OUT | --sionna DIR)\n"
    "       tbld-scene --demo (-o OUT | --sionna DIR)\n"
    "The whole pipeline: the terrain of the DEM or the contours, the buildings of the footprints standing on\n"
    "it, joined by U* into one shell (terrain outside the solids, solids above the terrain), simplified (as tbld-simplify),\n"
    "checked, written.\n"
    "  --dem FILE            elevation grid (as tbld-terrain --grid, also --grid), with --grid-crs, --crs,\n"
    "                        --band, --terrain-rgb\n"
    "  --max-error M         adaptive terrain within M (default full resolution); also --max-triangles,\n"
    "                        --voids, --window (as tbld-terrain)\n"
    "  --flat-ground Z       no DEM: a flat ground at height Z under the footprints (and a margin around them)\n"
    "  --contours FILE       contour lines instead of a DEM (as tbld-terrain --contours), with --layer,\n"
    "                        --elev-attr, --bounds, --boundary, --snap, --densify, --keep-flat\n"
    "  --footprints FILE     building footprints (as tbld-buildings), with --footprints-crs, --height-attr,\n"
    "                        --levels-attr, --floor-height, --default-height, --ground, --base-margin,\n"
    "                        --min-height-attr, --material-attr, --roof-material-attr, --material-map,\n"
    "                        --dsm, --dsm-percentile, --skip-outside, --skip-invalid\n"
    "  --objects FILE        also write a CSV of object, id, height, rule (as tbld-buildings)\n"
    "  --origin X,Y,Z|auto   subtract a local origin in the output file (auto: the rounded minimum corner; a\n"
    "                        scene's default is the centre of its box); STL keeps its precision so\n"
    "  --tol-terrain M       simplification: terrain within M (default --max-error, else 0.5)\n"
    "  --tol-buildings M     walls and roofs within M (0.1)\n"
    "  --min-angle DEG       refine the simplified faces to DEG where the input allows (default 1)\n"
    "  --no-simplify         the joined shell as U* made it\n"
    "  --tile X0,Y0,X1,Y1    only this tile of a tiling (tbld_tiling_rect; python3 -m terrabld.run_tiles runs them\n"
    "                        all): its seams carry the same vertices as its neighbours', so the tiles weld\n"
    "                        into one shell (tbld_tiles_stitch); needs --dem\n"
    "  --demo                the bundled sample: Cape Town University Estate (NGI DEM, OSM footprints)\n"
    "  -o OUT                output mesh: .ply, .obj, .stl, .off, .wrl, or a scene: .xml (as --sionna), .glb\n"
    "                        (glTF 2.0 binary, one primitive per material)\n"
    "  --sionna DIR          also (or instead) a Sionna RT / Mitsuba 3 scene: DIR/scene.xml (or DIR itself when it\n"
    "                        ends in .xml), meshes/*.ply, one per material, and a .json sidecar with the local\n"
    "                        origin and the CRS\n"
    CLI_SCENE_HELP
    "  --preview PNG         a shaded oblique picture of the shell, coloured by material (as tbld-preview)\n"
    "  --edges FILE          the shell's diffraction edges (wedge angle off flat by more than 10 degrees), .csv\n"
    "                        or .json\n"
    "  -q, --quiet           only errors on stderr\n"
    "  -h, --help            this text\n"
    "Exit status: 0 done, 1 the joined shell is not valid, 2 bad usage or input, 3 an internal failure.\n";

int main(int argc, char **argv) {
  argv = cli_args(&argc, argv);
  const char *fpath = NULL, *outp = NULL, *sionna = NULL, *edges = NULL, *preview = NULL, *dsm = NULL;
  const char *objects = NULL, *origin = NULL;
  cli_grid_args ga = CLI_GRID_ARGS_INIT;
  double dsm_p = 90, flat_z = NAN;
  tbld_scene_options sco = TBLD_SCENE_OPTIONS_INIT;
  cli_contour_args ca = CLI_CONTOUR_ARGS_INIT;
  tbld_footprints_read_options fo = TBLD_FOOTPRINTS_READ_OPTIONS_INIT;
  tbld_extrude_options eo = TBLD_EXTRUDE_OPTIONS_INIT;
  tbld_terrain_options to = TBLD_TERRAIN_OPTIONS_INIT;
  tbld_cluster_options co = TBLD_CLUSTER_OPTIONS_INIT;
  tbld_triangulate_options qo = TBLD_TRIANGULATE_OPTIONS_INIT;
  tbld_simplify_options so = {TBLD_SIMPLIFY_OPTIONS_VERSION, &co, &qo};
  double tol_terrain = 0, tol_buildings = 0.1;
  int quiet = 0, demo = 0, simplify = 1, tiled = 0;
  double tile[4] = {0, 0, 0, 0};
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int k = cli_contour_option(argc, argv, &i, &ca, "tbld-scene");
    if (!k) k = cli_scene_option(argc, argv, &i, &sco, "tbld-scene");
    if (!k) k = cli_grid_option(argc, argv, &i, &ga, "tbld-scene");
    if (!k) k = cli_terrain_option(argc, argv, &i, &to, "tbld-scene");
    if (k < 0) return CLI_BAD_INPUT;
    if (k) continue;
    int flag = 1; /* the flags without a value */
    if (!strcmp(a, "--demo")) demo = 1;
    else if (!strcmp(a, "--skip-outside")) eo.skip_outside = 1;
    else if (!strcmp(a, "--skip-invalid")) fo.skip_invalid = 1;
    else if (!strcmp(a, "--no-simplify")) simplify = 0;
    else flag = 0;
    if (flag) continue;
    const char *v = NULL;
    int c = cli_common_arg(argc, argv, &i, "tbld-scene", usage, &quiet, &v);
    if (c == CLI_ARG_HELP) return CLI_OK;
    if (c == CLI_ARG_BAD) return CLI_BAD_INPUT;
    if (c == CLI_ARG_TAKEN) continue;
    double d = 0;
    int num = cli_parse_double(v, &d) && isfinite(d);
    if (!strcmp(a, "--dem")) ga.path = v;
    else if (!strcmp(a, "--dsm")) dsm = v;
    else if (!strcmp(a, "--objects")) objects = v;
    else if (!strcmp(a, "--tile") && cli_parse_rect(v, tile) && tile[0] < tile[2] && tile[1] < tile[3]) tiled = 1;
    else if (!strcmp(a, "--origin")) origin = v;
    else if (!strcmp(a, "--min-height-attr")) fo.min_height_attr = v;
    else if (!strcmp(a, "--flat-ground") && num) flat_z = d;
    else if (!strcmp(a, "--dsm-percentile") && num && d >= 0 && d <= 100) dsm_p = d;
    else if (!strcmp(a, "--footprints")) fpath = v;
    else if (!strcmp(a, "--footprints-crs")) fo.crs = v;
    else if (!strcmp(a, "--height-attr")) fo.height_attr = v;
    else if (!strcmp(a, "--levels-attr")) fo.levels_attr = v;
    else if (!strcmp(a, "--material-attr")) fo.material_attr = v;
    else if (!strcmp(a, "--roof-material-attr")) fo.roof_material_attr = v;
    else if (!strcmp(a, "--material-map")) fo.material_map = v;
    else if (!strcmp(a, "-o")) outp = v;
    else if (!strcmp(a, "--sionna")) sionna = v;
    else if (!strcmp(a, "--edges")) edges = v;
    else if (!strcmp(a, "--preview")) preview = v;
    else if (!strcmp(a, "--ground")) {
      if (!cli_parse_ground(v, &eo)) {
        fprintf(stderr, "tbld-scene: --ground wants min, mean, max, median, pNN or absolute, got '%s'\n", v);
        return CLI_BAD_INPUT;
      }
    } else if ((!strcmp(a, "--tol-terrain") || !strcmp(a, "--tol-buildings")) && num && d > 0) {
      *(a[6] == 't' ? &tol_terrain : &tol_buildings) = d;
    } else if (!strcmp(a, "--min-angle") && num && d >= 0 && d <= 35) {
      qo.min_angle = d;
    } else if ((!strcmp(a, "--floor-height") || !strcmp(a, "--default-height") || !strcmp(a, "--base-margin")) &&
               num && d > 0) {
      if (a[2] == 'f') fo.floor_height = d;
      else if (a[2] == 'd') fo.default_height = d;
      else eo.base_margin = d;
    } else {
      fprintf(stderr, "tbld-scene: bad option or value: %s %s (see --help)\n", a, v);
      return CLI_BAD_INPUT;
    }

  }
  if (demo) {
    if (ga.path || fpath || ca.path || !isnan(flat_z)) {
      fputs("tbld-scene: --demo takes its own inputs\n", stderr);
      return CLI_BAD_INPUT;
    }
    ga.path = TBLD_DEMO_DIR "/3318CD_clip_utm34s.tif";
    fpath = TBLD_DEMO_DIR "/fp_proj_z-ue.geojson";
    fo.crs = "EPSG:32734"; /* the file's coordinates are UTM 34S, it has no crs member */
  }
  const char *contours = ca.path, *dem = ga.path;
  int flat = !isnan(flat_z);
  if ((dem != NULL) + (contours != NULL) + flat != 1 || !fpath || (!outp && !sionna && !preview)) {
    fputs(usage, stderr);
    return CLI_BAD_INPUT;
  }
  if (tiled && !dem) {
    fputs("tbld-scene: --tile needs --dem (the seams lie on the grid's sample lines)\n", stderr);
    return CLI_BAD_INPUT;
  }
  if (tiled) { /* the tile's window of the grid, every sample on its sides kept */
    to.use_window = 1, to.keep_border = 1, qo.keep_border = 1;
    memcpy(to.window, tile, sizeof tile);
  }
  if (dsm && !dem) {
    fputs("tbld-scene: --dsm needs --dem (the DEM the surface model is measured from)\n", stderr);
    return CLI_BAD_INPUT;
  }
  if (outp && !cli_output_format_ok("tbld-scene", outp)) return CLI_BAD_INPUT;
  if (cli_same_output("tbld-scene", outp, "-o", objects, "--objects") || !cli_origin_ok("tbld-scene", origin))
    return CLI_BAD_INPUT;
  cli c;
  if (cli_init(&c, "tbld-scene", quiet) != CLI_OK) return CLI_INTERNAL;
  tbld_grid *g = NULL;
  tbld_contours *ct = NULL;
  tbld_mesh *terrain = NULL, *solids = NULL, *scene = NULL;
  tbld_footprints *fp = NULL;
  double t[7];
  t[0] = cli_now();
  int rc;
  if (contours) {
    rc = tbld_contours_read(c.ctx, contours, &ca.read, &ct);
    if (rc == TBLD_OK && (rc = tbld_terrain_from_contours(c.ctx, ct, &ca.terrain, &terrain, NULL)) != TBLD_OK) {
      cli_fail(&c, "%s: %s", contours, tbld_context_errmsg(c.ctx));
      tbld_contours_free(ct);
      cli_contour_args_free(&ca);
      cli_done(&c);
      return CLI_BAD_INPUT;
    }
    if (rc == TBLD_OK && tbld_contours_crs(c.ctx, ct)) fo.target_crs = tbld_contours_crs(c.ctx, ct);
  } else if (dem) {
    rc = tbld_grid_read(c.ctx, dem, &ga.opts, &g);
    if (rc == TBLD_OK && tiled && cli_window_void(&c, g, tile)) /* a tile all void: an empty shell */
      rc = tbld_mesh_new(c.ctx, NULL, 0, NULL, 0, NULL, NULL, &terrain);
    else if (rc == TBLD_OK) rc = tbld_terrain_from_grid(c.ctx, g, &to, &terrain);
    if (rc == TBLD_OK && *tbld_grid_crs(c.ctx, g)) fo.target_crs = tbld_grid_crs(c.ctx, g);
  } else {
    rc = TBLD_OK;
  }
  t[1] = cli_now();
  eo.roof_tol = tol_buildings; /* neighbouring roofs closer than the buildings' tolerance share one height */
  double fallback = fo.default_height;
  if (dsm) fo.default_height = -1; /* the surface model first, the default height only where it gives none */
  if (rc == TBLD_OK) rc = tbld_footprints_read(c.ctx, fpath, &fo, &fp);
  if (rc == TBLD_OK && flat) { /* the ground under the footprints, in their CRS */
    rc = cli_flat_ground(&c, fp, flat_z, &g);
    if (rc == TBLD_OK) rc = tbld_terrain_from_grid(c.ctx, g, &to, &terrain);
    if (rc == TBLD_OK && *tbld_footprints_crs(c.ctx, fp)) fo.target_crs = tbld_footprints_crs(c.ctx, fp);
  }
  sco.crs = fo.target_crs;
  if (rc == TBLD_OK && dsm) rc = cli_dsm_heights(&c, fp, dsm, g, dsm_p, fallback);
  /* the buildings stand on the terrain mesh itself, so every base is below the surface U* cuts */
  if (rc == TBLD_OK && tiled) rc = cli_tile_buildings(&c, fp, g, &eo, tile, &solids);
  else if (rc == TBLD_OK) rc = tbld_buildings_extrude(c.ctx, fp, NULL, terrain, &eo, &solids);
  t[2] = cli_now();
  const char *stage = NULL; /* from here on the library works on what it made: a failure is its own */
  tbld_ustar_report ur = TBLD_USTAR_REPORT_INIT;
  if (rc == TBLD_OK && tiled) {
    stage = "the tile's join";
    rc = tbld_tile_join(c.ctx, terrain, solids, tile, &scene, &ur);
  } else if (rc == TBLD_OK && !tbld_mesh_num_triangles(c.ctx, solids)) { /* every footprint skipped: the terrain alone */
    cli_info(&c, "warning: no building is left to join: the scene is the terrain alone");
    rc = tbld_mesh_append(c.ctx, terrain, NULL, 0, &scene);
  } else if (rc == TBLD_OK) {
    stage = "U*";
    rc = tbld_ustar(c.ctx, terrain, solids, TBLD_SIDE_POS, TBLD_SIDE_POS, &scene, &ur);
  }
  t[3] = cli_now();
  /* simplified: terrain within its own error bound, walls and roofs within centimetres */
  tbld_simplify_report sr = TBLD_SIMPLIFY_REPORT_INIT;
  co.label_tol[TBLD_LABEL_TERRAIN] = tol_terrain > 0 ? tol_terrain : to.max_error > 0 ? to.max_error : 0.5;
  co.label_tol[TBLD_LABEL_WALL] = co.label_tol[TBLD_LABEL_ROOF] = tol_buildings;
  co.label_tol[TBLD_LABEL_BASE] = co.dist_tol = tol_buildings;
  if (rc == TBLD_OK && simplify && tbld_mesh_num_triangles(c.ctx, scene)) {
    tbld_mesh *s = NULL;
    stage = "simplification";
    rc = tbld_mesh_simplify(c.ctx, scene, &so, &s, &sr);
    if (rc == TBLD_OK) tbld_mesh_free(scene), scene = s;
  }
  t[4] = cli_now();
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  if (rc == TBLD_OK) stage = "the check", rc = tbld_mesh_check(c.ctx, scene, NULL, &r);
  t[5] = cli_now();
  tbld_write_options wo = TBLD_WRITE_OPTIONS_INIT;
  if (rc == TBLD_OK) stage = NULL, rc = cli_origin(&c, scene, origin, &wo, &sco);
  if (rc == TBLD_OK && outp) rc = cli_write(&c, scene, outp, &wo, &sco);
  if (rc == TBLD_OK && sionna) stage = NULL, rc = tbld_scene_write_mitsuba(c.ctx, scene, sionna, &sco);
  size_t nedges = 0;
  if (rc == TBLD_OK && edges) stage = NULL, rc = cli_write_edges(&c, scene, edges, &nedges);
  if (rc == TBLD_OK && preview) stage = NULL, rc = tbld_mesh_preview(c.ctx, scene, preview, NULL);
  int table_failed = rc == TBLD_OK && objects && cli_write_objects(objects, c.ctx, fp) != 0;
  t[6] = cli_now();
  int status = CLI_OK;
  if (rc != TBLD_OK) status = stage ? cli_fail_stage(&c, stage) : cli_fail_ctx(&c);
  else if (table_failed) status = cli_fail(&c, "%s: cannot write the object table", objects);
  else {
    size_t rules[6] = {0};
    for (size_t i = 0; i < tbld_footprints_count(c.ctx, fp); i++) {
      int k = tbld_footprints_height_rule(c.ctx, fp, i);
      rules[k >= 0 && k < 6 ? k : 0]++;
    }
    cli_info(&c, "terrain   %s: %zu triangles (%.2f s)", contours ? contours : dem ? dem : "flat ground",
             tbld_mesh_num_triangles(c.ctx, terrain), t[1] - t[0]);
    cli_info(&c, "buildings %s: %zu footprints (heights: attribute %zu, levels %zu, default %zu, surface %zu), %zu "
             "triangles (%.2f s)", fpath, tbld_footprints_count(c.ctx, fp), rules[TBLD_HEIGHT_ATTRIBUTE],
             rules[TBLD_HEIGHT_LEVELS], rules[TBLD_HEIGHT_DEFAULT], rules[TBLD_HEIGHT_SURFACE],
             tbld_mesh_num_triangles(c.ctx, solids), t[2] - t[1]);
    cli_info(&c, "U*        %zu terrain + %zu building faces kept (%.2f s)", ur.faces_a, ur.faces_b, t[3] - t[2]);
    if (simplify)
      cli_info(&c, "simplify  %zu -> %zu triangles (%.1f %%; terrain within %g m, buildings %g m; %zu polygons, %zu "
               "terrain TINs; %zu slivers below 1 degree, %zu more forced by the input) (%.2f s)", sr.faces_in,
               sr.faces_out, 100.0 * (double)sr.faces_out / (double)sr.faces_in, co.label_tol[TBLD_LABEL_TERRAIN],
               tol_buildings, sr.polygons, sr.heightfields, sr.slivers, sr.slivers_forced, t[4] - t[3]);
    cli_info(&c, "check     %zu triangles, %llu component(s), %llu border loop(s): %s (%.2f s); written to %s",
             tbld_mesh_num_triangles(c.ctx, scene), (unsigned long long)r.components,
             (unsigned long long)r.boundary_loops, r.valid ? "valid" : "NOT valid", t[5] - t[4], outp ? outp : sionna);
    cli_info(&c, "time      terrain %.2f s, buildings %.2f s, U* %.2f s, simplification %.2f s, check %.2f s, writing "
             "%.2f s: %.2f s in all", t[1] - t[0], t[2] - t[1], t[3] - t[2], t[4] - t[3], t[5] - t[4], t[6] - t[5],
             t[6] - t[0]);
    if (edges) cli_info(&c, "edges     %zu diffraction edges written to %s", nedges, edges);
    if (tiled) cli_info(&c, "tile      %.17g,%.17g,%.17g,%.17g: peak memory %.1f MB", tile[0], tile[1], tile[2], tile[3],
                        cli_peak_mb());
    if (!r.valid) status = CLI_FAILED_CHECK, cli_fail(&c, "the joined shell is not valid (run tbld-check)");
  }
  tbld_mesh_free(scene), tbld_mesh_free(solids), tbld_mesh_free(terrain), tbld_footprints_free(fp), tbld_grid_free(g);
  tbld_contours_free(ct);
  cli_contour_args_free(&ca);
  cli_done(&c);
  return status;
}
