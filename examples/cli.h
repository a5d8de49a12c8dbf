/* Shared helpers of the command-line drivers: exit codes, messages, progress bar, JSON strings. */
#ifndef TBLD_CLI_H
#define TBLD_CLI_H

#include <terrabld.h>

/* Exit codes of every driver (DESIGN.md section 9). */
enum { CLI_OK = 0, CLI_FAILED_CHECK = 1, CLI_BAD_INPUT = 2, CLI_INTERNAL = 3 };

typedef struct {
  const char *prog;
  int quiet;
  tbld_context *ctx;
  int bars; /* progress bars are drawn (stderr is a terminal, not quiet) */
} cli;

/* Creates the context, with a progress bar on stderr when it is a terminal and not quiet. */
int cli_init(cli *c, const char *prog, int quiet);
void cli_done(cli *c);
/* A driver's own stage over many library calls (one bar, not one per call): cli_bar_begin stops the library's
 * bars, cli_bar draws this stage's (each whole percent once), cli_bar_end closes it (at 100 % with its time
 * when done, else cleared) and gives the library's bars back. Nothing is drawn when bars are off. */
void cli_bar_begin(cli *c, const char *stage);
void cli_bar(cli *c, double fraction);
void cli_bar_end(cli *c, int done);
/* Prints "prog: <message>" on stderr and returns CLI_BAD_INPUT. */
int cli_fail(const cli *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Prints "prog: " and the context's last error message on stderr; returns the exit code its error code
 * means: CLI_INTERNAL for an internal failure or no memory, CLI_BAD_INPUT otherwise. */
int cli_fail_ctx(const cli *c);
/* For a stage working on what the library itself made (U*, simplification, the check of the result): any
 * error but a cancellation or an unwritable output is an internal failure, said with the stage's name and
 * "please report"; returns its exit code. */
int cli_fail_stage(const cli *c, const char *stage);
/* Informational line on stderr unless quiet. */
void cli_info(const cli *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* The flags every driver reads alike, at argv[*i]: -h/--help prints usage on stdout (CLI_ARG_HELP), -q/--quiet
 * sets *quiet (CLI_ARG_TAKEN); any other flag takes a value: *value gets it and *i moves past it (CLI_ARG_VALUE),
 * else (a word that is no flag, or nothing after the flag) the error is said on stderr (CLI_ARG_BAD). */
enum { CLI_ARG_HELP, CLI_ARG_TAKEN, CLI_ARG_VALUE, CLI_ARG_BAD };
/* argv with every "--opt=value" split into "--opt" "value" (GNU style); *argc updated. Call first in main. */
char **cli_args(int *argc, char **argv);
/* -h, --help (the usage on stdout) or --version ("PROG (libterrabld) X.Y.Z"): 1 if a was one of them. */
int cli_help_or_version(const char *a, const char *prog, const char *usage);
int cli_common_arg(int argc, char **argv, int *i, const char *prog, const char *usage, int *quiet, const char **value);
/* Parses "X,Y,Z" into v; returns 1 on success. */
int cli_parse_xyz(const char *s, double v[3]);
/* A JSON string literal of s (static buffer is not used: the caller frees the result). */
char *cli_json_string(const char *s);

/* The grid input flags shared by the drivers: --grid FILE, --grid-crs CRS (for files without one),
 * --crs CRS (reproject to), --band N, --terrain-rgb. */
typedef struct {
  const char *path;
  tbld_grid_read_options opts;
} cli_grid_args;
#define CLI_GRID_ARGS_INIT {NULL, TBLD_GRID_READ_OPTIONS_INIT}
#define CLI_GRID_HELP                                                                                   \
  "  --grid FILE        elevation raster: .asc, or any raster GDAL reads (GeoTIFF, DTED, HGT, PNG)\n"    \
  "  --terrain-rgb      decode a Mapbox Terrain-RGB PNG: (R*65536 + G*256 + B)/10 - 10000\n"            \
  "  --band N           raster band to read (default 1)\n"                                              \
  "  --grid-crs CRS     CRS of a grid file that has none (EPSG:N, WKT)\n"                                \
  "  --crs CRS          reproject the grid to this CRS; grids in degrees go to their UTM zone anyway\n"
/* Consumes argv[*i] (and its value) if it is a grid flag: 1 consumed, 0 not a grid flag, -1 bad value. */
int cli_grid_option(int argc, char **argv, int *i, cli_grid_args *g, const char *prog);
/* Parses a whole string as a finite or infinite number; returns 1 on success. */
int cli_parse_double(const char *s, double *out);
/* Monotonic seconds, for the time per stage. */
double cli_now(void);
/* Whether the extension of an output path names a mesh format; if not, says so on stderr. */
int cli_output_format_ok(const char *prog, const char *path);

/* The contour input flags shared by the drivers: --contours FILE, --layer NAME, --elev-attr NAME, --bounds
 * X0,Y0,X1,Y1, --boundary X0,Y0,X1,Y1,X2,Y2,..., --snap D, --densify D, --keep-flat. */
typedef struct {
  const char *path;
  tbld_contours_read_options read;
  tbld_contour_terrain_options terrain;
  double *polygon; /* malloc'd for --boundary: free with cli_contour_args_free */
} cli_contour_args;
#define CLI_CONTOUR_ARGS_INIT {NULL, TBLD_CONTOURS_READ_OPTIONS_INIT, TBLD_CONTOUR_TERRAIN_OPTIONS_INIT, NULL}
#define CLI_CONTOUR_HELP                                                                                          \
  "  --contours FILE    contour lines: .dxf, .txt, or any vector file GDAL reads (.shp, .gpkg, .gml, .geojson)\n"  \
  "  --layer NAME       contours: only this DXF or OGR layer\n"                                                  \
  "  --elev-attr NAME   contours: the attribute holding the elevation (default: Z, else elev, elevation, ...)\n"  \
  "  --bounds X0,Y0,X1,Y1  contours: the boundary rectangle (default: the contours' bounding rectangle)\n"        \
  "  --boundary X0,Y0,X1,Y1,X2,Y2,...  contours: a boundary polygon instead (simple, any orientation);\n"         \
  "                     nothing outside it is kept\n"                                                           \
  "  --snap D           contours: join ends and snap them onto the boundary within D (default 1e-9 x extent)\n" \
  "  --densify D        contours: split contour segments longer than D\n"                                      \
  "  --keep-flat        contours: do not remove flat triangles\n"
/* Consumes argv[*i] (and its value) if it is a contour flag: 1 consumed, 0 not one, -1 bad value (said). */
int cli_contour_option(int argc, char **argv, int *i, cli_contour_args *c, const char *prog);
void cli_contour_args_free(cli_contour_args *c);

/* The scene output flags shared by the drivers: --group material|object, --thickness M. */
#define CLI_SCENE_HELP                                                                                    \
  "  --group G          scene: one shape per material (G = material, the default) or per object and\n"  \
  "                     material (object)\n"                                                             \
  "  --thickness M      scene: the thickness of every radio material (default 0.1 m)\n"
/* Consumes argv[*i] (and its value) if it is a scene flag: 1 consumed, 0 not one, -1 bad value (said). */
int cli_scene_option(int argc, char **argv, int *i, tbld_scene_options *o, const char *prog);
/* Whether path names a scene (.xml: Sionna RT / Mitsuba 3; .glb: glTF 2.0 binary) rather than a mesh. */
int cli_is_scene(const char *path);
/* Writes m to path: a scene by its extension (with so), else a mesh (with wo, NULL for the defaults). */
int cli_write(const cli *c, const tbld_mesh *m, const char *path, const tbld_write_options *wo,
              const tbld_scene_options *so);

/* The diffraction edges of m (default options) written to path (.csv or .json); their count into *n. */
int cli_write_edges(const cli *c, const tbld_mesh *m, const char *path, size_t *n);

/* Whether two output paths name one file (the same string, or the same file once both exist); if so, says so
 * on stderr naming the two flags. */
int cli_same_output(const char *prog, const char *a, const char *flag_a, const char *b, const char *flag_b);

/* The ITU material names, comma separated, for messages (static). */
const char *cli_material_names(void);

/* X0,Y0,X1,Y1 into r (cli_stages.c; --window, --tile): 0 unless four numbers so separated. */
int cli_parse_rect(const char *s, double r[4]);
/* The terrain flags shared by tbld-terrain and tbld-scene (cli_stages.c): --max-error M, --max-triangles N,
 * --voids holes|fill, --window X0,Y0,X1,Y1. 1 consumed, 0 not one, -1 bad value (said). */
#define CLI_TERRAIN_HELP                                                                                   \
  "  --max-error M      adaptive: every sample within M vertically (default: full resolution)\n"          \
  "  --max-triangles N  adaptive: at most N triangles\n"                                                  \
  "  --voids holes|fill holes (default): a void is a hole; fill: voids filled smoothly, one border\n"      \
  "  --window X0,Y0,X1,Y1  keep the samples inside this rectangle (grid CRS, after reprojection)\n"
int cli_terrain_option(int argc, char **argv, int *i, tbld_terrain_options *to, const char *prog);
/* --origin X,Y,Z|auto (NULL: nothing) into the mesh writer's options (auto: m's box's minimum corner rounded
 * down to the kilometre) and, for X,Y,Z, the scene writer's (auto keeps a scene's own centre). Says what is
 * wrong; returns a TBLD_* code. */
int cli_origin_ok(const char *prog, const char *origin); /* 0 (said) when origin is neither X,Y,Z nor auto */
int cli_origin(const cli *c, const tbld_mesh *m, const char *origin, tbld_write_options *wo, tbld_scene_options *so);
/* --dsm: heights of the footprints without one from the surface model dsm less the DEM, then the fallback
 * height (> 0) for those still without. Says what is wrong; returns a TBLD_* code. */
int cli_dsm_heights(const cli *c, tbld_footprints *fp, const char *dsm, const tbld_grid *dem, double percentile,
                    double fallback);
/* --objects: the CSV of object, id, height, rule of every footprint, written to a temporary and renamed;
 * 0 on success. */
int cli_write_objects(const char *path, tbld_context *ctx, const tbld_footprints *fp);
/* --flat-ground Z without a DEM: a flat grid at z under the footprints' box and a margin, in their CRS. */
int cli_flat_ground(const cli *c, const tbld_footprints *fp, double z, tbld_grid **out);

/* The solids of tile rect: the footprints whose blocks meet it, extruded on g with eo (its clip set to rect),
 * their object ids the footprints' indices in fp. */
int cli_tile_buildings(const cli *c, const tbld_footprints *fp, const tbld_grid *g, tbld_extrude_options *eo,
                       const double rect[4], tbld_mesh **out);
/* 1 when no cell of g inside r has four samples (a tile all void). */
int cli_window_void(const cli *c, const tbld_grid *g, const double r[4]);
/* This process's peak resident memory in MB (Linux VmHWM; -1 when unknown). */
double cli_peak_mb(void);

/* --ground min|mean|max|median|pNN|absolute into o; returns 1 on success. */
int cli_parse_ground(const char *v, tbld_extrude_options *o);

#endif
