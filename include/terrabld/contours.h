/* libterrabld: contour lines (polylines with one elevation each, spot heights): files, mesh slicing, terrain
 * from contours and grids from contours. */
#ifndef TERRABLD_CONTOURS_H
#define TERRABLD_CONTOURS_H

#include "common.h"
#include "context.h"
#include "grid.h"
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
/** Creates a contour set from arrays (copied): polyline i has npoints[i] >= 2 points, given one polyline
 *  after another as x, y pairs in xy, at elevation elev[i]; closed[i] (closed may be NULL: all open) says
 *  whether it closes on itself (a closed polyline does not repeat its first point). nspots spot heights as
 *  x, y, z triples (spots may be NULL when nspots is 0). Non-finite values are TBLD_EINVAL naming the
 *  polyline and point. The caller frees *out. \since 0.1 */
TBLD_API int tbld_contours_new(tbld_context *ctx, size_t n, const size_t *npoints, const double *xy,
                               const double *elev, const uint8_t *closed, size_t nspots, const double *spots,
                               tbld_contours **out);
/** Borrowed view of the spot heights: *nspots x, y, z triples (NULL when there are none). \since 0.1 */
TBLD_API const double *tbld_contours_spots(tbld_context *ctx, const tbld_contours *c, size_t *nspots);
/** The CRS (WKT) of the contours, or NULL when unknown. \since 0.1 */
TBLD_API const char *tbld_contours_crs(tbld_context *ctx, const tbld_contours *c);
/** Sets the CRS (EPSG:N, WKT or a PROJ string; NULL or "" clears it). \since 0.1 */
TBLD_API int tbld_contours_set_crs(tbld_context *ctx, tbld_contours *c, const char *crs);
/** Elevation of polyline i (NaN if out of range). \since 0.1 */
TBLD_API double tbld_contours_elevation(tbld_context *ctx, const tbld_contours *c, size_t i);
/** 1 if polyline i is closed, 0 if it is open (it then starts and ends on the mesh border). \since 0.1 */
TBLD_API int tbld_contours_is_closed(tbld_context *ctx, const tbld_contours *c, size_t i);

/** Slices a mesh at every level z0 + k*dz (k any integer) between its lowest and highest vertex: each
 *  triangle crossing a level gives a segment, and segments are joined through the shared edges into
 *  polylines, closed where the surface allows and otherwise ending on the border. A vertex exactly at a
 *  level counts as above it (by 1e-4 dz), so every crossing is inside an edge, just off such a vertex, and polylines never branch or meet. On a mesh with
 *  normals up, higher ground is on the left of each polyline. Points lie on the mesh edges. dz > 0.
 *  The caller frees *out. \since 0.1 */
TBLD_API int tbld_mesh_slice(tbld_context *ctx, const tbld_mesh *mesh, double z0, double dz, tbld_contours **out);

/** Contour file formats. \since 0.1 */
enum {
  TBLD_CONTOURS_AUTO = 0,    /**< from the extension: .dxf, .txt, .geojson/.json */
  TBLD_CONTOURS_DXF = 1,     /**< DXF LWPOLYLINE entities with elevation (group 38), layer CONTOURS */
  TBLD_CONTOURS_TEXT = 2,    /**< the plain text format of docs/formats.md */
  TBLD_CONTOURS_GEOJSON = 3, /**< GeoJSON LineStrings (x, y, z) with "elev" and "closed" (needs GDAL) */
  TBLD_CONTOURS_OGR = 4      /**< read only: any vector file GDAL/OGR reads (Shapefile, GeoJSON, GPKG, GML) */
};

/** Options of tbld_contours_read(). \since 0.1 */
typedef struct tbld_contours_read_options {
  unsigned int version;  /**< TBLD_CONTOURS_READ_OPTIONS_VERSION */
  int format;            /**< TBLD_CONTOURS_AUTO: .dxf, .txt/.xyz built-in, anything else through OGR */
  const char *layer;     /**< only this layer (DXF layer or OGR layer name, any case); NULL: all */
  const char *elev_attr; /**< OGR: the attribute holding the elevation; NULL: Z, else elev, elevation,
                              elev_m, propertyValue, contour, height, level, altitude, alt, z, value */
  TBLD_ABI_TEST_FIELD
} tbld_contours_read_options;
#define TBLD_CONTOURS_READ_OPTIONS_VERSION 1
#define TBLD_CONTOURS_READ_OPTIONS_INIT {TBLD_CONTOURS_READ_OPTIONS_VERSION, TBLD_CONTOURS_AUTO, NULL, NULL}
/** Sets *opts to the defaults of the given version. \since 0.1 */
TBLD_API int tbld_contours_read_options_init(tbld_contours_read_options *opts, unsigned int version);

/** Reads contour lines (docs/formats.md): DXF (LWPOLYLINE with the elevation in group 38, POLYLINE/VERTEX
 *  2D and 3D, LINE, SPLINE fit points or control polygon with a warning, POINT as spot heights; ASCII DXF
 *  only), the plain text format (also bare "x y z" blocks separated by a blank line or END; a one-point
 *  block is a spot height), and through GDAL every vector file with lines (polygon rings are closed
 *  contours, points are spot heights). A 3D line whose Z varies is refused (it is not a contour). Contours
 *  in degrees are reprojected to the UTM zone of their centre. Errors name the file and the line, entity or
 *  feature. The caller frees *out. \since 0.1 */
TBLD_API int tbld_contours_read(tbld_context *ctx, const char *path, const tbld_contours_read_options *opts,
                                tbld_contours **out);

/** Options of tbld_terrain_from_contours(). \since 0.1 */
typedef struct tbld_contour_terrain_options {
  unsigned int version; /**< TBLD_CONTOUR_TERRAIN_OPTIONS_VERSION */
  int use_bounds;       /**< 1: the boundary is bounds; 0: the bounding rectangle of the contours and spots */
  double bounds[4];     /**< xmin, ymin, xmax, ymax */
  double snap;          /**< ends closer than this are joined, or moved onto the boundary; 0: 1e-9 x extent */
  double densify;       /**< > 0: contour segments longer than this are split (points at the contour's level) */
  int remove_flat;      /**< 1: flat triangles removed by inserting points (default); 0: kept */
  const double *boundary; /**< a boundary polygon instead (x, y pairs, either orientation, not repeating its first
                               point; simple), or NULL; borrowed for the call */
  size_t boundary_points; /**< its points (0: no polygon) */
  TBLD_ABI_TEST_FIELD
} tbld_contour_terrain_options;
#define TBLD_CONTOUR_TERRAIN_OPTIONS_VERSION 1
#define TBLD_CONTOUR_TERRAIN_OPTIONS_INIT \
  {TBLD_CONTOUR_TERRAIN_OPTIONS_VERSION, 0, {0.0, 0.0, 0.0, 0.0}, 0.0, 0.0, 1, NULL, 0}
/** Sets *opts to the defaults of the given version. \since 0.1 */
TBLD_API int tbld_contour_terrain_options_init(tbld_contour_terrain_options *opts, unsigned int version);

/** What tbld_terrain_from_contours() did. \since 0.1 */
typedef struct tbld_contour_terrain_report {
  unsigned int version;     /**< TBLD_CONTOUR_TERRAIN_REPORT_VERSION */
  size_t contours_in;       /**< polylines given */
  size_t contours;          /**< after cleaning */
  size_t joined;            /**< fragments joined end to end to another */
  size_t duplicates;        /**< repeated points and zero-length segments removed */
  size_t closed, open;      /**< contours after cleaning that close on themselves / end on the boundary */
  size_t dangling;          /**< open contours with an end that is not on the boundary (kept as they are) */
  size_t spots, spots_outside; /**< spot heights used / ignored because they lie outside the boundary */
  size_t regions;           /**< regions between contours */
  size_t summits;           /**< regions inside one level only (summits, pits, cut hills at the border) */
  size_t ambiguous;         /**< of these, the ones whose up or down was chosen by the rule */
  size_t flat_found;        /**< flat triangles (three corners at one height) before removal */
  size_t flat_left;         /**< flat triangles in the result */
  size_t inserted;          /**< points inserted (flat removal) */
  double interval;          /**< contour interval found (the most common step between levels) */
  double seconds_clean, seconds_cdt, seconds_heights;
  TBLD_ABI_TEST_FIELD
} tbld_contour_terrain_report;
#define TBLD_CONTOUR_TERRAIN_REPORT_VERSION 1
#define TBLD_CONTOUR_TERRAIN_REPORT_INIT \
  {TBLD_CONTOUR_TERRAIN_REPORT_VERSION, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.0, 0.0, 0.0, 0.0}
/** Sets *s to TBLD_CONTOUR_TERRAIN_REPORT_INIT for version (1 <= version <= TBLD_CONTOUR_TERRAIN_REPORT_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_contour_terrain_report_init(tbld_contour_terrain_report *s, unsigned int version);

/** Builds a terrain shell (label TERRAIN, object -1, normals up) from contour lines: they are cleaned
 *  (fragments meeting end to end joined, repeated points removed, ends within snap of the boundary moved
 *  onto it), closed against the boundary (the rectangle, or the polygon) by the levels of their neighbours, and
 *  triangulated by a
 *  constrained Delaunay triangulation of their points and segments plus the boundary (CGAL). Every point
 *  that is not on a contour (the boundary's corners, inserted points) gets its height from the region it
 *  lies in (the area between contours): between the region's two levels by its distances to the nearest
 *  contour of each; in a region inside one level only (a summit or pit), from the spot heights in it, else
 *  rising (falling) as a parabolic cap to half an interval above (below) the level. Whether such a region
 *  is above or below follows from its neighbours; where nothing tells (all contours closed loops on a
 *  plain), a region touching the boundary is below its level, and the choice is counted as ambiguous.
 *  Flat triangles are removed by inserting the midpoint of an edge (or the centroid). Crossing or touching
 *  contours are TBLD_ESELFINTERSECT naming both and a point; a contour outside the given bounds, fewer than
 *  two levels (with spot heights counted) or NaN are TBLD_EINVAL. opts and report may be NULL; report's
 *  version must be set. The caller frees *out. \since 0.1 */
TBLD_API int tbld_terrain_from_contours(tbld_context *ctx, const tbld_contours *c,
                                        const tbld_contour_terrain_options *opts, tbld_mesh **out,
                                        tbld_contour_terrain_report *report);

/** Writes the contours (temporary file + rename). crs (EPSG:N or WKT, may be NULL) is recorded where the
 *  format has a place for it (GeoJSON). \since 0.1 */
TBLD_API int tbld_contours_write(tbld_context *ctx, const tbld_contours *c, const char *path, int format,
                                 const char *crs);

/** How tbld_contours_to_grid() interpolates. \since 0.1 */
enum {
  TBLD_GRID_BY_TIN = 0,     /**< the contour TIN (tbld_terrain_from_contours) sampled at each grid point */
  TBLD_GRID_BY_KRIGING = 1  /**< ordinary kriging of the contour points and spot heights, fitted variogram */
};

/** Variogram models fitted for kriging (no Gaussian: with the small nuggets contour data give, its systems are
 *  ill-conditioned; measured on Fuji at 5 m it doubled the RMSE). \since 0.1 */
enum {
  TBLD_VARIOGRAM_SPHERICAL = 0,   /**< nugget + sill * (1.5 u - 0.5 u^3), u = h / range (sill beyond) */
  TBLD_VARIOGRAM_EXPONENTIAL = 1, /**< nugget + sill * (1 - exp(-3 u)) */
  TBLD_VARIOGRAM_POWER = 2        /**< nugget + sill * u^exponent, unbounded */
};

/** Options of tbld_contours_to_grid(). \since 0.1 */
typedef struct tbld_contours_grid_options {
  unsigned int version;  /**< TBLD_CONTOURS_GRID_OPTIONS_VERSION */
  int method;            /**< TBLD_GRID_BY_TIN or TBLD_GRID_BY_KRIGING */
  double cell;           /**< sample spacing, > 0 */
  int use_bounds;        /**< 1: samples from (bounds[0], bounds[1]) every cell up to bounds[2], bounds[3];
                              0: over the bounding rectangle of the contours */
  double bounds[4];      /**< xmin, ymin, xmax, ymax */
  size_t neighbours;     /**< kriging: points taken per quadrant around each sample (default 4, so 16) */
  const tbld_contour_terrain_options *terrain; /**< the TIN (both methods use its cleaning and checks); NULL:
                                                    TBLD_CONTOUR_TERRAIN_OPTIONS_INIT (borrowed for the call) */
  TBLD_ABI_TEST_FIELD
} tbld_contours_grid_options;
#define TBLD_CONTOURS_GRID_OPTIONS_VERSION 1
#define TBLD_CONTOURS_GRID_OPTIONS_INIT \
  {TBLD_CONTOURS_GRID_OPTIONS_VERSION, TBLD_GRID_BY_TIN, 0.0, 0, {0.0, 0.0, 0.0, 0.0}, 4, NULL}
/** Sets *opts to the defaults of the given version. \since 0.1 */
TBLD_API int tbld_contours_grid_options_init(tbld_contours_grid_options *opts, unsigned int version);

/** What tbld_contours_to_grid() did; for kriging, the variogram fitted. \since 0.1 */
typedef struct tbld_contours_grid_report {
  unsigned int version;  /**< TBLD_CONTOURS_GRID_REPORT_VERSION */
  size_t nx, ny;         /**< samples */
  size_t points;         /**< data points (contour points and spot heights) */
  int model;             /**< TBLD_VARIOGRAM_* */
  double nugget, sill, range, exponent; /**< gamma(h) = nugget + sill * f(h / range) (exponent: power model) */
  double fit_rms;        /**< RMS misfit of the model to the empirical semivariogram */
  double seconds;
  TBLD_ABI_TEST_FIELD
} tbld_contours_grid_report;
#define TBLD_CONTOURS_GRID_REPORT_VERSION 1
#define TBLD_CONTOURS_GRID_REPORT_INIT {TBLD_CONTOURS_GRID_REPORT_VERSION, 0, 0, 0, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}
/** Sets *s to TBLD_CONTOURS_GRID_REPORT_INIT for version (1 <= version <= TBLD_CONTOURS_GRID_REPORT_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_contours_grid_report_init(tbld_contours_grid_report *s, unsigned int version);

/** A grid from contours (the paper's contours-to-grid conversion). TIN: the contour TIN interpolated at every
 *  sample (linear in its triangle). Kriging (the paper's "stochastic prediction"): the empirical semivariogram
 *  of the contour points at the scale of the neighbourhoods, the best of the spherical, exponential
 *  and power models fitted to it (weighted least squares), then at every sample an ordinary kriging
 *  system over the nearest `neighbours` points in each quadrant. Samples at (x0 + i cell, y0 + j cell); the CRS
 *  is the contours'. Bad input as for tbld_terrain_from_contours(); report may be NULL (its version must be
 *  set). The caller frees *out. \since 0.1 */
TBLD_API int tbld_contours_to_grid(tbld_context *ctx, const tbld_contours *c, const tbld_contours_grid_options *opts,
                                   tbld_grid **out, tbld_contours_grid_report *report);

TBLD_END_DECLS

#endif /* TERRABLD_CONTOURS_H */
