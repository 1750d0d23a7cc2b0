// What libblockflow.so exports: the declarations of blockflow's public headers, each of
// which opens with BLOCKFLOW_API_BEGIN and closes with BLOCKFLOW_API_END. The engine's own
// headers (core/src) are compiled with hidden visibility, so a program that links the
// library depends on the documented API alone. core/exported_symbols.txt lists what is
// exported; tests/exported_symbols_test.sh fails when that changes unintentionally.
#pragma once

#if defined(__GNUC__)
#define BLOCKFLOW_API_BEGIN _Pragma("GCC visibility push(default)")
#define BLOCKFLOW_API_END _Pragma("GCC visibility pop")
#else
#define BLOCKFLOW_API_BEGIN
#define BLOCKFLOW_API_END
#endif
