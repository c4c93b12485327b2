/*
 * Private: KIWI__CLONES marks a hot function for an AVX2 clone chosen at
 * load time (GNU ifunc) where the CPU has it, on x86-64 Linux with GCC.
 * ISO C mode keeps multiplies and adds unfused, so every clone gives the
 * same bits. -DKIWI_CLONES=OFF (which defines KIWI_NO_CLONES) leaves them
 * out: ThreadSanitizer cannot load a library whose ifunc resolvers run
 * before it has started. GCC exports the resolver of a non-static cloned
 * function whatever -fvisibility says, so new ones are static behind a
 * plain wrapper (kiwi_stepper_step's resolver predates that).
 */
#ifndef KIWI_SRC_CLONES_H
#define KIWI_SRC_CLONES_H

#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) &&          \
    !defined(__clang__) && !defined(KIWI_NO_CLONES)
#define KIWI__CLONES __attribute__((target_clones("avx2", "default")))
#define KIWI__CLONES_WIDE                                                      \
  __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define KIWI__CLONES
#define KIWI__CLONES_WIDE
#endif

#endif /* KIWI_SRC_CLONES_H */
