/* libterrabld: building footprints (validated polygons with heights), their files, and extrusion to solids. */
#ifndef TERRABLD_BUILDINGS_H
#define TERRABLD_BUILDINGS_H

#include "common.h"
#include "context.h"
#include "grid.h"
#include "mesh.h"

TBLD_BEGIN_DECLS

/** A set of footprints: polygons with holes, each with an id, a height rule and heights. \since 0.1 */
typedef struct tbld_footprints tbld_footprints;

/** Where a footprint's height came from. \since 0.1 */
enum {
  TBLD_HEIGHT_UNKNOWN = 0,  /**< no height (extrusion refuses it) */
  TBLD_HEIGHT_ATTRIBUTE = 1,/**< the height attribute */
  TBLD_HEIGHT_LEVELS = 2,   /**< levels x floor height */
  TBLD_HEIGHT_DEFAULT = 3,  /**< the default height */
  TBLD_HEIGHT_GIVEN = 4,    /**< given by the caller (tbld_footprints_add) */
  TBLD_HEIGHT_SURFACE = 5   /**< a percentile of DSM - DEM inside the footprint */
};

/** A new, empty set in the given CRS (EPSG:N, WKT; NULL for unknown). The caller frees *out. \since 0.1 */
TBLD_API int tbld_footprints_new(tbld_context *ctx, const char *crs, tbld_footprints **out);
/** Frees a set; NULL is ignored. \since 0.1 */
TBLD_API void tbld_footprints_free(tbld_footprints *fp);

/** Adds one footprint, validated and repaired: rings[0] is the outer ring, the others holes; ring r has
 *  ring_sizes[r] points (x, y) taken in order from xy. A ring may repeat its first point at its end;
 *  repeated and collinear points are dropped; the outer ring is made counter-clockwise and holes
 *  clockwise. A ring with fewer than 3 distinct points or no area, a non-finite coordinate, a ring that
 *  crosses itself or another ring of the footprint, a hole outside the outer ring, or a height that is
 *  negative or above 1000 m gives TBLD_EINVAL naming id and the place. height is above the ground (NaN:
 *  unknown), min_height the bottom of a raised part above the ground (0 for a normal building). \since 0.1 */
TBLD_API int tbld_footprints_add(tbld_context *ctx, tbld_footprints *fp, const char *id, const double *xy,
                                 const size_t *ring_sizes, size_t nrings, double height, double min_height);

/** Number of footprints. \since 0.1 */
TBLD_API size_t tbld_footprints_count(tbld_context *ctx, const tbld_footprints *fp);
/** Id of footprint i (borrowed; "" if out of range). \since 0.1 */
TBLD_API const char *tbld_footprints_id(tbld_context *ctx, const tbld_footprints *fp, size_t i);
/** Height above the ground of footprint i (NaN if unknown or out of range). \since 0.1 */
TBLD_API double tbld_footprints_height(tbld_context *ctx, const tbld_footprints *fp, size_t i);
/** Rule that gave footprint i its height (TBLD_HEIGHT_*). \since 0.1 */
TBLD_API int tbld_footprints_height_rule(tbld_context *ctx, const tbld_footprints *fp, size_t i);
/** Number of rings (outer + holes) of footprint i. \since 0.1 */
TBLD_API size_t tbld_footprints_num_rings(tbld_context *ctx, const tbld_footprints *fp, size_t i);
/** Borrowed view of ring r of footprint i after repair: *npoints points (x, y), not closed (the first
 *  point is not repeated), outer ring CCW, holes CW. NULL if out of range. \since 0.1 */
TBLD_API const double *tbld_footprints_ring(tbld_context *ctx, const tbld_footprints *fp, size_t i, size_t r,
                                            size_t *npoints);
/** Sets the radio materials (TBLD_MATERIAL_*) of footprint i's walls (and base) and of its roof; NONE leaves
 *  the labels' defaults. \since 0.1 */
TBLD_API int tbld_footprints_set_materials(tbld_context *ctx, tbld_footprints *fp, size_t i, int wall, int roof);
/** The material of footprint i's walls (roof 0) or roof (roof 1); TBLD_MATERIAL_NONE when none was given or i
 *  is out of range. \since 0.1 */
TBLD_API int tbld_footprints_material(tbld_context *ctx, const tbld_footprints *fp, size_t i, int roof);
/** The set's CRS as WKT ("" when unknown). \since 0.1 */
TBLD_API const char *tbld_footprints_crs(tbld_context *ctx, const tbld_footprints *fp);

/** Options of tbld_footprints_read(). \since 0.1 */
typedef struct tbld_footprints_read_options {
  unsigned int version;        /**< TBLD_FOOTPRINTS_READ_OPTIONS_VERSION */
  const char *height_attr;     /**< height above ground (NULL: "height", then "building_height") */
  const char *levels_attr;     /**< number of levels (NULL: "building:levels", then "levels") */
  double floor_height;         /**< metres per level (3) */
  const char *min_height_attr; /**< bottom of a raised part (NULL: "min_height") */
  double default_height;       /**< used when no attribute gives a height (< 0: none, the footprint is refused) */
  const char *crs;             /**< CRS of the file, overriding what it says (NULL: the file's) */
  const char *target_crs;      /**< reproject to this CRS (NULL: keep) */
  int skip_invalid;            /**< 1: mend or skip a footprint that fails validation (logged): an outer ring that
                                    crosses or touches itself is cut into its simple loops ("id", "id#2", ...), a
                                    hole not in degrees in a lon/lat file is dropped, the rest skipped; 0: fail */
  int keep_geographic;         /**< 1: leave footprints in degrees; 0: without target_crs they go to their UTM zone */
  const char *material_attr;   /**< the walls' radio material (OSM "building:material"; NULL: none read) */
  const char *roof_material_attr; /**< the roof's (OSM "roof:material"; NULL: none read) */
  const char *material_map;    /**< a table file of "VALUE MATERIAL" lines (also "VALUE=MATERIAL", "VALUE,MATERIAL";
                                    # comments) mapping attribute values to ITU names, before the built-in table
                                    (the ITU names themselves, stone/sandstone/granite/slate marble, timber and
                                    timber_framing wood, steel/aluminium/copper/tin/metal_sheet metal, plaster
                                    plasterboard, cement_block/reinforced_concrete concrete, roof_tiles/tiles
                                    brick, mirror glass); NULL: the built-in table alone. A value neither maps is
                                    an error naming it and the allowed names (skip_invalid: a warning, none) */
  TBLD_ABI_TEST_FIELD
} tbld_footprints_read_options;
#define TBLD_FOOTPRINTS_READ_OPTIONS_VERSION 1
#define TBLD_FOOTPRINTS_READ_OPTIONS_INIT \
  {TBLD_FOOTPRINTS_READ_OPTIONS_VERSION, NULL, NULL, 3.0, NULL, -1.0, NULL, NULL, 0, 0, NULL, NULL, NULL}
/** Sets *opts to the defaults of the given version. \since 0.1 */
TBLD_API int tbld_footprints_read_options_init(tbld_footprints_read_options *opts, unsigned int version);

/** Reads footprints with GDAL/OGR. Footprints in degrees are reprojected to the UTM zone of the first
 *  layer's centre unless target_crs or keep_geographic says otherwise; a point that is not in degrees in a
 *  file in degrees is an invalid footprint. Formats: GeoJSON, Shapefile, GPKG, OSM, ... also inside zips: "/vsizip/a.zip"): every
 *  Polygon and MultiPolygon (parts keep the feature's id: "id", "osm_id", "@id" or the feature number).
 *  Heights: the height attribute, else levels x floor height, else the default; values like "12",
 *  "12 m", "40'", "3;4" (the largest) are understood; the rule used is recorded per footprint and
 *  summarised in the log. opts may be NULL. The caller frees *out. \since 0.1 */
TBLD_API int tbld_footprints_read(tbld_context *ctx, const char *path, const tbld_footprints_read_options *opts,
                                  tbld_footprints **out);

/** Sets the height of every footprint of unknown height (or all, if all_of_them) to a percentile (0-100)
 *  of DSM - DEM at the samples inside it (both grids in the footprints' CRS, same geometry). \since 0.1 */
TBLD_API int tbld_footprints_heights_from_surface(tbld_context *ctx, tbld_footprints *fp, const tbld_grid *dsm,
                                                  const tbld_grid *dem, double percentile, int all_of_them);

/** Gives every footprint of unknown height the height h (rule TBLD_HEIGHT_DEFAULT). \since 0.1 */
TBLD_API int tbld_footprints_default_heights(tbld_context *ctx, tbld_footprints *fp, double h);

/** Ground reference of a building. \since 0.1 */
enum {
  TBLD_GROUND_MIN = 0,        /**< lowest terrain under the footprint */
  TBLD_GROUND_MEAN = 1,       /**< mean */
  TBLD_GROUND_MAX = 2,        /**< highest */
  TBLD_GROUND_MEDIAN = 3,     /**< median */
  TBLD_GROUND_PERCENTILE = 4, /**< the given percentile */
  TBLD_GROUND_ABSOLUTE = 5    /**< heights are absolute: roof at height, base at min_height */
};

/** Options of tbld_buildings_extrude(). \since 0.1 */
typedef struct tbld_extrude_options {
  unsigned int version; /**< TBLD_EXTRUDE_OPTIONS_VERSION */
  int ground;           /**< TBLD_GROUND_* (default MEAN) */
  double percentile;    /**< for TBLD_GROUND_PERCENTILE, 0-100 */
  double base_margin;   /**< the base is this far (> 0) below the lowest terrain under the footprint (1 m) */
  int skip_outside;     /**< 1: skip (and log) footprints not wholly over the terrain; 0: TBLD_EINVAL */
  double flat_ground;   /**< the ground height when no terrain is given (a flat terrain) */
  double snap;          /**< neighbours' points closer than this (m) are snapped together (0.01; 0: off) */
  double roof_tol;      /**< cells of a block whose roofs differ by less than this (m) share the highest of them,
                             so no wall a few centimetres high stands between them (0.1; 0: off) \since 0.1 */
  int use_clip;         /**< 1: only the parts inside clip are built (a tile): the blocks are overlaid, roofed and
                             based whole, then cut by the rectangle, closed by walls on its sides; the points on a
                             side are the same bits for the tiles on both sides of it \since 0.1 */
  double clip[4];       /**< xmin, ymin, xmax, ymax of the tile (use_clip) \since 0.1 */
  TBLD_ABI_TEST_FIELD
} tbld_extrude_options;
#define TBLD_EXTRUDE_OPTIONS_VERSION 1
#define TBLD_EXTRUDE_OPTIONS_INIT \
  {TBLD_EXTRUDE_OPTIONS_VERSION, TBLD_GROUND_MEAN, 50.0, 1.0, 0, 0.0, 0.01, 0.1, 0, {0.0, 0.0, 0.0, 0.0}}
/** Sets *opts to the defaults of the given version. \since 0.1 */
TBLD_API int tbld_extrude_options_init(tbld_extrude_options *opts, unsigned int version);

/** Extrudes footprints to closed, outward-oriented solids standing on a terrain given as a grid or as a
 *  mesh (at most one of them non-NULL, in the footprints' CRS; neither: flat ground at flat_ground): walls WALL, roof ROOF (a constrained
 *  Delaunay triangulation of the footprint with its holes), base BASE; object id = footprint index. The
 *  roof is at the ground reference (sampled at the footprint's vertices and the terrain points inside it)
 *  plus the height; the base base_margin below the lowest terrain point under the footprint, so every solid
 *  cuts the terrain. The caller frees *out. \since 0.1 */
TBLD_API int tbld_buildings_extrude(tbld_context *ctx, const tbld_footprints *fp, const tbld_grid *terrain_grid,
                                    const tbld_mesh *terrain_mesh, const tbld_extrude_options *opts,
                                    tbld_mesh **out);

/** Options of tbld_solid_from_mesh(). \since 0.1 */
typedef struct tbld_solid_options {
  unsigned int version; /**< TBLD_SOLID_OPTIONS_VERSION */
  double plane_tol;     /**< a hole is closed if its border lies within this distance of a plane (0.05 m) */
  int extend_bottom;    /**< 1: a downward-facing hole is first extended down to bottom_z: its walls go on in
                             their own planes (a vertical skirt where a wall is flatter than 45 degrees) */
  double bottom_z;      /**< where the skirt ends (below the terrain) */
  const char *name;     /**< the building's name (its file, its id) in the warnings; NULL (default): none */
  TBLD_ABI_TEST_FIELD
} tbld_solid_options;
#define TBLD_SOLID_OPTIONS_VERSION 1
#define TBLD_SOLID_OPTIONS_INIT {TBLD_SOLID_OPTIONS_VERSION, 0.05, 0, 0.0, NULL}
/** Sets *s to TBLD_SOLID_OPTIONS_INIT for version (1 <= version <= TBLD_SOLID_OPTIONS_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_solid_options_init(tbld_solid_options *s, unsigned int version);

/** What tbld_solid_from_mesh() did. \since 0.1 */
typedef struct tbld_solid_report {
  unsigned int version;  /**< TBLD_SOLID_REPORT_VERSION */
  size_t holes;          /**< boundary loops found after welding */
  size_t closed_holes;   /**< of them, closed by a planar cap */
  size_t open_holes;     /**< left open: not planar within plane_tol, not a closed walk, or not simple */
  int flipped;           /**< 1 if every face was reversed to make the normals point outward */
  TBLD_ABI_TEST_FIELD
} tbld_solid_report;
#define TBLD_SOLID_REPORT_VERSION 1
#define TBLD_SOLID_REPORT_INIT {TBLD_SOLID_REPORT_VERSION, 0, 0, 0, 0}
/** Sets *s to TBLD_SOLID_REPORT_INIT for version (1 <= version <= TBLD_SOLID_REPORT_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_solid_report_init(tbld_solid_report *s, unsigned int version);

/** Makes one building's third-party mesh (for example its per-material parts appended together) a
 *  solid: coincident vertices welded, every planar hole closed by a constrained Delaunay cap (optionally a
 *  downward hole extended to bottom_z first), normals made outward. Faces without a label become ROOF,
 *  BASE or WALL by their normal; caps below are BASE. What could not be closed is counted in *report (may
 *  be NULL); check the result with tbld_mesh_check(). The caller frees *out. \since 0.1 */
TBLD_API int tbld_solid_from_mesh(tbld_context *ctx, const tbld_mesh *parts, const tbld_solid_options *opts,
                                  tbld_mesh **out, tbld_solid_report *report);

TBLD_END_DECLS

#endif /* TERRABLD_BUILDINGS_H */
