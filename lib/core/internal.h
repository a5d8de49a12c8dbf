/* Internal definitions shared by the library's C modules: the structs behind the handles and helpers. */
#ifndef TBLD_CORE_INTERNAL_H
#define TBLD_CORE_INTERNAL_H

#include "terrabld.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TBLD_ERRMSG_MAX 2048

struct tbld_context {
  int code;
  char msg[TBLD_ERRMSG_MAX];
  tbld_log_fn log_fn;
  void *log_user;
  int log_level;
  tbld_progress_fn progress_fn;
  void *progress_user;
  int threads;
  /* The outermost stage running (tbld__stage_begin): only it reports progress, so a stage called inside
   * another (a check inside U*) draws no bar; jobs: the next tbld__parallel's jobs fill [lo, hi] of it; part:
   * the stage inside it (pending: the next one to begin) reports into [part_lo, part_hi] of it. */
  struct {
    int depth, jobs, part_pending, part, ending;
    const char *name;
    double lo, hi, part_lo, part_hi;
  } stage;
  struct {
    long batch_faces; /* TBLD_TEST_USTAR_BATCH_FACES */
    int no_avx2;      /* TBLD_TEST_GREEDY_NO_AVX2 */
    long union_join_faces; /* TBLD_TEST_UNION_JOIN_FACES */
    long union_big_group;  /* TBLD_TEST_UNION_BIG_GROUP */
    long union_strict;     /* TBLD_TEST_UNION_STRICT */
    long union_trust_joins; /* TBLD_TEST_UNION_TRUST_JOINS */
    long pipe_limit;        /* TBLD_TEST_PIPE_LIMIT */
  } test;             /* test knobs (test_knobs.h): 0 unless a test sets them; worker contexts copy them */
};

struct tbld_mesh {
  size_t nv, nt;
  double *xyz;      /* 3*nv */
  uint32_t *tri;    /* 3*nt */
  uint8_t *label;   /* nt */
  int32_t *object;  /* nt */
  uint8_t *material; /* nt, TBLD_MATERIAL_* */
  /* The verdict of its last full check (core/check.c), so that the next stage reads it instead of checking
   * again: set once (atomically), freed with the mesh. A mesh is not changed once it is handed on; code that
   * changes one in place after that first calls tbld__mesh_changed. */
  struct tbld__verdict *verdict;
};

struct tbld_lists {
  size_t count;
  size_t *off;      /* count+1 offsets into items */
  uint32_t *items;
};

#if defined(__GNUC__)
#  define TBLD_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#  define TBLD_PRINTF(a, b)
#endif

/* Growable arrays (lib/core/builder.c). */
/* Room for need elements of elem bytes in *p (capacity *cap, doubled as it grows); 0 on out of memory, *p
 * then unchanged. */
int tbld__grow_slow(void **p, size_t *cap, size_t need, size_t elem);
static inline int tbld__grow(void **p, size_t *cap, size_t need, size_t elem) {
  return need <= *cap || tbld__grow_slow(p, cap, need, elem);
}
/* The same for n parallel arrays *p[i] of elem[i] bytes per element sharing capacity *cap; 0 on out of memory,
 * *cap then unchanged (the arrays that grew keep their new room). */
int tbld__grow_arrays_slow(size_t *cap, size_t need, void **const p[], const size_t elem[], size_t n);
static inline int tbld__grow_arrays(size_t *cap, size_t need, void **const p[], const size_t elem[], size_t n) {
  return need <= *cap || tbld__grow_arrays_slow(cap, need, p, elem, n);
}

/* Records an error on ctx (code and formatted message, also logged) and returns code. */
int tbld__error(tbld_context *ctx, int code, const char *fmt, ...) TBLD_PRINTF(3, 4);
/* Clears the last error and returns TBLD_OK. */
int tbld__ok(tbld_context *ctx);
/* Sends a formatted line to the log callback if level is enabled. */
void tbld__log(tbld_context *ctx, int level, const char *fmt, ...) TBLD_PRINTF(3, 4);
/* Seconds on a monotonic clock, for the time per stage that is logged. */
double tbld__now(void);
/* Runs job(wctx, i, user) for i in [0, njobs) on up to ctx's thread count of threads (this one too), each
 * thread with a context of its own (no callbacks). Stops handing out jobs after a failure and returns the
 * lowest failed job's code with its message recorded on ctx. */
int tbld__parallel(tbld_context *ctx, size_t njobs, int (*job)(tbld_context *wctx, size_t i, void *user), void *user);
/* Reports progress; returns TBLD_ECANCELED (recorded) when the callback asks to stop. */
/* Progress of the stage running: the fraction (0..1) of it done; only the outermost stage reports (a stage
 * inside another, or a worker's context, says nothing). 1 goes to the callback only at the stage's end (before,
 * at most 0.999). TBLD_ECANCELED when the callback cancels. */
int tbld__progress(tbld_context *ctx, double fraction);
/* A public entry point's work as one stage named name (0 reported when it is the outermost one), and its end
 * (1 reported when rc is TBLD_OK): returns rc, or TBLD_ECANCELED. Every begin has its end. */
int tbld__stage_begin(tbld_context *ctx, const char *name);
int tbld__stage_end(tbld_context *ctx, int rc);
/* The part [lo, hi] of its stage that the next tbld__parallel call fills as its jobs are done (other calls of
 * tbld__parallel report nothing). */
void tbld__progress_jobs(tbld_context *ctx, double lo, double hi);
/* For tbld__parallel: whether its jobs report, and into which part (taken: the next call reports nothing). */
int tbld__progress_take_jobs(tbld_context *ctx, double *lo, double *hi);
/* Progress of a loop over items: lo + (hi - lo) * done / total of the stage, reported at every 65,536th item
 * (done a multiple of 65,536; the others cost a test). TBLD_ECANCELED when the callback cancels. */
int tbld__progress_items(tbld_context *ctx, double lo, double hi, size_t done, size_t total);
/* Beyond these a coordinate (metres or degrees) or a height is no place on Earth: refused as absurd. */
#define TBLD__MAX_COORD 1e9
#define TBLD__MAX_ELEVATION 1e7

/* The stage named name around the call expression (not evaluated when the start is canceled): returns its code. */
#define TBLD__STAGE(ctx, name, call) \
  tbld__stage_end((ctx), tbld__stage_begin((ctx), (name)) == TBLD_OK ? (call) : TBLD_ECANCELED)
/* The next stage to begin inside the outermost one (a public entry point called by another) reports its 0..1
 * into [lo, hi] of the outermost stage, under that stage's name. */
void tbld__progress_part(tbld_context *ctx, double lo, double hi);
/* Whether ctx reports progress (the outermost stage, or a part of it, runs on it and a callback is set). */
int tbld__progress_on(const tbld_context *ctx);

/* Allocates a mesh with room for nv vertices and nt faces (labels UNKNOWN, objects -1, materials NONE); NULL on
 * OOM. */
tbld_mesh *tbld__mesh_alloc(size_t nv, size_t nt);
/* Drops m's check verdict: its geometry is about to change. */
void tbld__mesh_changed(tbld_mesh *m);
/* Gives to (a copy of from, with no verdict yet) from's check verdict (lib/core/check.c). */
void tbld__mesh_keep_verdict(const tbld_mesh *from, tbld_mesh *to);
/* Closed mesh m made to face outward (every face reversed when its signed volume is negative), and its faces
 * of label UNKNOWN labelled by their normal: ROOF within 60 degrees of up, BASE of down, WALL otherwise.
 * Returns 1 when the faces were reversed. */
int tbld__mesh_outward_labelled(tbld_mesh *m);
/* Copies the attributes (label, object, material) of src's faces s .. s+n-1 to dst's faces d .. d+n-1. */
void tbld__faces_copy(tbld_mesh *dst, size_t d, const tbld_mesh *src, size_t s, size_t n);
/* Copies the attributes of src's face s to dst's face d. */
static inline void tbld__face_copy(tbld_mesh *dst, size_t d, const tbld_mesh *src, size_t s) {
  dst->label[d] = src->label[s], dst->object[d] = src->object[s], dst->material[d] = src->material[s];
}
/* The ITU material names, comma separated, into buf (for messages); returns buf. */
const char *tbld__material_names(char *buf, size_t n);
/* The display colour of a material (linear RGB, 0..1); grey for NONE. */
void tbld__material_rgb(int material, float rgb[3]);
/* The material face f is written with: its own, or its label's default when it has none. */
static inline int tbld__face_material(const tbld_mesh *m, size_t f) {
  return m->material[f] ? m->material[f] : tbld_material_of_label(m->label[f]);
}
/* The faces faces[0..n) of m (labels and objects too) as a mesh of their own, its vertices in m's order;
 * *vmap (malloc'd, may be NULL if not wanted): each vertex's index in m. NULL on OOM. */
tbld_mesh *tbld__mesh_subset(const tbld_mesh *m, const size_t *faces, size_t n, uint32_t **vmap);
/* Allocates a list set with count lists and total items; offsets zeroed; NULL on OOM. */
tbld_lists *tbld__lists_alloc(size_t count, size_t total);

/* malloc of n*size with overflow check; NULL for n == 0 is not an error for callers that check n. */
void *tbld__calloc(size_t n, size_t size);
void *tbld__malloc(size_t n, size_t size);
/* strdup with malloc; NULL on OOM. */
char *tbld__strdup(const char *s);

/* CRS from user input (EPSG:N, WKT, PROJ) to a malloc'd WKT; records errors on ctx (lib/core/crs.c). */
int tbld__crs_to_wkt(tbld_context *ctx, const char *input, char **wkt);
/* *slot (a handle's malloc'd WKT, or NULL) becomes crs as WKT (NULL or "": none); unchanged on an error. */
int tbld__crs_replace(tbld_context *ctx, char **slot, const char *crs);
/* True if the WKT describes a geographic (degree) CRS. */
int tbld__crs_is_geographic(const char *wkt);
/* EPSG code of the WGS 84 UTM zone holding (lon, lat), zones clamped to 1..60. */
int tbld__utm_epsg(double lon, double lat);

/* qsort comparator of doubles, ascending. */
static inline int tbld__cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The root of a in the union-find forest up (path halving). */
static inline size_t tbld__uf_find(size_t *up, size_t a) {
  while (up[a] != a) a = up[a] = up[up[a]];
  return a;
}

/* Argument guard used by public entry points. */
#define TBLD_CHECK_ARG(ctx, cond, what)                                                 \
  do {                                                                                   \
    if (!(cond)) return tbld__arg_error((ctx), __func__, (what));                         \
  } while (0)
/* TBLD_EINVAL with "func: what", or "what" alone when func is internal (a user never sees those names). */
int tbld__arg_error(tbld_context *ctx, const char *func, const char *what);

#ifdef __cplusplus
}
#endif

#endif /* TBLD_CORE_INTERNAL_H */
