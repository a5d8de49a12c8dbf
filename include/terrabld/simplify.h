/* libterrabld: simplification of a shell: best-fit planes (PCA) of face sets; clustering comes next. */
#ifndef TERRABLD_SIMPLIFY_H
#define TERRABLD_SIMPLIFY_H

#include "common.h"
#include "context.h"
#include "mesh.h"

TBLD_BEGIN_DECLS

/** The best-fit plane of a set of faces. \since 0.1 */
typedef struct tbld_plane {
  double point[3];  /**< the area-weighted centroid of the faces, on the plane */
  double normal[3]; /**< unit normal, on the side of the faces' mean normal */
  double rms;       /**< root mean square distance of the faces (area-weighted, exact over each face) to it */
  double max_dist;  /**< the largest distance of a face corner to it */
  double area;      /**< the faces' total area */
  double spread[3]; /**< the covariance's eigenvalues, smallest first (m^2); spread[0] is rms^2, measured */
} tbld_plane;

/** Fits a plane to faces faces[0..n) of mesh (faces NULL: all of them) by principal component analysis: the
 *  area-weighted covariance of the faces (integrated exactly over each triangle, coordinates taken relative
 *  to the centroid first so UTM-size offsets lose nothing), its 3x3 symmetric eigen-decomposition (cyclic
 *  Jacobi), the normal along the smallest eigenvalue. TBLD_EDEGENERATE when the faces have no area or lie
 *  along one line (no plane is defined); TBLD_EINVAL for an index out of range. \since 0.1 */
TBLD_API int tbld_mesh_fit_plane(tbld_context *ctx, const tbld_mesh *mesh, const uint32_t *faces, size_t n,
                                 tbld_plane *out);

TBLD_END_DECLS

#endif /* TERRABLD_SIMPLIFY_H */
