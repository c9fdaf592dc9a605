// The batch kernel compiled with AVX-512 (picked at run time when the CPU has it): see
// is/batch_kernel.hpp.
#define CRAWLER_KERNEL_SUFFIX Avx512
#include "crawler/is/batch_kernel_body.inc"
