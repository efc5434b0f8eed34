# upanel::kernels: influence of source and doublet panels (exact, far field, vectorised loops,
# velocity-form wake on points) and the multipole treecode.
add_library(upanel_kernels STATIC panels.cpp influence.cpp treecode.cpp)
add_library(upanel::kernels ALIAS upanel_kernels)
target_link_libraries(upanel_kernels PUBLIC upanel::common OpenMP::OpenMP_CXX PRIVATE upanel::warnings)
# Vectorisation of the kernel loops without changing a single result: -fno-math-errno lets sqrt
# be inlined (errno is never read in solver/), -fno-trapping-math lets the branch-free selects be
# if-converted (FP traps are never enabled). No -ffast-math: the kernels rely on IEEE rounding,
# infinities and signed zeros. -ffp-contract=off: no FMA contraction, so the AVX-512 / AVX2 /
# baseline clones of the hot loops (influence.cpp) give bit-identical results on every CPU.
target_compile_options(upanel_kernels PRIVATE
                       $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno -fno-trapping-math -ffp-contract=off>)
