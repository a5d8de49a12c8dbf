/* tbld_mesh_simplify: clustering, then retriangulation, with the timings in the report. */
#include <string.h>

#include "polyset.h"

static int simplify_body(tbld_context *ctx, const tbld_mesh *mesh, const tbld_simplify_options *opts, tbld_mesh **out,
                         tbld_simplify_report *report) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, mesh, "mesh is NULL");
  tbld_simplify_options o;
  tbld_triangulate_options q;
  if (tbld__take_simplify_options(ctx, opts, &o) != TBLD_OK || tbld__triangulate_options_take(ctx, o.quality, &q) != TBLD_OK ||
      tbld__check_simplify_report(ctx, report) != TBLD_OK)
    return TBLD_EINVAL;
  if (mesh->nt == 0) return tbld__error(ctx, TBLD_EINVAL, "simplification: the mesh is empty");
  double t0 = tbld__now();
  tbld_polyset *ps = NULL;
  tbld__progress_part(ctx, 0, 0.3); /* clustering, then the triangulation: the rest */
  int rc = tbld_mesh_cluster(ctx, mesh, o.cluster, &ps);
  double t1 = tbld__now();
  tbld_simplify_report r = TBLD_SIMPLIFY_REPORT_INIT;
  tbld__progress_part(ctx, 0.3, 1);
  if (rc == TBLD_OK) rc = tbld_polyset_triangulate(ctx, ps, mesh, &q, out, &r);
  tbld_polyset_free(ps);
  if (rc != TBLD_OK) return rc;
  r.seconds_cluster = t1 - t0;
  tbld__give_simplify_report(report, &r);
  return tbld__ok(ctx);
}

int tbld_mesh_simplify(tbld_context *ctx, const tbld_mesh *mesh, const tbld_simplify_options *opts, tbld_mesh **out,
                       tbld_simplify_report *report) {
  return TBLD__STAGE(ctx, "simplification", simplify_body(ctx, mesh, opts, out, report));
}
