/* libterrabld: the context passed first to every call: errors, logging, progress, cancellation, threads. */
#ifndef TERRABLD_CONTEXT_H
#define TERRABLD_CONTEXT_H

#include "common.h"

TBLD_BEGIN_DECLS

/** Per-thread state: last error, callbacks, thread count. Use one context per thread. \since 0.1 */
typedef struct tbld_context tbld_context;

/** Log levels, most severe first. \since 0.1 */
enum { TBLD_LOG_ERROR = 0, TBLD_LOG_WARNING = 1, TBLD_LOG_INFO = 2, TBLD_LOG_DEBUG = 3 };

/** Receives one log line (no trailing newline); msg is valid only during the call. \since 0.1 */
typedef void (*tbld_log_fn)(void *user, int level, const char *msg);
/** Receives progress in [0, 1] and a stage name; return non-zero to cancel (the call then fails with
 *  TBLD_ECANCELED). Each long call is one stage, reported from 0 to 1 on the calling thread, its fraction never
 *  going back; a stage run inside another (the check inside tbld_ustar, the joins of tbld_solids_union) reports
 *  nothing of its own. The stages: "grid", "contours", "footprints" (the readers), "terrain", "terrain from
 *  contours", "buildings", "U*", "union", "simplification", "check". \since 0.1 */
typedef int (*tbld_progress_fn)(void *user, double fraction, const char *stage);

/** Creates a context; free it with tbld_context_free(). Returns TBLD_OK or TBLD_ENOMEM. \since 0.1 */
TBLD_API int tbld_context_new(tbld_context **out);
/** Frees a context; NULL is ignored. \since 0.1 */
TBLD_API void tbld_context_free(tbld_context *ctx);

/** The code of the last failed call on this context (TBLD_OK after success or clear). \since 0.1 */
TBLD_API int tbld_context_errcode(const tbld_context *ctx);
/** What the last failed call said, naming the file/feature and the problem; "" if none. Owned by the
 *  context, valid until the next call on it. \since 0.1 */
TBLD_API const char *tbld_context_errmsg(const tbld_context *ctx);
/** Forgets the last error. \since 0.1 */
TBLD_API void tbld_context_clear_error(tbld_context *ctx);

/** Sets the log callback and the most verbose level passed to it (fn NULL: no logging, the default).
 *  \since 0.1 */
TBLD_API void tbld_context_set_log(tbld_context *ctx, tbld_log_fn fn, void *user, int max_level);
/** Sets the progress callback (NULL: none, the default). \since 0.1 */
TBLD_API void tbld_context_set_progress(tbld_context *ctx, tbld_progress_fn fn, void *user);
/** Sets how many threads parallel stages may use (0: all cores, the default). TBLD_EINVAL if negative.
 *  \since 0.1 */
TBLD_API int tbld_context_set_threads(tbld_context *ctx, int threads);
/** The thread count set (0 means all cores). \since 0.1 */
TBLD_API int tbld_context_threads(const tbld_context *ctx);

/** Frees memory the library allocated for the caller (JSON strings, ...); NULL is ignored. \since 0.1 */
TBLD_API void tbld_free(void *ptr);

TBLD_END_DECLS

#endif /* TERRABLD_CONTEXT_H */
