/* Extrusion of footprints to closed solids on the terrain: ground reference, base below it, walls, CDT roof. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../shim/shim.h"
#include "clip.h"
#include "ground.h"
#include "solids.h"
#include "../core/versioned.h"

/* One closed solid: base copies of the ring points at zb, roof copies at zr, CDT roof and base, walls. */
static int solid(tbld_context *ctx, tbld__lmesh *b, const tbld__footprint *f, double zb, double zr, int32_t object) {
  size_t n = tbld__footprint_npoints(f);
  uint32_t *ct = NULL;
  size_t nct = 0;
  int rc = tbld_shim_polygon_cdt(ctx, f->xy, f->sizes, f->nrings, &ct, &nct);
  if (rc != TBLD_OK) return rc;
  if (b->nv + 2 * n > UINT32_MAX || !tbld__lmesh_reserve(b, 2 * n, 2 * nct + 2 * n)) {
    free(ct);
    return tbld__error(ctx, TBLD_ENOMEM, "footprint '%s': out of memory", f->id);
  }
  uint32_t v0 = (uint32_t)b->nv;
  for (size_t k = 0; k < n; k++) {
    double *p = b->xyz + 3 * (b->nv + k), *q = b->xyz + 3 * (b->nv + n + k);
    p[0] = q[0] = f->xy[2 * k], p[1] = q[1] = f->xy[2 * k + 1];
    p[2] = zb, q[2] = zr;
  }
  b->nv += 2 * n;
  uint32_t top = v0 + (uint32_t)n;
  for (size_t t = 0; t < nct; t++) {
    const uint32_t *c = ct + 3 * t;
    tbld__lmesh_face(b, top + c[0], top + c[1], top + c[2], TBLD_LABEL_ROOF, object); /* CCW from above: up */
    tbld__lmesh_face(b, v0 + c[0], v0 + c[2], v0 + c[1], TBLD_LABEL_BASE, object);    /* reversed: down */
  }
  free(ct);
  size_t off = 0;
  for (size_t r = 0; r < f->nrings; off += f->sizes[r], r++) /* outer CCW, holes CW: outward is on the right */
    for (size_t k = 0; k < f->sizes[r]; k++) {
      uint32_t p = v0 + (uint32_t)(off + k), q = v0 + (uint32_t)(off + (k + 1) % f->sizes[r]);
      tbld__lmesh_face(b, p, q, q + (uint32_t)n, TBLD_LABEL_WALL, object);
      tbld__lmesh_face(b, p, q + (uint32_t)n, p + (uint32_t)n, TBLD_LABEL_WALL, object);
    }
  return TBLD_OK;
}

/* The parts of footprint f inside rect, each a solid. */
static int clipped_solid(tbld_context *ctx, tbld__lmesh *b, const tbld__footprint *f, const double rect[4], double zb,
                         double zr, int32_t object) {
  tbld__polys parts;
  memset(&parts, 0, sizeof parts);
  int rc = tbld__clip_rect(f->xy, f->sizes, f->nrings, rect, &parts);
  if (rc == TBLD_EDEGENERATE)
    rc = tbld__error(ctx, rc, "footprint '%s': a corner lies on a side of the tile: move the tiling by a little", f->id);
  for (size_t q = 0; rc == TBLD_OK && q < parts.n; q++) {
    tbld__footprint g = *f;
    g.xy = parts.p[q].xy, g.sizes = parts.p[q].sizes, g.nrings = parts.p[q].nrings;
    rc = solid(ctx, b, &g, zb, zr, object);
  }
  tbld__polys_free(&parts);
  return rc == TBLD_ENOMEM ? tbld__error(ctx, rc, "footprint '%s': out of memory cutting it", f->id) : rc;
}

static int check_options(tbld_context *ctx, const tbld_extrude_options *o) {
  if (o->ground < TBLD_GROUND_MIN || o->ground > TBLD_GROUND_ABSOLUTE)
    return tbld__error(ctx, TBLD_EINVAL, "unknown ground reference %d", o->ground);
  if (o->ground == TBLD_GROUND_PERCENTILE && !(o->percentile >= 0 && o->percentile <= 100))
    return tbld__error(ctx, TBLD_EINVAL, "ground percentile %g is not in 0-100", o->percentile);
  if (!(o->snap >= 0 && o->snap < 1)) return tbld__error(ctx, TBLD_EINVAL, "snap tolerance %g m is not in [0, 1)", o->snap);
  if (!(o->roof_tol >= 0) || !isfinite(o->roof_tol))
    return tbld__error(ctx, TBLD_EINVAL, "roof tolerance %g m is not a distance", o->roof_tol);
  if (o->use_clip && !(o->clip[0] < o->clip[2] && o->clip[1] < o->clip[3] && isfinite(o->clip[0]) &&
                       isfinite(o->clip[1]) && isfinite(o->clip[2]) && isfinite(o->clip[3])))
    return tbld__error(ctx, TBLD_EINVAL, "clip rectangle (%g, %g, %g, %g) is empty or not finite", o->clip[0], o->clip[1],
                       o->clip[2], o->clip[3]);
  if (!isfinite(o->flat_ground)) return tbld__error(ctx, TBLD_EINVAL, "flat ground height is not finite");
  if (!(o->base_margin > 0) || !isfinite(o->base_margin))
    return tbld__error(ctx, TBLD_EINVAL, "base margin %g must be positive: a base on the terrain would be coplanar "
                                         "with it", o->base_margin);
  return TBLD_OK;
}

/* Each face takes the material its footprint (its object) gives its label: the roof's to roofs, the walls' to
 * walls and bases. */
static void footprint_materials(const tbld_footprints *fp, tbld_mesh *m) {
  for (size_t f = 0; f < m->nt; f++) {
    int32_t o = m->object[f];
    if (o < 0 || (size_t)o >= fp->n) continue;
    const tbld__footprint *F = fp->items + o;
    m->material[f] = m->label[f] == TBLD_LABEL_ROOF ? F->roof_material : F->wall_material;
  }
}

static int extrude_body(tbld_context *ctx, const tbld_footprints *fp, const tbld_grid *grid, const tbld_mesh *mesh,
                        const tbld_extrude_options *opts, tbld_mesh **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, fp, "footprints is NULL");
  TBLD_CHECK_ARG(ctx, !(grid && mesh), "give the terrain as a grid or as a mesh, not both");
  tbld_extrude_options o;
  int rc = tbld__take_extrude_options(ctx, opts, &o);
  if (rc == TBLD_OK) rc = check_options(ctx, &o);
  if (rc != TBLD_OK) return rc;
  tbld__sampler s;
  if (!tbld__sampler_init(&s, grid, mesh)) return tbld__error(ctx, TBLD_ENOMEM, "out of memory indexing the terrain");
  tbld__lmesh b;
  memset(&b, 0, sizeof b);
  size_t skipped = 0, nmerge = 0;
  char names[200] = ""; /* the first skipped footprints' ids, for the warning */
  int more = 0;
  double *roof = tbld__malloc(fp->n + 1, sizeof(double)), *zlow = tbld__malloc(fp->n + 1, sizeof(double));
  size_t *merge = tbld__malloc(fp->n + 1, sizeof(size_t));
  if (!roof || !zlow || !merge) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory for %zu footprints", fp->n);
  for (size_t i = 0; i < fp->n && rc == TBLD_OK; i++) {
    if (i % 256 == 0 && (rc = tbld__progress(ctx, 0.2 * (double)i / (double)fp->n)) != TBLD_OK) break;
    const tbld__footprint *f = fp->items + i;
    double low = o.flat_ground;
    int st = TBLD_OK;
    if (grid || mesh) st = tbld__sampler_polygon(&s, f, &low);
    else s.nz = 0;
    if (st == TBLD__NOMEM) {
      rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory sampling the terrain");
      break;
    }
    if (st == TBLD__OUTSIDE) {
      if (o.skip_outside) {
        skipped++;
        size_t used = strlen(names);
        if (!more && used + strlen(f->id) + 5 < sizeof names)
          snprintf(names + used, sizeof names - used, "%s'%s'", used ? ", " : "", f->id);
        else
          more = 1;
        tbld__log(ctx, TBLD_LOG_INFO, "footprint '%s' is not wholly over the terrain: skipped", f->id);
        continue;
      }
      rc = tbld__error(ctx, TBLD_EINVAL, "footprint '%s' (near %.3f, %.3f) is not wholly over the terrain (skip such "
                                         "footprints with skip_outside / --skip-outside)", f->id, f->xy[0], f->xy[1]);
      break;
    }
    if (f->rule == TBLD_HEIGHT_UNKNOWN) {
      rc = tbld__error(ctx, TBLD_EINVAL, "footprint '%s' has no height (give a height attribute or a default height)",
                       f->id);
      break;
    }
    double ground = s.nz ? tbld__ground_ref(s.zs, s.nz, o.ground, o.percentile) : o.flat_ground;
    double zr = o.ground == TBLD_GROUND_ABSOLUTE ? f->height : ground + f->height, zb = low - o.base_margin;
    if (f->min_height > 0) zb = (o.ground == TBLD_GROUND_ABSOLUTE ? 0.0 : ground) + f->min_height;
    if (!(zr > zb)) {
      rc = tbld__error(ctx, TBLD_EINVAL, "footprint '%s': roof at %.3f is not above the base at %.3f", f->id, zr, zb);
      break;
    }
    roof[i] = zr, zlow[i] = low;
    if (f->min_height > 0) { /* a raised part stands alone: it does not reach the ground */
      rc = o.use_clip ? clipped_solid(ctx, &b, f, o.clip, zb, zr, (int32_t)i) : solid(ctx, &b, f, zb, zr, (int32_t)i);
      if (rc != TBLD_OK) {
        char why[512];
        snprintf(why, sizeof why, "%s", tbld_context_errmsg(ctx));
        tbld__error(ctx, rc, "footprint '%s': %s", f->id, why);
      }
    } else {
      merge[nmerge++] = i;
    }
  }
  if (rc == TBLD_OK) rc = tbld__extrude_blocks(ctx, fp, merge, nmerge, roof, zlow, o.base_margin, o.snap, o.roof_tol,
                                             o.use_clip ? o.clip : NULL, &b);
  free(roof), free(zlow), free(merge);
  tbld__sampler_free(&s);
  if (rc == TBLD_OK && !(*out = tbld__lmesh_mesh(&b)))
    rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory for %zu building faces", b.nt);
  if (rc == TBLD_OK) footprint_materials(fp, *out);
  tbld__lmesh_free(&b);
  if (rc == TBLD_OK && skipped)
    tbld__log(ctx, TBLD_LOG_WARNING, "%zu of %zu footprints skipped: not wholly over the terrain (%s%s)", skipped, fp->n,
              names, more ? ", ..." : "");
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld_buildings_extrude(tbld_context *ctx, const tbld_footprints *fp, const tbld_grid *grid, const tbld_mesh *mesh,
                           const tbld_extrude_options *opts, tbld_mesh **out) {
  return TBLD__STAGE(ctx, "buildings", extrude_body(ctx, fp, grid, mesh, opts, out));
}
