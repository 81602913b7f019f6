// The lane types' avx512 path (tests/simd/lanes_cases.h), compiled with the path's flags in x86-64
// builds with PRISM_SIMD (PRISM_TEST_LANES_AVX512; otherwise the file is empty).
#if defined(PRISM_TEST_LANES_AVX512)
#define PRISM_LANES_TEST_PATH SimdPath::Avx512
#define PRISM_LANES_TEST_SUITE LanesAvx512
#include "simd/lanes_cases.h"
#endif
