/* Grid to terrain shell: options, the window, void handling, full resolution, and the output mesh. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "terrain_internal.h"
#include "../core/versioned.h"

/* Copies the samples inside the window (or all) into L and marks the valid cells. */
static int make_lattice(tbld_context *ctx, const tbld_grid *g, const tbld_terrain_options *o, tbld__lattice *L) {
  const tbld_grid_geometry *G = &g->geom;
  memset(L, 0, sizeof *L);
  size_t i1 = G->nx - 1, j1 = G->ny - 1;
  if (o->use_window) {
    const double *w = o->window;
    if (!(w[0] <= w[2]) || !(w[1] <= w[3]))
      return tbld__error(ctx, TBLD_EINVAL, "window [%g, %g] x [%g, %g] is empty or not a number", w[0], w[2], w[1],
                         w[3]);
    double a = ceil((w[0] - G->x0) / G->dx - 1e-9), b = floor((w[2] - G->x0) / G->dx + 1e-9);
    double c = ceil((w[1] - G->y0) / G->dy - 1e-9), d = floor((w[3] - G->y0) / G->dy + 1e-9);
    a = fmax(a, 0.0), c = fmax(c, 0.0), b = fmin(b, (double)i1), d = fmin(d, (double)j1);
    if (!(b - a >= 1.0) || !(d - c >= 1.0))
      return tbld__error(ctx, TBLD_EINVAL, "window [%g, %g] x [%g, %g] holds fewer than 2 x 2 samples of the grid",
                         w[0], w[2], w[1], w[3]);
    L->i0 = (size_t)a, L->j0 = (size_t)c, i1 = (size_t)b, j1 = (size_t)d;
  }
  L->nx = i1 - L->i0 + 1;
  L->ny = j1 - L->j0 + 1;
  if (L->nx < 2 || L->ny < 2)
    return tbld__error(ctx, TBLD_EINVAL, "a grid of %zu x %zu samples has no cell to triangulate", L->nx, L->ny);
  L->z = tbld__malloc(L->nx * L->ny, sizeof(double));
  if (!L->z) return tbld__error(ctx, TBLD_ENOMEM, "out of memory copying a %zu x %zu window", L->nx, L->ny);
  for (size_t j = 0; j < L->ny; j++) {
    const double *src = g->z + (L->j0 + j) * G->nx + L->i0;
    memcpy(L->z + j * L->nx, src, L->nx * sizeof(double));
    for (size_t i = 0; i < L->nx; i++) L->nvoid += isnan(src[i]) != 0;
  }
  return TBLD_OK;
}

static int mark_cells(tbld_context *ctx, tbld__lattice *L) {
  size_t nx = L->nx, ny = L->ny, nok = 0;
  L->cell_ok = tbld__malloc((nx - 1) * (ny - 1), 1);
  if (!L->cell_ok) return tbld__error(ctx, TBLD_ENOMEM, "out of memory for the void map");
  for (size_t j = 0; j + 1 < ny; j++)
    for (size_t i = 0; i + 1 < nx; i++) {
      const double *z = L->z + j * nx + i;
      int ok = !isnan(z[0]) && !isnan(z[1]) && !isnan(z[nx]) && !isnan(z[nx + 1]);
      L->cell_ok[j * (nx - 1) + i] = (uint8_t)ok;
      nok += (size_t)ok;
    }
  /* Where two voids touch at a corner only, the shell would pinch to a single vertex there (or touch
   * itself if the vertex were split): leave one of the two cells at that corner out too. */
  size_t cx = nx - 1, eroded = 0;
  for (int changed = 1; changed;) {
    changed = 0;
    for (size_t j = 0; j + 2 < ny; j++)
      for (size_t i = 0; i + 2 < nx; i++) {
        uint8_t *c = L->cell_ok + j * cx + i; /* c[0] SW, c[1] SE, c[cx] NW, c[cx + 1] NE of the corner */
        if (c[0] && c[cx + 1] && !c[1] && !c[cx]) c[cx + 1] = 0;
        else if (!c[0] && !c[cx + 1] && c[1] && c[cx]) c[cx] = 0;
        else continue;
        changed = 1, eroded++, nok--;
      }
  }
  if (eroded) tbld__log(ctx, TBLD_LOG_INFO, "terrain: %zu cells left out where voids touch at a corner", eroded);
  if (!nok)
    return tbld__error(ctx, TBLD_EINVAL, "the grid has no cell with four samples (%zu of %zu samples are nodata)",
                       L->nvoid, nx * ny);
  return TBLD_OK;
}

/* The diagonal rule: split along the diagonal whose end heights differ least; ties SW-NE. */
static inline void cell_tris(uint32_t *t, uint32_t a, uint32_t b, uint32_t c, uint32_t d, const double *z,
                             size_t ia, size_t ib, size_t ic, size_t id) {
  /* a = SW, b = SE, c = NW, d = NE */
  if (tbld__diagonal_sw_ne(z[ia], z[ib], z[ic], z[id])) {
    t[0] = a, t[1] = b, t[2] = d, t[3] = a, t[4] = d, t[5] = c;
  } else {
    t[0] = a, t[1] = b, t[2] = c, t[3] = b, t[4] = d, t[5] = c;
  }
}

static void finish_labels(tbld_mesh *m) {
  memset(m->label, TBLD_LABEL_TERRAIN, m->nt);
}

/* Full resolution without voids: every sample is a vertex, in row-major order. */
static int full_dense(tbld_context *ctx, const tbld_grid *g, const tbld__lattice *L, tbld_mesh **out) {
  size_t nx = L->nx, ny = L->ny;
  tbld_mesh *m = tbld__mesh_alloc(nx * ny, 2 * (nx - 1) * (ny - 1));
  if (!m) return tbld__error(ctx, TBLD_ENOMEM, "out of memory for a %zu x %zu terrain", nx, ny);
  const tbld_grid_geometry *G = &g->geom;
  double *p = m->xyz;
  for (size_t j = 0; j < ny; j++) {
    double y = G->y0 + (double)(L->j0 + j) * G->dy;
    const double *z = L->z + j * nx;
    for (size_t i = 0; i < nx; i++, p += 3) p[0] = G->x0 + (double)(L->i0 + i) * G->dx, p[1] = y, p[2] = z[i];
  }
  uint32_t *t = m->tri;
  for (size_t j = 0; j + 1 < ny; j++)
    for (size_t i = 0; i + 1 < nx; i++, t += 6) {
      size_t a = j * nx + i;
      cell_tris(t, (uint32_t)a, (uint32_t)(a + 1), (uint32_t)(a + nx), (uint32_t)(a + nx + 1), L->z, a, a + 1, a + nx,
                a + nx + 1);
    }
  finish_labels(m);
  *out = m;
  return TBLD_OK;
}

/* Full resolution with voids: the valid cells, as a lattice triangulation of the samples they use. */
static int full_sparse(tbld_context *ctx, const tbld__lattice *L, tbld__lattice_tin *T) {
  size_t nx = L->nx, ny = L->ny, ncell = 0;
  memset(T, 0, sizeof *T);
  for (size_t c = 0; c < (nx - 1) * (ny - 1); c++) ncell += L->cell_ok[c];
  uint32_t *map = tbld__malloc(nx * ny, sizeof(uint32_t));
  T->pt = tbld__malloc(nx * ny, sizeof(uint32_t));
  T->tri = tbld__malloc(6 * ncell, sizeof(uint32_t));
  if (!map || !T->pt || !T->tri) {
    free(map), free(T->pt), free(T->tri);
    memset(T, 0, sizeof *T);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for a %zu x %zu terrain", nx, ny);
  }
  memset(map, 0xff, nx * ny * sizeof(uint32_t));
  for (size_t j = 0; j + 1 < ny; j++)
    for (size_t i = 0; i + 1 < nx; i++) {
      if (!L->cell_ok[j * (nx - 1) + i]) continue;
      size_t s[4] = {j * nx + i, j * nx + i + 1, (j + 1) * nx + i, (j + 1) * nx + i + 1};
      uint32_t v[4];
      for (int k = 0; k < 4; k++) {
        if (map[s[k]] == UINT32_MAX) map[s[k]] = (uint32_t)T->npt, T->pt[T->npt++] = (uint32_t)s[k];
        v[k] = map[s[k]];
      }
      cell_tris(T->tri + 6 * T->ntri / 2, v[0], v[1], v[2], v[3], L->z, s[0], s[1], s[2], s[3]);
      T->ntri += 2;
    }
  free(map);
  return TBLD_OK;
}

int tbld__lattice_mesh(tbld_context *ctx, const tbld_grid *g, const tbld__lattice *L, const tbld__lattice_tin *T,
                       tbld_mesh **out) {
  /* Only points used by a triangle become vertices. */
  uint32_t *map = tbld__malloc(T->npt ? T->npt : 1, sizeof(uint32_t));
  if (!map) return tbld__error(ctx, TBLD_ENOMEM, "out of memory building the terrain mesh");
  memset(map, 0xff, T->npt * sizeof(uint32_t));
  size_t nv = 0;
  for (size_t c = 0; c < 3 * T->ntri; c++)
    if (map[T->tri[c]] == UINT32_MAX) map[T->tri[c]] = (uint32_t)nv++;
  tbld_mesh *m = tbld__mesh_alloc(nv, T->ntri);
  if (!m) {
    free(map);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for a terrain of %zu triangles", T->ntri);
  }
  const tbld_grid_geometry *G = &g->geom;
  for (size_t p = 0; p < T->npt; p++) {
    if (map[p] == UINT32_MAX) continue;
    size_t s = T->pt[p], i = s % L->nx, j = s / L->nx;
    double *q = m->xyz + 3 * (size_t)map[p];
    q[0] = G->x0 + (double)(L->i0 + i) * G->dx;
    q[1] = G->y0 + (double)(L->j0 + j) * G->dy;
    q[2] = L->z[s];
  }
  for (size_t c = 0; c < 3 * T->ntri; c++) m->tri[c] = map[T->tri[c]];
  free(map);
  finish_labels(m);
  *out = m;
  return TBLD_OK;
}

static int check_options(tbld_context *ctx, const tbld_grid *g, const tbld_terrain_options *o) {
  if (!(o->max_error >= 0) || isinf(o->max_error))
    return tbld__error(ctx, TBLD_EINVAL, "max_error %g must be zero (full resolution) or positive", o->max_error);
  if (o->voids != TBLD_VOIDS_HOLES && o->voids != TBLD_VOIDS_FILL)
    return tbld__error(ctx, TBLD_EINVAL, "voids must be TBLD_VOIDS_HOLES or TBLD_VOIDS_FILL, not %d", o->voids);
  if (o->max_triangles == 1)
    return tbld__error(ctx, TBLD_EINVAL, "max_triangles 1: a rectangle needs at least 2 triangles");
  if (tbld__grid_is_geographic(g))
    return tbld__error(ctx, TBLD_EINVAL, "the grid is in a geographic CRS (degrees); reproject it to a metric CRS "
                                         "first (tbld_grid_reproject, or --crs EPSG:N)");
  return TBLD_OK;
}

static int grid_terrain_body(tbld_context *ctx, const tbld_grid *g, const tbld_terrain_options *opts, tbld_mesh **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, g, "grid is NULL");
  tbld_terrain_options o;
  int rc = tbld__take_terrain_options(ctx, opts, &o);
  if (rc == TBLD_OK) rc = check_options(ctx, g, &o);
  if (rc != TBLD_OK) return rc;
  tbld__lattice L;
  tbld__lattice_tin T = {0, 0, NULL, NULL};
  rc = make_lattice(ctx, g, &o, &L);
  if (rc == TBLD_OK && L.nvoid == L.nx * L.ny)
    rc = tbld__error(ctx, TBLD_EINVAL, "all %zu samples of the grid are nodata", L.nvoid);
  if (rc == TBLD_OK && L.nvoid && o.voids == TBLD_VOIDS_FILL) {
    rc = tbld__fill_voids(ctx, L.z, L.nx, L.ny);
    L.nvoid = 0;
  }
  if (rc == TBLD_OK && L.nvoid) rc = mark_cells(ctx, &L);
  int adaptive = o.max_error > 0 || o.max_triangles > 0;
  if (rc == TBLD_OK && !adaptive && !L.nvoid) rc = full_dense(ctx, g, &L, out);
  else if (rc == TBLD_OK) {
    rc = adaptive ? tbld__greedy_tin(ctx, &L, o.max_error, o.max_triangles, o.keep_border, &T) : full_sparse(ctx, &L, &T);
    if (rc == TBLD_OK) rc = tbld__lattice_mesh(ctx, g, &L, &T, out);
  }
  free(T.pt), free(T.tri);
  free(L.z), free(L.cell_ok);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld_terrain_from_grid(tbld_context *ctx, const tbld_grid *g, const tbld_terrain_options *opts, tbld_mesh **out) {
  return TBLD__STAGE(ctx, "terrain", grid_terrain_body(ctx, g, opts, out));
}
