/* SHA-256 as FIPS 180-4 specifies it: 64-byte blocks, the message padded
 * with 0x80, zeros and its length in bits (big-endian). */
#include "cli_sha256.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef struct sha_ctx {
  uint32_t h[8];
  uint8_t block[64];
  size_t used;
  uint64_t bits;
} sha_ctx;

static const uint32_t sha_k[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1,
    0x923f82a4, 0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3,
    0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786,
    0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147,
    0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13,
    0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
    0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a,
    0x5b9cca4f, 0x682e6ff3, 0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208,
    0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

static uint32_t sha_rotr(uint32_t x, int n) { return x >> n | x << (32 - n); }

static void sha_block(sha_ctx *c) {
  uint32_t w[64], v[8];
  for (int i = 0; i < 16; i++)
    w[i] = (uint32_t)c->block[4 * i] << 24 |
           (uint32_t)c->block[4 * i + 1] << 16 |
           (uint32_t)c->block[4 * i + 2] << 8 | c->block[4 * i + 3];
  for (int i = 16; i < 64; i++) {
    uint32_t s0 =
        sha_rotr(w[i - 15], 7) ^ sha_rotr(w[i - 15], 18) ^ w[i - 15] >> 3;
    uint32_t s1 =
        sha_rotr(w[i - 2], 17) ^ sha_rotr(w[i - 2], 19) ^ w[i - 2] >> 10;
    w[i] = w[i - 16] + s0 + w[i - 7] + s1;
  }
  memcpy(v, c->h, sizeof v);
  for (int i = 0; i < 64; i++) {
    uint32_t s1 = sha_rotr(v[4], 6) ^ sha_rotr(v[4], 11) ^ sha_rotr(v[4], 25);
    uint32_t ch = (v[4] & v[5]) ^ (~v[4] & v[6]);
    uint32_t t1 = v[7] + s1 + ch + sha_k[i] + w[i];
    uint32_t s0 = sha_rotr(v[0], 2) ^ sha_rotr(v[0], 13) ^ sha_rotr(v[0], 22);
    uint32_t mj = (v[0] & v[1]) ^ (v[0] & v[2]) ^ (v[1] & v[2]);
    memmove(v + 1, v, 7 * sizeof *v);
    v[4] += t1;
    v[0] = t1 + s0 + mj;
  }
  for (int i = 0; i < 8; i++)
    c->h[i] += v[i];
}

static void sha_add(sha_ctx *c, const uint8_t *p, size_t n) {
  c->bits += 8u * (uint64_t)n;
  while (n--) {
    c->block[c->used++] = *p++;
    if (c->used == 64) {
      sha_block(c);
      c->used = 0;
    }
  }
}

int cli_sha256_file(const char *path, char hex[65]) {
  sha_ctx c = {{0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f,
                0x9b05688c, 0x1f83d9ab, 0x5be0cd19},
               {0},
               0,
               0};
  hex[0] = '\0';
  FILE *f = fopen(path, "rb");
  if (!f)
    return -1;
  uint8_t buf[4096];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, f)) > 0)
    sha_add(&c, buf, got);
  int bad = ferror(f);
  fclose(f);
  if (bad)
    return -1;
  uint64_t bits = c.bits;
  uint8_t pad = 0x80, zero = 0, len[8];
  sha_add(&c, &pad, 1);
  while (c.used != 56)
    sha_add(&c, &zero, 1);
  for (int i = 0; i < 8; i++)
    len[i] = (uint8_t)(bits >> (56 - 8 * i));
  sha_add(&c, len, 8);
  for (int i = 0; i < 8; i++)
    snprintf(hex + 8 * i, 9, "%08x", (unsigned)c.h[i]);
  return 0;
}
