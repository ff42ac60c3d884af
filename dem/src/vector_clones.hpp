#pragma once
// PB_VECTOR_CLONES: compile a hot loop for baseline x86-64, AVX2 and AVX-512, picked at load
// time (GCC target clones; the TU is built without FMA contraction, so all clones round
// alike). Other targets: the compiler's own vector width.
#if defined(__x86_64__) && defined(__GNUC__)
#define PB_VECTOR_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define PB_VECTOR_CLONES
#endif
