#pragma once
// Private to the library. odeint's controlled RKF78 copies a
// default-constructed stepper whose std::array work space is not yet written
// (and is written before it is read); GCC flags the copy through the
// inlining. These bracket the code that instantiates it.
#if defined(__GNUC__) && !defined(__clang__)
#define STSP_ODEINT_WARNINGS_OFF                                 \
  _Pragma("GCC diagnostic push")                                 \
  _Pragma("GCC diagnostic ignored \"-Wuninitialized\"")          \
  _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"")
#define STSP_ODEINT_WARNINGS_ON _Pragma("GCC diagnostic pop")
#else
#define STSP_ODEINT_WARNINGS_OFF
#define STSP_ODEINT_WARNINGS_ON
#endif
