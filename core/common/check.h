#pragma once

// Checks for programmer errors: a failed check prints where and why, then aborts. Bad input from
// files or users is reported with nbv::InputError instead (core/common/error.h).

namespace nbv::internal {
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition,
                              const char* message);
}  // namespace nbv::internal

#define NBV_CHECK(condition)                                                            \
  do {                                                                                  \
    if (!(condition)) ::nbv::internal::CheckFailed(__FILE__, __LINE__, #condition, ""); \
  } while (false)

#define NBV_CHECK_MSG(condition, message)                                                    \
  do {                                                                                       \
    if (!(condition)) ::nbv::internal::CheckFailed(__FILE__, __LINE__, #condition, message); \
  } while (false)

#ifdef NDEBUG
#define NBV_DCHECK(condition) \
  do {                        \
  } while (false)
#else
#define NBV_DCHECK(condition) NBV_CHECK(condition)
#endif
