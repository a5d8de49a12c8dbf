/* Internal: the shapes of a ray tracer's scene (scene_shapes.c), shared by the Mitsuba and glTF writers. */
#ifndef TBLD_IO_SCENE_INTERNAL_H
#define TBLD_IO_SCENE_INTERNAL_H

#include "io_internal.h"

/* One shape: faces of one material (and object), as a mesh of their own (only the vertices they use). */
typedef struct {
  tbld_mesh *mesh;
  uint8_t material; /* TBLD_MATERIAL_*, never NONE (the label's default taken) */
  int by_object;
  int32_t object;   /* by_object: the faces' object (-1: terrain) */
  char id[48];      /* "mesh-concrete", "mesh-12-metal", "mesh-terrain-wet_ground" */
} tbld__shape;

typedef struct {
  tbld__shape *s;
  size_t n;
  double origin[3]; /* subtracted from every coordinate written */
} tbld__shapes;

/* The local origin of o for m: o's own, or the bounding box's centre in x, y rounded to the metre, z 0. */
void tbld__scene_origin(const tbld_mesh *m, const tbld_scene_options *o, double origin[3]);
/* m's faces in shapes, ordered by object then material (every face in exactly one). */
int tbld__scene_shapes(tbld_context *ctx, const tbld_mesh *m, const tbld_scene_options *o, tbld__shapes *out);
void tbld__scene_shapes_free(tbld__shapes *s);
/* The caller's options at its version into *o; TBLD_EINVAL (said, naming path) for a version, group, thickness
 * or origin out of range, or a mesh without faces. */
int tbld__scene_take(tbld_context *ctx, const tbld_scene_options *opts, const tbld_mesh *m, const char *path,
                     tbld_scene_options *o);
/* A warning when float32 keeps less than a millimetre somewhere (beyond 8 km from the origin). */
void tbld__scene_precision_warning(tbld_context *ctx, const tbld_mesh *m, const double origin[3], const char *path);

#endif /* TBLD_IO_SCENE_INTERNAL_H */
