/* Internal: a labelled mesh grown vertex by vertex and face by face (readers, solids). */
#ifndef TBLD_CORE_BUILDER_H
#define TBLD_CORE_BUILDER_H

#include "internal.h"

/* The arrays of a tbld_mesh, growing: nv vertices (xyz), nt faces (tri, label, object, material). Zero it to
 * start; set material before appending faces that have one (TBLD_MATERIAL_NONE otherwise). */
typedef struct {
  double *xyz;
  uint32_t *tri;
  uint8_t *label;
  int32_t *object;
  uint8_t *materials;
  size_t nv, nt, capv, capt;
  uint8_t material; /* the material of the faces appended next */
} tbld__lmesh;

/* Room for nv more vertices and nt more faces; 0 on out of memory. */
int tbld__lmesh_reserve(tbld__lmesh *b, size_t nv, size_t nt);
/* Appends a vertex; TBLD_ENOMEM when there is no room. */
int tbld__lmesh_vertex(tbld__lmesh *b, double x, double y, double z);
/* Appends a face (room reserved). */
void tbld__lmesh_face(tbld__lmesh *b, uint32_t u, uint32_t v, uint32_t w, uint8_t label, int32_t object);
/* Appends polygon idx[0..n) as a fan of faces; TBLD_ENOMEM when there is no room. */
int tbld__lmesh_polygon(tbld__lmesh *b, const uint32_t *idx, size_t n, uint8_t label, int32_t object);
/* A new mesh holding b's arrays (copied); NULL on out of memory. */
tbld_mesh *tbld__lmesh_mesh(const tbld__lmesh *b);
void tbld__lmesh_free(tbld__lmesh *b);

#endif /* TBLD_CORE_BUILDER_H */
