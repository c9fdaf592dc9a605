# crawler_is: importance-sampling estimators in log space, the population likelihood cache and
# its per-decision counterpart.
crawler_add_library(is estimators.cpp likelihood_cache.cpp per_decision.cpp batch_likelihood.cpp
                        batch_kernel_generic.cpp batch_kernel_avx512.cpp)
# The batch kernel's body is compiled twice: for any CPU and with AVX-512 (picked at run time).
# No FMA (not enabled, and no contraction), so both give the same bits;
# -Wno-psabi: its 64-byte vectors never cross a function boundary that the baseline ABI would
# pass differently.
set_source_files_properties(batch_kernel_generic.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off;-Wno-psabi")
set_source_files_properties(batch_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off;-Wno-psabi;-mavx512f")
target_link_libraries(crawler_is PUBLIC crawler_policy crawler_env_core Eigen3::Eigen)
