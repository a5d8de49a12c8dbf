/* The preview picture: a shaded oblique view of a mesh (orthographic, z-buffered, faces coloured by material or
 * label, lit from the north-west), rendered at twice the size and averaged down, written as PNG through GDAL. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io_internal.h"
#include "../core/geom.h"
#include "../core/versioned.h"
#ifdef TBLD_HAVE_GDAL
#include <cpl_error.h>
#include <gdal.h>
#endif

#define SS 2 /* samples per pixel side */

/* The camera: right, up and forward unit vectors, the centre, and the scale from metres to samples. */
typedef struct {
  double r[3], u[3], f[3], c[3], z, scale, off[2];
  int w, h; /* in samples */
} camera;

static void view(const camera *C, const double *p, double out[3]) {
  double q[3] = {p[0] - C->c[0], p[1] - C->c[1], (p[2] - C->c[2]) * C->z};
  out[0] = C->off[0] + C->scale * tbld__dot(q, C->r);
  out[1] = C->off[1] - C->scale * tbld__dot(q, C->u);
  out[2] = tbld__dot(q, C->f);
}

/* The box to frame: the buildings' (faces not labelled terrain) with a margin of a quarter of their extent, at
 * least 20 m, unless o->whole or there are none; else the whole mesh's. */
static void frame(const tbld_mesh *m, const tbld_preview_options *o, double b[6]) {
  tbld__bbox(m->xyz, m->nv, b);
  double f[6] = {INFINITY, INFINITY, INFINITY, -INFINITY, -INFINITY, -INFINITY};
  for (size_t t = 0; !o->whole && t < m->nt; t++)
    if (m->label[t] != TBLD_LABEL_TERRAIN)
      for (int k = 0; k < 3; k++)
        for (int j = 0; j < 3; j++) f[j] = fmin(f[j], tbld__vtx(m, t, k)[j]), f[j + 3] = fmax(f[j + 3], tbld__vtx(m, t, k)[j]);
  if (!(f[0] <= f[3])) return;
  double pad = fmax(20.0, 0.25 * fmax(f[3] - f[0], f[4] - f[1]));
  for (int j = 0; j < 2; j++) b[j] = fmax(b[j], f[j] - pad), b[j + 3] = fmin(b[j + 3], f[j + 3] + pad);
  b[2] = fmax(b[2], f[2] - pad), b[5] = f[5];
}

/* Looks from azimuth az (clockwise from north, where the camera stands) down el degrees at the framed box. */
static void aim(camera *C, const tbld_mesh *m, const tbld_preview_options *o) {
  double az = o->azimuth_deg * M_PI / 180, el = o->elevation_deg * M_PI / 180, b[6];
  frame(m, o, b);
  C->z = o->z_scale;
  for (int k = 0; k < 3; k++) C->c[k] = 0.5 * (b[k] + b[k + 3]);
  double f[3] = {-sin(az) * cos(el), -cos(az) * cos(el), -sin(el)}, up[3] = {0, 0, 1};
  memcpy(C->f, f, sizeof f);
  tbld__cross(C->f, up, C->r), tbld__normalize(C->r);
  tbld__cross(C->r, C->f, C->u);
  C->w = SS * o->width, C->h = SS * o->height, C->scale = 1, C->off[0] = C->off[1] = 0;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int k = 0; k < 8; k++) { /* the box's corners in view */
    double p[3] = {b[(k & 1) ? 3 : 0], b[(k & 2) ? 4 : 1], b[(k & 4) ? 5 : 2]}, q[3];
    view(C, p, q);
    for (int j = 0; j < 2; j++) lo[j] = fmin(lo[j], q[j]), hi[j] = fmax(hi[j], q[j]);
  }
  double sx = 0.94 * C->w / fmax(hi[0] - lo[0], 1e-9), sy = 0.94 * C->h / fmax(hi[1] - lo[1], 1e-9);
  C->scale = fmin(sx, sy);
  C->off[0] = 0.5 * C->w - C->scale * 0.5 * (lo[0] + hi[0]);
  C->off[1] = 0.5 * C->h - C->scale * 0.5 * (lo[1] + hi[1]);
}

/* Label colours: unknown grey, terrain green, wall light grey, roof red-brown, base dark grey. */
static const float label_rgb[TBLD_LABEL_COUNT][3] = {
    {0.6f, 0.6f, 0.6f}, {0.45f, 0.6f, 0.3f}, {0.88f, 0.86f, 0.82f}, {0.72f, 0.3f, 0.22f}, {0.3f, 0.3f, 0.3f}};

/* Face f's shaded colour: its material's or label's, lit by a sun in the north-west 50 degrees up, and the sky. */
static void shade(const tbld_mesh *m, size_t f, const camera *C, int by_label, float rgb[3]) {
  double n[3], sun[3] = {-0.45, 0.45, 0.77};
  tbld__tri_normal(m, f, n);
  n[2] /= C->z > 0 ? C->z : 1, tbld__normalize(n);
  if (tbld__dot(n, C->f) > 0) n[0] = -n[0], n[1] = -n[1], n[2] = -n[2]; /* its side towards the camera */
  double lit = 0.38 + 0.5 * fmax(0.0, tbld__dot(n, sun)) + 0.12 * fmax(0.0, n[2]);
  int l = m->label[f] < TBLD_LABEL_COUNT ? m->label[f] : 0;
  float c[3];
  if (by_label) memcpy(c, label_rgb[l], sizeof c);
  else tbld__material_rgb(tbld__face_material(m, f), c);
  for (int k = 0; k < 3; k++) rgb[k] = (float)fmin(1.0, c[k] * lit);
}

/* Draws triangle f into the colour and depth buffers (nearer wins). */
static void raster(const tbld_mesh *m, size_t f, const camera *C, int by_label, float *img, float *depth) {
  double p[3][3];
  for (int k = 0; k < 3; k++) view(C, tbld__vtx(m, f, k), p[k]);
  double area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
  if (area == 0 || !isfinite(area)) return;
  float rgb[3];
  shade(m, f, C, by_label, rgb);
  int x0 = (int)fmax(0, floor(fmin(p[0][0], fmin(p[1][0], p[2][0])))), x1 = (int)fmin(C->w - 1, ceil(fmax(p[0][0], fmax(p[1][0], p[2][0]))));
  int y0 = (int)fmax(0, floor(fmin(p[0][1], fmin(p[1][1], p[2][1])))), y1 = (int)fmin(C->h - 1, ceil(fmax(p[0][1], fmax(p[1][1], p[2][1]))));
  for (int y = y0; y <= y1; y++)
    for (int x = x0; x <= x1; x++) {
      double px = x + 0.5, py = y + 0.5;
      double w0 = ((p[1][0] - px) * (p[2][1] - py) - (p[2][0] - px) * (p[1][1] - py)) / area;
      double w1 = ((p[2][0] - px) * (p[0][1] - py) - (p[0][0] - px) * (p[2][1] - py)) / area;
      double w2 = 1 - w0 - w1;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      float d = (float)(w0 * p[0][2] + w1 * p[1][2] + w2 * p[2][2]);
      size_t i = (size_t)y * (size_t)C->w + (size_t)x;
      if (d >= depth[i]) continue;
      depth[i] = d;
      memcpy(img + 3 * i, rgb, sizeof rgb);
    }
}

/* The picture (w x h RGB bytes, rows from the top): the mesh over a pale sky, averaged from SS x SS samples. */
static int render(tbld_context *ctx, const tbld_mesh *m, const tbld_preview_options *o, unsigned char *out) {
  camera C;
  aim(&C, m, o);
  size_t ns = (size_t)C.w * (size_t)C.h;
  float *img = tbld__malloc(3 * ns, sizeof(float)), *depth = tbld__malloc(ns, sizeof(float));
  if (!img || !depth) {
    free(img), free(depth);
    return tbld__error(ctx, TBLD_ENOMEM, "preview: out of memory for %d x %d pixels", o->width, o->height);
  }
  for (size_t i = 0; i < ns; i++) {
    float t = (float)(i / (size_t)C.w) / (float)C.h; /* sky: lighter towards the horizon */
    img[3 * i] = 0.80f + 0.15f * t, img[3 * i + 1] = 0.87f + 0.10f * t, img[3 * i + 2] = 0.96f, depth[i] = INFINITY;
  }
  int rc = TBLD_OK;
  for (size_t f = 0; f < m->nt && rc == TBLD_OK; f++) {
    if (!(f & 0xfff)) rc = tbld__progress(ctx, 0.9 * (double)f / (double)m->nt);
    raster(m, f, &C, o->colour_by == TBLD_PREVIEW_LABEL, img, depth);
  }
  for (int y = 0; rc == TBLD_OK && y < o->height; y++)
    for (int x = 0; x < o->width; x++)
      for (int k = 0; k < 3; k++) {
        float s = 0;
        for (int j = 0; j < SS * SS; j++) s += img[3 * ((size_t)(SS * y + j / SS) * (size_t)C.w + (size_t)(SS * x + j % SS)) + k];
        out[3 * ((size_t)y * (size_t)o->width + (size_t)x) + k] = (unsigned char)lrintf(255.0f * s / (SS * SS));
      }
  free(img), free(depth);
  return rc;
}

#ifdef TBLD_HAVE_GDAL
/* The picture as PNG at path, through an in-memory GDAL dataset, into a temporary renamed into place. */
static int write_png(tbld_context *ctx, const unsigned char *px, int w, int h, const char *path) {
  GDALAllRegister();
  tbld__afile af;
  int rc = tbld__afile_open(ctx, &af, path);
  if (rc != TBLD_OK) return rc;
  fclose(af.f), af.f = NULL; /* GDAL writes the temporary by its name */
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
  GDALDriverH mem = GDALGetDriverByName("MEM"), png = GDALGetDriverByName("PNG");
  GDALDatasetH ds = mem && png ? GDALCreate(mem, "", w, h, 3, GDT_Byte, NULL) : NULL, out = NULL;
  if (ds) {
    int bands[3] = {1, 2, 3};
    if (GDALDatasetRasterIO(ds, GF_Write, 0, 0, w, h, (void *)px, w, h, GDT_Byte, 3, bands, 3, 3 * w, 1) == CE_None)
      out = GDALCreateCopy(png, af.tmppath, ds, 0, NULL, NULL, NULL);
    GDALClose(ds);
  }
  if (out) GDALClose(out);
  else rc = tbld__error(ctx, TBLD_EIO, "%s: cannot write the PNG: %s", path, *CPLGetLastErrorMsg() ? CPLGetLastErrorMsg() : "no PNG driver");
  CPLPopErrorHandler();
  if (rc != TBLD_OK) {
    tbld__afile_abort(&af);
    return rc;
  }
  char aux[4200]; /* GDAL may leave a .aux.xml beside the temporary */
  snprintf(aux, sizeof aux, "%s.aux.xml", af.tmppath);
  unlink(aux);
  return tbld__afile_commit(ctx, &af);
}
#endif

static int preview_body(tbld_context *ctx, const tbld_mesh *m, const char *path, const tbld_preview_options *opts) {
  tbld_preview_options o;
  if (tbld__take_preview_options(ctx, opts, &o) != TBLD_OK) return TBLD_EINVAL;
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    return tbld__error(ctx, TBLD_EINVAL, "%s: a preview of %d x %d pixels (each side 16 to 8192)", path, o.width, o.height);
  if (!(o.elevation_deg > 0 && o.elevation_deg <= 90) || !isfinite(o.azimuth_deg) || !(o.z_scale > 0 && isfinite(o.z_scale)))
    return tbld__error(ctx, TBLD_EINVAL, "%s: elevation %g (want 0 < e <= 90), azimuth %g, z scale %g (want > 0)", path,
                       o.elevation_deg, o.azimuth_deg, o.z_scale);
  if (!m->nt) return tbld__error(ctx, TBLD_EINVAL, "%s: the mesh has no face to draw", path);
#ifdef TBLD_HAVE_GDAL
  unsigned char *px = tbld__malloc((size_t)o.width * (size_t)o.height, 3);
  if (!px) return tbld__error(ctx, TBLD_ENOMEM, "preview: out of memory");
  int rc = render(ctx, m, &o, px);
  if (rc == TBLD_OK) rc = write_png(ctx, px, o.width, o.height, path);
  free(px);
  return rc;
#else
  (void)render;
  return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: a PNG preview needs GDAL, and this build has none", path);
#endif
}

int tbld_mesh_preview(tbld_context *ctx, const tbld_mesh *mesh, const char *path, const tbld_preview_options *opts) {
  TBLD_CHECK_ARG(ctx, mesh && path, "mesh or path is NULL");
  return TBLD__STAGE(ctx, "preview", preview_body(ctx, mesh, path, opts));
}
