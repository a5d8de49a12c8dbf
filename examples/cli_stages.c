/* The terrain and building flags tbld-terrain, tbld-buildings and tbld-scene share: the terrain's options,
 * the local origin, heights from a surface model, the object table, a flat ground under the footprints. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int cli_parse_rect(const char *s, double w[4]) {
  char *end;
  for (int k = 0; k < 4; k++) {
    w[k] = strtod(s, &end);
    if (end == s || (k < 3 && *end != ',') || (k == 3 && *end)) return 0;
    s = end + 1;
  }
  return 1;
}

int cli_terrain_option(int argc, char **argv, int *i, tbld_terrain_options *to, const char *prog) {
  const char *a = argv[*i];
  if (strcmp(a, "--max-error") && strcmp(a, "--max-triangles") && strcmp(a, "--voids") && strcmp(a, "--window"))
    return 0;
  if (*i + 1 >= argc) {
    fprintf(stderr, "%s: %s needs a value\n", prog, a);
    return -1;
  }
  const char *v = argv[++*i];
  double d = 0;
  int num = cli_parse_double(v, &d);
  if (!strcmp(a, "--max-error") && num && d > 0 && isfinite(d)) to->max_error = d;
  else if (!strcmp(a, "--max-triangles") && num && d >= 2 && d <= 4e9 && d == floor(d)) to->max_triangles = (size_t)d;
  else if (!strcmp(a, "--voids") && (!strcmp(v, "holes") || !strcmp(v, "fill")))
    to->voids = v[0] == 'h' ? TBLD_VOIDS_HOLES : TBLD_VOIDS_FILL;
  else if (!strcmp(a, "--window") && cli_parse_rect(v, to->window)) to->use_window = 1;
  else {
    const char *want = a[2] == 'v' ? "holes or fill" : a[2] == 'w' ? "X0,Y0,X1,Y1" :
                       a[6] == 'e' ? "a positive number" : "a whole number >= 2";
    fprintf(stderr, "%s: %s wants %s, got '%s'\n", prog, a, want, v);
    return -1;
  }
  return 1;
}

int cli_origin_ok(const char *prog, const char *origin) {
  double o[3];
  if (!origin || !strcmp(origin, "auto") || cli_parse_xyz(origin, o)) return 1;
  fprintf(stderr, "%s: --origin wants X,Y,Z or auto, got '%s'\n", prog, origin);
  return 0;
}

int cli_origin(const cli *c, const tbld_mesh *m, const char *origin, tbld_write_options *wo, tbld_scene_options *so) {
  if (!origin) return TBLD_OK;
  double o[3];
  if (!strcmp(origin, "auto")) { /* the bounding box's minimum corner, rounded down to the kilometre */
    double b[6];
    int rc = tbld_mesh_bbox(c->ctx, m, b);
    if (rc != TBLD_OK) return rc;
    for (int k = 0; k < 3; k++) o[k] = floor(b[k] / 1000.0) * 1000.0;
  } else if (!cli_parse_xyz(origin, o)) {
    cli_fail(c, "--origin wants X,Y,Z or auto, got '%s'", origin);
    return TBLD_EINVAL;
  }
  if (wo) wo->use_origin = 1, memcpy(wo->origin, o, sizeof o);
  /* a scene has a local origin anyway (the centre of its box): auto keeps that one */
  if (so && strcmp(origin, "auto")) so->use_origin = 1, memcpy(so->origin, o, sizeof o);
  return TBLD_OK;
}

int cli_dsm_heights(const cli *c, tbld_footprints *fp, const char *dsm, const tbld_grid *dem, double percentile,
                    double fallback) {
  if (!dem) {
    cli_fail(c, "--dsm needs the terrain to be a grid (the DEM the surface model is measured from)");
    return TBLD_EINVAL;
  }
  tbld_grid *s = NULL;
  int rc = tbld_grid_read(c->ctx, dsm, NULL, &s);
  if (rc == TBLD_OK) rc = tbld_footprints_heights_from_surface(c->ctx, fp, s, dem, percentile, 0);
  if (rc == TBLD_OK && fallback > 0) rc = tbld_footprints_default_heights(c->ctx, fp, fallback);
  tbld_grid_free(s);
  return rc;
}

int cli_write_objects(const char *path, tbld_context *ctx, const tbld_footprints *fp) {
  static const char *const rules[] = {"unknown", "attribute", "levels", "default", "given", "surface"};
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) return -1;
  fputs("object,id,height,rule\n", f);
  for (size_t i = 0; i < tbld_footprints_count(ctx, fp); i++) {
    int r = tbld_footprints_height_rule(ctx, fp, i);
    fprintf(f, "%zu,\"", i);
    for (const char *s = tbld_footprints_id(ctx, fp, i); *s; s++) fputs(*s == '"' ? "\"\"" : (char[2]){*s, 0}, f);
    fprintf(f, "\",%.3f,%s\n", tbld_footprints_height(ctx, fp, i), rules[r >= 0 && r <= 5 ? r : 0]);
  }
  int bad = ferror(f) | fclose(f);
  if (bad || rename(tmp, path) != 0) {
    remove(tmp);
    return -1;
  }
  return 0;
}

int cli_flat_ground(const cli *c, const tbld_footprints *fp, double z, tbld_grid **out) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (size_t i = 0; i < tbld_footprints_count(c->ctx, fp); i++) {
    size_t n = 0;
    const double *p = tbld_footprints_ring(c->ctx, fp, i, 0, &n);
    for (size_t k = 0; k < n; k++)
      x0 = fmin(x0, p[2 * k]), x1 = fmax(x1, p[2 * k]), y0 = fmin(y0, p[2 * k + 1]), y1 = fmax(y1, p[2 * k + 1]);
  }
  if (!(x1 >= x0)) {
    cli_fail(c, "--flat-ground: no footprint to lay the ground under");
    return TBLD_EINVAL;
  }
  /* the footprints' box and a margin of a tenth of it (10 m at least), sampled 9 x 9: a flat TIN */
  double m = fmax(10.0, 0.1 * fmax(x1 - x0, y1 - y0)), values[81];
  tbld_grid_geometry g = TBLD_GRID_GEOMETRY_INIT;
  g.nx = g.ny = 9, g.x0 = x0 - m, g.y0 = y0 - m, g.dx = (x1 - x0 + 2 * m) / 8, g.dy = (y1 - y0 + 2 * m) / 8;
  for (int k = 0; k < 81; k++) values[k] = z;
  int rc = tbld_grid_new(c->ctx, &g, values, 9, TBLD_ROWS_NORTH_FIRST, NULL, out);
  if (rc == TBLD_OK && *tbld_footprints_crs(c->ctx, fp)) rc = tbld_grid_set_crs(c->ctx, *out, tbld_footprints_crs(c->ctx, fp));
  return rc;
}
