"""Log, progress and thread-count hooks: set once for the process, applied to every thread's context.

By default the library's warnings (and errors it logs) go to the standard ``logging`` module, logger
``terrabld``, so a skipped footprint or a repaired building is never dropped without a word."""
import logging
import threading

from ._lib import LOG_FN, PROGRESS_FN

_LEVELS = {"error": 0, "warning": 1, "info": 2, "debug": 3}
_PY_LEVEL = {0: logging.ERROR, 1: logging.WARNING, 2: logging.INFO, 3: logging.DEBUG}
logger = logging.getLogger("terrabld")


def _to_logging(level, message):
    if level > 0:  # errors come as the call's exception
        logger.log(_PY_LEVEL.get(level, logging.INFO), "%s", message)


class _State:
    """The process-wide settings; gen grows at each change, so each thread's context picks them up."""

    def __init__(self):
        self.lock = threading.Lock()
        self.gen = 1
        self.log, self.level = _to_logging, 1
        self.progress = None
        self.threads = 0
        self.failure = threading.local()  # an exception raised by the progress callback, re-raised by the call


STATE = _State()


def _log_trampoline(user, level, msg):
    fn = STATE.log
    if fn is not None:
        try:
            fn(int(level), msg.decode(errors="replace"))
        except Exception:  # a log callback never breaks the call it reports on
            logger.exception("terrabld: the log callback failed")


def _progress_trampoline(user, fraction, stage):
    fn = STATE.progress
    if fn is None:
        return 0
    try:
        return 1 if fn(float(fraction), stage.decode(errors="replace")) else 0
    except BaseException as e:  # cancel, and let the call raise it
        STATE.failure.exc = e
        return 1


LOG_C = LOG_FN(_log_trampoline)
PROGRESS_C = PROGRESS_FN(_progress_trampoline)


def apply(lib, ctx):
    """Installs the current settings on one context (called by the binding when a thread's context is behind)."""
    s = STATE
    lib.tbld_context_set_log(ctx, LOG_C if s.log is not None else LOG_FN(), None, s.level)
    lib.tbld_context_set_progress(ctx, PROGRESS_C if s.progress is not None else PROGRESS_FN(), None)
    lib.tbld_context_set_threads(ctx, s.threads)


def _changed():
    with STATE.lock:
        STATE.gen += 1


def set_log(callback=_to_logging, level="warning"):
    """Where the library's log lines go: callback(level, message) with level 0 error, 1 warning, 2 info, 3 debug,
    for every line up to level ("error", "warning", "info", "debug"). The default sends the warnings to the
    logging module's "terrabld" logger (errors come as the exceptions of the calls); None silences them."""
    from . import InvalidArgument
    if level not in _LEVELS:
        raise InvalidArgument(-1, "level: %r is none of %s" % (level, ", ".join(_LEVELS)))
    if callback is not None and not callable(callback):
        raise InvalidArgument(-1, "callback: %r is not callable" % (callback,))
    STATE.log, STATE.level = callback, _LEVELS[level]
    _changed()


def set_progress(callback):
    """Progress of every long call: callback(fraction, stage) with fraction in [0, 1] and the stage's name
    ("terrain", "U*", "simplification", ...); a true return value, or an exception, cancels the call (it then
    raises Canceled, or that exception). None: no progress (the default)."""
    from . import InvalidArgument
    if callback is not None and not callable(callback):
        raise InvalidArgument(-1, "callback: %r is not callable" % (callback,))
    STATE.progress = callback
    _changed()


def set_threads(n):
    """How many threads the parallel stages may use (0: all cores, the default; 1: the calling thread only)."""
    from . import InvalidArgument
    if isinstance(n, bool) or not isinstance(n, int) or n < 0:
        raise InvalidArgument(-1, "threads: %r is not a whole number >= 0" % (n,))
    STATE.threads = n
    _changed()


def threads():
    """The thread count set by set_threads (0: all cores)."""
    return STATE.threads
