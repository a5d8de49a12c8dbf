/* libterrabld: elevation grids (rasters of heights with voids) and the ESRI ASCII grid reader. */
#ifndef TERRABLD_GRID_H
#define TERRABLD_GRID_H

#include "common.h"
#include "context.h"

TBLD_BEGIN_DECLS

/** An immutable elevation raster: nx * ny samples, NaN where there is no data (a void). \since 0.1 */
typedef struct tbld_grid tbld_grid;

/** Where the samples are: sample (i, j) sits at (x0 + i*dx, y0 + j*dy), j counted from the south. For a
 *  GeoTIFF or an `xllcorner` ASCII grid the samples are the cell centres. \since 0.1 */
typedef struct tbld_grid_geometry {
  unsigned int version; /**< TBLD_GRID_GEOMETRY_VERSION */
  size_t nx;            /**< samples per row (columns) */
  size_t ny;            /**< rows */
  double x0, y0;        /**< position of the south-west sample */
  double dx, dy;        /**< spacing, > 0 */
  TBLD_ABI_TEST_FIELD
} tbld_grid_geometry;
#define TBLD_GRID_GEOMETRY_VERSION 1
#define TBLD_GRID_GEOMETRY_INIT {TBLD_GRID_GEOMETRY_VERSION, 0, 0, 0.0, 0.0, 1.0, 1.0}
/** Sets *s to TBLD_GRID_GEOMETRY_INIT for version (1 <= version <= TBLD_GRID_GEOMETRY_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_grid_geometry_init(tbld_grid_geometry *s, unsigned int version);

/** Row order of the arrays given to tbld_grid_new(). \since 0.1 */
enum { TBLD_ROWS_NORTH_FIRST = 0, TBLD_ROWS_SOUTH_FIRST = 1 };

/** Creates a grid from values (copied): row r starts at values + r*row_stride (row_stride >= nx), rows
 *  in the given order. Values equal to *nodata (if nodata is not NULL) and NaN become voids; an infinite
 *  value is refused with TBLD_EINVAL naming the cell. The caller frees *out. \since 0.1 */
TBLD_API int tbld_grid_new(tbld_context *ctx, const tbld_grid_geometry *geom, const double *values,
                           size_t row_stride, int row_order, const double *nodata, tbld_grid **out);
/** The same for float32 values. \since 0.1 */
TBLD_API int tbld_grid_new_f32(tbld_context *ctx, const tbld_grid_geometry *geom, const float *values,
                               size_t row_stride, int row_order, const float *nodata, tbld_grid **out);
/** Frees a grid; NULL is ignored. \since 0.1 */
TBLD_API void tbld_grid_free(tbld_grid *grid);

/** Copies the grid's geometry into *out (whose version must be set). \since 0.1 */
TBLD_API int tbld_grid_get_geometry(tbld_context *ctx, const tbld_grid *grid, tbld_grid_geometry *out);
/** Borrowed view of the nx*ny heights, row-major with the southern row first, NaN for voids; valid until
 *  the grid is freed. \since 0.1 */
TBLD_API const double *tbld_grid_values(tbld_context *ctx, const tbld_grid *grid);
/** Number of void samples. \since 0.1 */
TBLD_API size_t tbld_grid_num_voids(tbld_context *ctx, const tbld_grid *grid);

/** The grid's coordinate reference system as WKT, or "" when unknown; borrowed, valid until the grid is
 *  freed or its CRS set again. \since 0.1 */
TBLD_API const char *tbld_grid_crs(tbld_context *ctx, const tbld_grid *grid);
/** Sets the grid's CRS from "EPSG:N", WKT or (with GDAL) anything OSRSetFromUserInput() accepts; it is
 *  stored as WKT. NULL or "" clears it. An unknown CRS is TBLD_EINVAL. \since 0.1 */
TBLD_API int tbld_grid_set_crs(tbld_context *ctx, tbld_grid *grid, const char *crs);

/** Reads an ESRI ASCII grid (.asc): header keys in any case and order (ncols, nrows, xllcorner or
 *  xllcenter, yllcorner or yllcenter, cellsize, optional NODATA_value), CRLF or LF, any whitespace. A
 *  malformed file gives TBLD_EFORMAT naming the file, the line and the row/column. Fewer than 2 x 2
 *  samples is TBLD_EFORMAT too. The caller frees *out. \since 0.1 */
TBLD_API int tbld_grid_read_asc(tbld_context *ctx, const char *path, tbld_grid **out);

/** Options of tbld_grid_read(). \since 0.1 */
typedef struct tbld_grid_read_options {
  unsigned int version;   /**< TBLD_GRID_READ_OPTIONS_VERSION */
  int band;               /**< raster band, from 1 */
  int terrain_rgb;        /**< 1: decode Mapbox Terrain-RGB from bands 1-3: (R*65536 + G*256 + B)/10 - 10000 */
  const char *assume_crs; /**< CRS of a file that has none (NULL: none; degree-like extents then assume EPSG:4326) */
  const char *target_crs; /**< reproject to this CRS (NULL: geographic grids go to the UTM zone of their centre) */
  int keep_geographic;    /**< 1: leave a geographic grid in degrees */
  TBLD_ABI_TEST_FIELD
} tbld_grid_read_options;
#define TBLD_GRID_READ_OPTIONS_VERSION 1
#define TBLD_GRID_READ_OPTIONS_INIT {TBLD_GRID_READ_OPTIONS_VERSION, 1, 0, NULL, NULL, 0}
/** Sets *opts to the defaults of the given version. \since 0.1 */
TBLD_API int tbld_grid_read_options_init(tbld_grid_read_options *opts, unsigned int version);

/** Reads an elevation raster: `.asc` with the built-in reader (plus a `.prj` next to it), anything else
 *  through GDAL (GeoTIFF, DTED, SRTM HGT, PNG, ...). The CRS is kept. A grid without a CRS whose extent and
 *  cell size look like degrees is taken as EPSG:4326, with a warning in the log. Geographic grids are then
 *  reprojected (bilinear) to target_crs or to the UTM zone of their centre, unless keep_geographic. opts
 *  may be NULL. An unreadable file is TBLD_EIO, a malformed one TBLD_EFORMAT. The caller frees *out. \since 0.1 */
TBLD_API int tbld_grid_read(tbld_context *ctx, const char *path, const tbld_grid_read_options *opts,
                            tbld_grid **out);

/** Reprojects a grid (which must have a CRS) to target_crs (EPSG:N, WKT, ...) or, when NULL, from degrees
 *  to the UTM zone of its centre, by bilinear resampling at a similar resolution with square cells;
 *  samples outside the source become voids. Needs GDAL (else TBLD_EUNSUPPORTED). \since 0.1 */
TBLD_API int tbld_grid_reproject(tbld_context *ctx, const tbld_grid *grid, const char *target_crs, tbld_grid **out);

/** Writes a grid (temporary file + rename), the format from the extension: .asc (ESRI ASCII grid, built in,
 *  `xllcorner` at the south-west cell corner, voids as NODATA_value -9999, square cells only) or .tif/.tiff
 *  (GeoTIFF through GDAL, Float64, with the CRS and nodata). \since 0.1 */
TBLD_API int tbld_grid_write(tbld_context *ctx, const tbld_grid *grid, const char *path);

TBLD_END_DECLS

#endif /* TERRABLD_GRID_H */
