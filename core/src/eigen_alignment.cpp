// The Eigen alignment the installed duet::core exports to its users (core/CMakeLists.txt) is the one
// duet's objects are compiled with.
#include <Eigen/Core>

static_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == DUET_EXPORTED_STATIC_ALIGN,
              "the exported EIGEN_MAX_STATIC_ALIGN_BYTES differs from duet's");
static_assert(EIGEN_MAX_ALIGN_BYTES == DUET_EXPORTED_ALIGN, "the exported EIGEN_MAX_ALIGN_BYTES differs from duet's");
