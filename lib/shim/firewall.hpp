// The shim's exception firewall: every extern "C" entry point runs its body through tbld_shim_guard.
#ifndef TBLD_SHIM_FIREWALL_HPP
#define TBLD_SHIM_FIREWALL_HPP

#include <CGAL/assertions.h>
#include <CGAL/assertions_behaviour.h>

#include <exception>
#include <mutex>
#include <new>

#include "../core/internal.h"

namespace tbld_shim {

// Thrown inside the shim to stop with a specific code and message.
struct error {
  int code;
  const char *msg;
};

// CGAL's error behaviour is process-wide: set it once, before the first CGAL call.
inline void init() {
  static std::once_flag once;
  std::call_once(once, [] {
    CGAL::set_error_behaviour(CGAL::THROW_EXCEPTION);
    CGAL::set_warning_behaviour(CGAL::CONTINUE);
  });
}

template <class F>
int guard(tbld_context *ctx, const char *where, F &&body) noexcept {
  try {
    init();
    return body();
  } catch (const error &e) {
    return tbld__error(ctx, e.code, "%s: %s", where, e.msg);
  } catch (const std::bad_alloc &) {
    return tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", where);
  } catch (const CGAL::Failure_exception &e) {
    return tbld__error(ctx, TBLD_EINTERNAL, "%s: CGAL failure: %s", where, e.what());
  } catch (const std::exception &e) {
    return tbld__error(ctx, TBLD_EINTERNAL, "%s: %s", where, e.what());
  } catch (...) {
    return tbld__error(ctx, TBLD_EINTERNAL, "%s: unknown C++ exception", where);
  }
}

}  // namespace tbld_shim

#endif
