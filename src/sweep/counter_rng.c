/*
 * Philox4x32-10 (Random123's constants and round) and the deviates the
 * sweep draws from it (src/sweep/counter_rng.h).
 */
#include <math.h>

#include "sweep/counter_rng.h"

#define KIWI__PHILOX_M0 0xD2511F53u
#define KIWI__PHILOX_M1 0xCD9E8D57u
#define KIWI__PHILOX_W0 0x9E3779B9u /* the golden ratio */
#define KIWI__PHILOX_W1 0xBB67AE85u /* sqrt(3) - 1 */
#define KIWI__PI 3.14159265358979323846

void kiwi__philox4x32(const uint32_t ctr[4], const uint32_t key[2],
                      uint32_t out[4]) {
  uint32_t c[4] = {ctr[0], ctr[1], ctr[2], ctr[3]}, k[2] = {key[0], key[1]};
  for (int round = 0; round < 10; ++round) {
    uint64_t p0 = (uint64_t)KIWI__PHILOX_M0 * c[0];
    uint64_t p1 = (uint64_t)KIWI__PHILOX_M1 * c[2];
    uint32_t next[4] = {(uint32_t)(p1 >> 32) ^ c[1] ^ k[0], (uint32_t)p1,
                        (uint32_t)(p0 >> 32) ^ c[3] ^ k[1], (uint32_t)p0};
    c[0] = next[0];
    c[1] = next[1];
    c[2] = next[2];
    c[3] = next[3];
    k[0] += KIWI__PHILOX_W0;
    k[1] += KIWI__PHILOX_W1;
  }
  for (int i = 0; i < 4; ++i) {
    out[i] = c[i];
  }
}

void kiwi__uniform2(uint64_t seed, uint64_t sample, uint32_t draw,
                    double u[2]) {
  const uint32_t ctr[4] = {(uint32_t)sample, (uint32_t)(sample >> 32), draw,
                           0u};
  const uint32_t key[2] = {(uint32_t)seed, (uint32_t)(seed >> 32)};
  uint32_t r[4];
  kiwi__philox4x32(ctr, key, r);
  for (int i = 0; i < 2; ++i) { /* 27 + 26 bits: all of a double's 53 */
    u[i] =
        ((double)(r[2 * i] >> 5) * 67108864.0 + (double)(r[2 * i + 1] >> 6)) /
        9007199254740992.0;
  }
}

double kiwi__normal(uint64_t seed, uint64_t sample, uint32_t draw) {
  double u[2];
  kiwi__uniform2(seed, sample, draw, u);
  return sqrt(-2.0 * log(1.0 - u[0])) * cos(2.0 * KIWI__PI * u[1]);
}
