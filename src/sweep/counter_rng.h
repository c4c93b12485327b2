/*
 * Private: the sweep's random numbers, from a counter-based generator
 * (Philox4x32-10, Salmon et al., SC'11): every draw is a pure function of
 * (seed, sample, draw), so a sample's numbers do not depend on which
 * thread or rank computes it, or in what order.
 */
#ifndef KIWI_SRC_COUNTER_RNG_H
#define KIWI_SRC_COUNTER_RNG_H

#include <stdint.h>

/* Philox4x32-10 of the 128-bit counter ctr under the 64-bit key. */
void kiwi__philox4x32(const uint32_t ctr[4], const uint32_t key[2],
                      uint32_t out[4]);

/* Two uniform deviates in [0, 1) (53 bits each) for draw `draw` of
 * sample `sample` under `seed`. */
void kiwi__uniform2(uint64_t seed, uint64_t sample, uint32_t draw, double u[2]);

/* A standard normal deviate for the same (Box-Muller on the pair). */
double kiwi__normal(uint64_t seed, uint64_t sample, uint32_t draw);

#endif /* KIWI_SRC_COUNTER_RNG_H */
