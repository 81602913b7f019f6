// The lane types' scalar path (tests/simd/lanes_cases.h).
#define PRISM_LANES_FORCE_SCALAR 1
#define PRISM_LANES_TEST_PATH SimdPath::Scalar
#define PRISM_LANES_TEST_SUITE LanesScalar
#include "simd/lanes_cases.h"
