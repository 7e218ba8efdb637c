#pragma once
/// GSL reports errors through one process-wide handler, which aborts by default. The verification code checks
/// every GSL status itself, so it turns the handler off once for the whole process (`sph verify --jobs` runs
/// cases in several threads, and a handler swapped and restored by one case while another integrates would race).
#include <gsl/gsl_errno.h>

#include <mutex>

namespace sph::verify {

/// Makes GSL return its errors as status codes from now on (idempotent, thread-safe).
inline void gsl_errors_as_status() {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

}  // namespace sph::verify
