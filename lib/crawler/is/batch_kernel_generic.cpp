// The batch kernel for any x86-64 (or other) CPU: see is/batch_kernel.hpp.
#define CRAWLER_KERNEL_SUFFIX Generic
#include "crawler/is/batch_kernel_body.inc"
