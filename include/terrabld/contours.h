/* libterrabld: contour lines (polylines with one elevation each), mesh slicing and contour files. */
#ifndef TERRABLD_CONTOURS_H
#define TERRABLD_CONTOURS_H

#include "common.h"
#include "context.h"
#include "mesh.h"

TBLD_BEGIN_DECLS

/** An immutable set of polylines, each at one elevation, open or closed. \since 0.1 */
typedef struct tbld_contours tbld_contours;

/** Frees a contour set; NULL is ignored. \since 0.1 */
TBLD_API void tbld_contours_free(tbld_contours *c);
/** Number of polylines. \since 0.1 */
TBLD_API size_t tbld_contours_count(tbld_context *ctx, const tbld_contours *c);
/** Borrowed view of polyline i: *npoints xyz triples (a closed polyline does not repeat its first point);
 *  NULL if i is out of range. Valid until the set is freed. \since 0.1 */
TBLD_API const double *tbld_contours_points(tbld_context *ctx, const tbld_contours *c, size_t i, size_t *npoints);
/** Elevation of polyline i (NaN if out of range). \since 0.1 */
TBLD_API double tbld_contours_elevation(tbld_context *ctx, const tbld_contours *c, size_t i);
/** 1 if polyline i is closed, 0 if it is open (it then starts and ends on the mesh border). \since 0.1 */
TBLD_API int tbld_contours_is_closed(tbld_context *ctx, const tbld_contours *c, size_t i);

/** Slices a mesh at every level z0 + k*dz (k any integer) between its lowest and highest vertex: each
 *  triangle crossing a level gives a segment, and segments are joined through the shared edges into
 *  polylines, closed where the surface allows and otherwise ending on the border. A vertex exactly at a
 *  level counts as above it, so every crossing is on an edge and polylines never branch. On a mesh with
 *  normals up, higher ground is on the left of each polyline. Points lie on the mesh edges. dz > 0.
 *  The caller frees *out. \since 0.1 */
TBLD_API int tbld_mesh_slice(tbld_context *ctx, const tbld_mesh *mesh, double z0, double dz, tbld_contours **out);

/** Contour file formats. \since 0.1 */
enum {
  TBLD_CONTOURS_AUTO = 0,    /**< from the extension: .dxf, .txt, .geojson/.json */
  TBLD_CONTOURS_DXF = 1,     /**< DXF LWPOLYLINE entities with elevation (group 38), layer CONTOURS */
  TBLD_CONTOURS_TEXT = 2,    /**< the plain text format of docs/formats.md */
  TBLD_CONTOURS_GEOJSON = 3  /**< GeoJSON LineStrings (x, y, z) with "elev" and "closed" (needs GDAL) */
};

/** Writes the contours (temporary file + rename). crs (EPSG:N or WKT, may be NULL) is recorded where the
 *  format has a place for it (GeoJSON). \since 0.1 */
TBLD_API int tbld_contours_write(tbld_context *ctx, const tbld_contours *c, const char *path, int format,
                                 const char *crs);

TBLD_END_DECLS

#endif /* TERRABLD_CONTOURS_H */
