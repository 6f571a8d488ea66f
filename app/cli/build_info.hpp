#pragma once
// What the benchmarks' figures depend on besides the machine: the instruction set duet was compiled
// for (CMake option DUET_NATIVE_ARCH, docs/qp.md "Speed"). duet::core passes its -march to everything
// built against it, so the app's macros are core's.

namespace duet::app {

// "x86-64 + AVX2 + FMA" and the like: the vector extensions the compiler was allowed to use
constexpr const char* build_isa() {
#if defined(__AVX512F__)
  return "x86-64 + AVX-512 + FMA";
#elif defined(__AVX2__) && defined(__FMA__)
  return "x86-64 + AVX2 + FMA";
#elif defined(__AVX__)
  return "x86-64 + AVX";
#elif defined(__x86_64__)
  return "x86-64 (SSE2)";
#else
  return "not x86-64";
#endif
}

}  // namespace duet::app
