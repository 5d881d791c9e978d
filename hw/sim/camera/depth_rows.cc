#include "hw/sim/camera/depth_rows.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "hw/sim/camera/cpu_features.h"

namespace autochair::hw::sim {
namespace {

#if defined(__x86_64__)
// EdgeJumps' SSE2 loop eight pixels at a time; returns where it stopped.
[[gnu::target("avx2")]] int EdgeJumpsAvx2(const float* __restrict row, const float* __restrict up,
                                          const float* __restrict down, float* __restrict jump,
                                          int width) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  int u = 0;
  for (; u + 8 <= width; u += 8) {
    const __m256 c = _mm256_loadu_ps(row + u);
    const __m256 l = _mm256_loadu_ps(row + u - 1), r = _mm256_loadu_ps(row + u + 1);
    const __m256 a = _mm256_loadu_ps(up + u), b = _mm256_loadu_ps(down + u);
    const __m256 dl = _mm256_and_ps(_mm256_cmp_ps(l, zero, _CMP_GT_OQ),
                                    _mm256_and_ps(abs_mask, _mm256_sub_ps(l, c)));
    const __m256 dr = _mm256_and_ps(_mm256_cmp_ps(r, zero, _CMP_GT_OQ),
                                    _mm256_and_ps(abs_mask, _mm256_sub_ps(r, c)));
    const __m256 da = _mm256_and_ps(_mm256_cmp_ps(a, zero, _CMP_GT_OQ),
                                    _mm256_and_ps(abs_mask, _mm256_sub_ps(a, c)));
    const __m256 db = _mm256_and_ps(_mm256_cmp_ps(b, zero, _CMP_GT_OQ),
                                    _mm256_and_ps(abs_mask, _mm256_sub_ps(b, c)));
    _mm256_storeu_ps(jump + u, _mm256_max_ps(_mm256_max_ps(dl, dr), _mm256_max_ps(da, db)));
  }
  return u;
}

// The low 64 bits of a * c per lane, c = (c_hi << 32) | c_lo.
[[gnu::target("avx2")]] inline __m256i MulLo64(__m256i a, __m256i c_lo, __m256i c_hi) {
  const __m256i low = _mm256_mul_epu32(a, c_lo);
  const __m256i cross =
      _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(a, 32), c_lo), _mm256_mul_epu32(a, c_hi));
  return _mm256_add_epi64(low, _mm256_slli_epi64(cross, 32));
}

// Mix64 of four lanes.
[[gnu::target("avx2")]] inline __m256i Mix64x4(__m256i z) {
  const __m256i m1_lo = _mm256_set1_epi64x(0x1ce4e5b9LL), m1_hi = _mm256_set1_epi64x(0xbf58476dLL);
  const __m256i m2_lo = _mm256_set1_epi64x(0x133111ebLL), m2_hi = _mm256_set1_epi64x(0x94d049bbLL);
  z = MulLo64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 30)), m1_lo, m1_hi);
  z = MulLo64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 27)), m2_lo, m2_hi);
  return _mm256_xor_si256(z, _mm256_srli_epi64(z, 31));
}

// The noise loop's draws for pixels [u, u + 8 k) of a row, eight at a time (four 64-bit draws,
// each serving two pixels, low half first): StandardNormalFromBits32's arithmetic. `spread` is
// the counter of pixel u's pair. Returns where it stopped.
[[gnu::target("avx2")]] int NoiseDrawsAvx2(std::uint64_t key, std::uint64_t spread,
                                           const float* table, double* draw, int u, int width) {
  const __m256i k = _mm256_set1_epi64x(static_cast<long long>(key));
  // Counters wrap mod 2^64: unsigned products, then the same bits as lanes.
  constexpr std::uint64_t kStep = PixelRandom::kPixelSpreadStep;
  auto lane = [](std::uint64_t x) { return static_cast<long long>(x); };
  __m256i s = _mm256_setr_epi64x(lane(spread), lane(spread + kStep), lane(spread + 2 * kStep),
                                 lane(spread + 3 * kStep));
  const __m256i advance = _mm256_set1_epi64x(lane(4 * kStep));
  const __m256i fraction_mask = _mm256_set1_epi32(0xfffff);
  const __m256d to_unit = _mm256_set1_pd(1.0 / 1048576.0);
  for (; u + 8 <= width; u += 8, s = _mm256_add_epi64(s, advance)) {
    const __m256i bits = Mix64x4(_mm256_xor_si256(k, s));  // 8 x 32 bits in pixel order
    const __m256i bin = _mm256_srli_epi32(bits, 32 - kNormalTableBits);
    const __m256i frac = _mm256_and_si256(bits, fraction_mask);
    // Each bin's two table entries as one 8-byte load (four per gather), then split into the
    // lower entries (low half) and the upper ones (high half).
    const __m256i pairs = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
    for (int half = 0; half < 2; ++half) {
      const __m128i bins =
          half == 0 ? _mm256_castsi256_si128(bin) : _mm256_extracti128_si256(bin, 1);
      const __m256 entries =
          _mm256_permutevar8x32_ps(_mm256_castsi256_ps(_mm256_i32gather_epi64(
                                       reinterpret_cast<const long long*>(table), bins, 4)),
                                   pairs);
      const __m256d f =
          _mm256_mul_pd(_mm256_cvtepi32_pd(half == 0 ? _mm256_castsi256_si128(frac)
                                                     : _mm256_extracti128_si256(frac, 1)),
                        to_unit);
      const __m256d l = _mm256_cvtps_pd(_mm256_castps256_ps128(entries));
      const __m256d h = _mm256_cvtps_pd(_mm256_extractf128_ps(entries, 1));
      _mm256_storeu_pd(draw + u + 4 * half,
                       _mm256_add_pd(l, _mm256_mul_pd(f, _mm256_sub_pd(h, l))));
    }
  }
  return u;
}

// GCC 12 warns falsely inside its AVX-512 headers (its bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Mix64 of eight lanes, with AVX-512's 64-bit multiply.
[[gnu::target("avx512f,avx512dq,avx512bw,avx512vl")]] inline __m512i Mix64x8(__m512i z) {
  z = _mm512_mullo_epi64(_mm512_xor_si512(z, _mm512_srli_epi64(z, 30)),
                         _mm512_set1_epi64(static_cast<long long>(0xbf58476d1ce4e5b9ULL)));
  z = _mm512_mullo_epi64(_mm512_xor_si512(z, _mm512_srli_epi64(z, 27)),
                         _mm512_set1_epi64(static_cast<long long>(0x94d049bb133111ebULL)));
  return _mm512_xor_si512(z, _mm512_srli_epi64(z, 31));
}

// NoiseDrawsAvx2 sixteen pixels at a time (eight 64-bit draws): the same integer steps and the
// same double products and sums, so the same bits (AVX-512 brings FMA, which the compiler would
// fuse the interpolation into: contraction is off here). Returns where it stopped.
[[gnu::target("avx512f,avx512dq,avx512bw,avx512vl"), gnu::optimize("fp-contract=off")]] int
NoiseDrawsAvx512(std::uint64_t key, std::uint64_t spread, const float* table, double* draw, int u,
                 int width) {
  const __m512i k = _mm512_set1_epi64(static_cast<long long>(key));
  constexpr std::uint64_t kStep = PixelRandom::kPixelSpreadStep;
  auto lane = [](std::uint64_t x) { return static_cast<long long>(x); };
  __m512i s = _mm512_setr_epi64(lane(spread), lane(spread + kStep), lane(spread + 2 * kStep),
                                lane(spread + 3 * kStep), lane(spread + 4 * kStep),
                                lane(spread + 5 * kStep), lane(spread + 6 * kStep),
                                lane(spread + 7 * kStep));
  const __m512i advance = _mm512_set1_epi64(lane(8 * kStep));
  const __m512i fraction_mask = _mm512_set1_epi32(0xfffff);
  const __m512d to_unit = _mm512_set1_pd(1.0 / 1048576.0);
  for (; u + 16 <= width; u += 16, s = _mm512_add_epi64(s, advance)) {
    const __m512i bits = Mix64x8(_mm512_xor_si512(k, s));  // 16 x 32 bits in pixel order
    const __m512i bin = _mm512_srli_epi32(bits, 32 - kNormalTableBits);
    const __m512i frac = _mm512_and_si512(bits, fraction_mask);
    for (int half = 0; half < 2; ++half) {
      const __m256i bins =
          half == 0 ? _mm512_castsi512_si256(bin) : _mm512_extracti64x4_epi64(bin, 1);
      // Each bin's two entries as one 8-byte element: the lower entry in its low half.
      const __m512i pairs =
          _mm512_i32gather_epi64(bins, reinterpret_cast<const long long*>(table), 4);
      const __m512d l = _mm512_cvtps_pd(_mm256_castsi256_ps(_mm512_cvtepi64_epi32(pairs)));
      const __m512d h =
          _mm512_cvtps_pd(_mm256_castsi256_ps(_mm512_cvtepi64_epi32(_mm512_srli_epi64(pairs, 32))));
      const __m512d f =
          _mm512_mul_pd(_mm512_cvtepi32_pd(half == 0 ? _mm512_castsi512_si256(frac)
                                                     : _mm512_extracti64x4_epi64(frac, 1)),
                        to_unit);
      _mm512_storeu_pd(draw + u + 8 * half,
                       _mm512_add_pd(l, _mm512_mul_pd(f, _mm512_sub_pd(h, l))));
    }
  }
  return u;
}

// |n - c| where n > 0, else +0.
[[gnu::target("avx512f,avx512dq,avx512bw,avx512vl")]] inline __m512 JumpPart(__m512 n, __m512 c) {
  return _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(n, _mm512_setzero_ps(), _CMP_GT_OQ),
                             _mm512_abs_ps(_mm512_sub_ps(n, c)));
}

// EdgeJumps' SSE2 loop sixteen pixels at a time (masks in place of the and-masks: a cleared
// lane is +0 either way); returns where it stopped.
[[gnu::target("avx512f,avx512dq,avx512bw,avx512vl")]] int EdgeJumpsAvx512(
    const float* __restrict row, const float* __restrict up, const float* __restrict down,
    float* __restrict jump, int width) {
  int u = 0;
  for (; u + 16 <= width; u += 16) {
    const __m512 c = _mm512_loadu_ps(row + u);
    const __m512 horizontal = _mm512_max_ps(JumpPart(_mm512_loadu_ps(row + u - 1), c),
                                            JumpPart(_mm512_loadu_ps(row + u + 1), c));
    const __m512 vertical =
        _mm512_max_ps(JumpPart(_mm512_loadu_ps(up + u), c), JumpPart(_mm512_loadu_ps(down + u), c));
    _mm512_storeu_ps(jump + u, _mm512_max_ps(horizontal, vertical));
  }
  return u;
}

// EncodeAvx2 sixteen pixels at a time (contraction off: AVX-512 brings FMA); returns where it
// stopped.
[[gnu::target("avx512f,avx512dq,avx512bw,avx512vl"), gnu::optimize("fp-contract=off")]] int
EncodeAvx512(const double* z, const double* draw, const float* r_row, double min_range,
             double max_range, std::uint16_t* depth_row, int width) {
  const __m512d zero = _mm512_setzero_pd();
  const __m512d lo = _mm512_set1_pd(min_range), hi = _mm512_set1_pd(max_range);
  const __m512d offset = _mm512_set1_pd(0.4), c0 = _mm512_set1_pd(0.0012),
                c2 = _mm512_set1_pd(0.0019);
  const __m512d mm = _mm512_set1_pd(1000.0), half = _mm512_set1_pd(0.5);
  int u = 0;
  for (; u + 16 <= width; u += 16) {
    __m256i mm8[2];
    for (int q = 0; q < 2; ++q) {
      const int i = u + 8 * q;
      const __m512d zu = _mm512_loadu_pd(z + i);
      const __m512d e = _mm512_sub_pd(zu, offset);
      const __m512d sigma = _mm512_add_pd(c0, _mm512_mul_pd(_mm512_mul_pd(c2, e), e));
      const __m512d noisy = _mm512_add_pd(zu, _mm512_mul_pd(sigma, _mm512_loadu_pd(draw + i)));
      const __m512d r = _mm512_cvtps_pd(_mm256_loadu_ps(r_row + i));
      const __mmask8 ok = _mm512_cmp_pd_mask(r, zero, _CMP_GT_OQ) &
                          _mm512_cmp_pd_mask(noisy, lo, _CMP_GE_OQ) &
                          _mm512_cmp_pd_mask(noisy, hi, _CMP_LE_OQ);
      mm8[q] = _mm512_cvttpd_epi32(
          _mm512_add_pd(_mm512_mul_pd(_mm512_maskz_mov_pd(ok, noisy), mm), half));
    }
    // Signed saturation to 16 bits, as the SSE2 pack does.
    const __m512i both = _mm512_inserti64x4(_mm512_castsi256_si512(mm8[0]), mm8[1], 1);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(depth_row + u), _mm512_cvtsepi32_epi16(both));
  }
  return u;
}
#pragma GCC diagnostic pop

// The encoding loop's SSE2 arithmetic eight pixels at a time (max_range below 32 m); returns
// where it stopped.
[[gnu::target("avx2")]] int EncodeAvx2(const double* z, const double* draw, const float* r_row,
                                       double min_range, double max_range, std::uint16_t* depth_row,
                                       int width) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256d lo = _mm256_set1_pd(min_range), hi = _mm256_set1_pd(max_range);
  const __m256d offset = _mm256_set1_pd(0.4), c0 = _mm256_set1_pd(0.0012),
                c2 = _mm256_set1_pd(0.0019);
  const __m256d mm = _mm256_set1_pd(1000.0), half = _mm256_set1_pd(0.5);
  int u = 0;
  for (; u + 8 <= width; u += 8) {
    __m128i mm4[2];
    for (int q = 0; q < 2; ++q) {
      const int i = u + 4 * q;
      const __m256d zu = _mm256_loadu_pd(z + i);
      const __m256d e = _mm256_sub_pd(zu, offset);
      const __m256d sigma = _mm256_add_pd(c0, _mm256_mul_pd(_mm256_mul_pd(c2, e), e));
      const __m256d noisy = _mm256_add_pd(zu, _mm256_mul_pd(sigma, _mm256_loadu_pd(draw + i)));
      const __m256d r = _mm256_cvtps_pd(_mm_loadu_ps(r_row + i));
      const __m256d ok = _mm256_and_pd(_mm256_cmp_pd(r, zero, _CMP_GT_OQ),
                                       _mm256_and_pd(_mm256_cmp_pd(noisy, lo, _CMP_GE_OQ),
                                                     _mm256_cmp_pd(noisy, hi, _CMP_LE_OQ)));
      mm4[q] =
          _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(_mm256_and_pd(ok, noisy), mm), half));
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(depth_row + u), _mm_packs_epi32(mm4[0], mm4[1]));
  }
  return u;
}
#endif

// Per pixel of a row, the largest depth jump to a 4-neighbour with a return (0 = none).
// Written branch-free over restrict pointers so that it vectorises; row[-1] and row[width]
// must exist (zero padding).
void EdgeJumps(const float* __restrict row, const float* __restrict up,
               const float* __restrict down, float* __restrict jump, int width) {
  int u = 0;
#if defined(__x86_64__)
  if (UseAvx512()) u = EdgeJumpsAvx512(row, up, down, jump, width);
  if (UseAvx2()) u += EdgeJumpsAvx2(row + u, up + u, down + u, jump + u, width - u);
#endif
#if defined(__SSE2__)
  // Four at a time by hand (the compiler does not): a mask in place of the multiply by 0 or 1
  // (the product with 1 is the value, with 0 it is +0, as the mask gives), MAXPS for the
  // comparisons (it returns a > b ? a : b), so the same bits.
  const __m128 zero = _mm_setzero_ps();
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  auto part = [&](__m128 n, __m128 c) {
    return _mm_and_ps(_mm_cmpgt_ps(n, zero), _mm_and_ps(abs_mask, _mm_sub_ps(n, c)));
  };
  for (; u + 4 <= width; u += 4) {
    const __m128 c = _mm_loadu_ps(row + u);
    const __m128 horizontal =
        _mm_max_ps(part(_mm_loadu_ps(row + u - 1), c), part(_mm_loadu_ps(row + u + 1), c));
    const __m128 vertical =
        _mm_max_ps(part(_mm_loadu_ps(up + u), c), part(_mm_loadu_ps(down + u), c));
    _mm_storeu_ps(jump + u, _mm_max_ps(horizontal, vertical));
  }
#endif
  for (; u < width; ++u) {
    const float c = row[u];
    const float l = row[u - 1], r = row[u + 1], a = up[u], b = down[u];
    const float dl = static_cast<float>(l > 0.f) * std::fabs(l - c);
    const float dr = static_cast<float>(r > 0.f) * std::fabs(r - c);
    const float da = static_cast<float>(a > 0.f) * std::fabs(a - c);
    const float db = static_cast<float>(b > 0.f) * std::fabs(b - c);
    const float horizontal = dl > dr ? dl : dr;
    const float vertical = da > db ? da : db;
    jump[u] = horizontal > vertical ? horizontal : vertical;
  }
}

}  // namespace

DepthRows::DepthRows(const Model& model, const PixelRandom& rng, std::uint16_t* depth_mm)
    : model_(model),
      rng_(rng),
      depth_mm_(depth_mm),
      normal_table_(NormalQuantileTable()),
      stride_(static_cast<std::size_t>(model.width) + 2),
      sensed_(4 * stride_, 0.0f),
      returned_(3 * static_cast<std::size_t>(model.width), 0.0f),
      jump_(static_cast<std::size_t>(model.width), 0.0f),
      z_(static_cast<std::size_t>(model.width), 0.0),
      noise_(static_cast<std::size_t>(model.width), 0.0) {}

float* DepthRows::SensedRow(int v) {
  const std::size_t r = (v < 0 || v >= model_.height) ? 3 : static_cast<std::size_t>(v % 3);
  return sensed_.data() + r * stride_ + 1;
}

float* DepthRows::ReturnedRow(int v) {
  return returned_.data() + static_cast<std::size_t>(v % 3) * model_.width;
}

float* DepthRows::StartSensed(int v) {
  float* row = SensedRow(v);
  std::fill(row, row + model_.width, 0.0f);
  return row;
}

float* DepthRows::StartReturned(int v) {
  float* row = ReturnedRow(v);
  std::fill(row, row + model_.width, 0.0f);
  return row;
}

void DepthRows::Finish(int v) {
  const int width = model_.width;
  const float* s_row = SensedRow(v);
  const float* s_up = SensedRow(v - 1);
  const float* s_down = SensedRow(v + 1);
  const float* r_row = ReturnedRow(v);
  std::uint16_t* depth_row = depth_mm_ + static_cast<std::size_t>(v) * width;
  const auto min_jump = static_cast<float>(model_.flying.min_jump_m);
  if (model_.flying_pixels) EdgeJumps(s_row, s_up, s_down, jump_.data(), width);
  const auto first_pixel = static_cast<std::uint32_t>(static_cast<std::size_t>(v) * width);
  // Locals, so the loop keeps them in registers rather than reloading them around the stores.
  const double min_range = model_.min_range;
  const double max_range = model_.max_range;
  const bool flying = model_.flying_pixels;
  const bool noise = model_.noise;
  const float* const normal_table = normal_table_;
  double* const z = z_.data();
  double* const draw = noise_.data();
  // The returned depths, with a mixed depth at the edges that fly: the neighbour across the
  // largest jump (the first of equals) mixes in.
  for (int u = 0; u < width; ++u) z[u] = r_row[u];
  if (flying) {
    int u = 0;
    for (; u < width; ++u) {
#if defined(__SSE2__)
      // Edges are few: skip four pixels at a time while none of them is one.
      if ((u & 3) == 0 && u + 4 <= width &&
          _mm_movemask_ps(_mm_cmpge_ps(_mm_loadu_ps(jump_.data() + u), _mm_set1_ps(min_jump))) ==
              0) {
        u += 3;
        continue;
      }
#endif
      if (!(jump_[u] >= min_jump) || !(z[u] > 0)) continue;
      const auto pixel = first_pixel + static_cast<std::uint32_t>(u);
      const double s = s_row[u];
      const float neighbours[4] = {s_row[u - 1], s_row[u + 1], s_up[u], s_down[u]};
      double z_other = 0;
      double largest = 0;
      for (const float n : neighbours) {
        if (n > 0 && std::abs(n - s) > largest) {
          largest = std::abs(n - s);
          z_other = n;
        }
      }
      z[u] +=
          FlyingPixelDepth(model_.flying, s, z_other, rng_.Bits(pixel, PixelStream::kFlying)) - s;
    }
  }
  // The noise draws of the whole row (pixels without a return too: no branch per pixel), one
  // 64-bit draw per pixel pair (NoiseNormal), its counter stepped along the row
  // (PixelRandom::Spread).
  if (noise) {
    int u = 0;
    if ((first_pixel & 1) != 0) draw[u++] = NoiseNormal(rng_, first_pixel, normal_table);
    std::uint64_t spread = PixelRandom::Spread((first_pixel + u) >> 1,
                                               static_cast<std::uint32_t>(PixelStream::kNoise));
#if defined(__x86_64__)
    if (UseAvx2()) {
      // The widest loop first, the next one on what it leaves; the counter follows the pixels.
      auto advance = [&](int from) {
        spread += static_cast<std::uint64_t>((u - from) / 2) * PixelRandom::kPixelSpreadStep;
      };
      int start = u;
      if (UseAvx512()) {
        u = NoiseDrawsAvx512(rng_.key(), spread, normal_table, draw, u, width);
        advance(start);
        start = u;
      }
      u = NoiseDrawsAvx2(rng_.key(), spread, normal_table, draw, u, width);
      advance(start);
    }
#endif
    for (; u + 2 <= width; u += 2, spread += PixelRandom::kPixelSpreadStep) {
      const std::uint64_t bits = rng_.FromSpread(spread);
      draw[u] = StandardNormalFromBits32(static_cast<std::uint32_t>(bits), normal_table);
      draw[u + 1] = StandardNormalFromBits32(static_cast<std::uint32_t>(bits >> 32), normal_table);
    }
    if (u < width) draw[u] = NoiseNormal(rng_, first_pixel + u, normal_table);
  } else {
    std::fill(draw, draw + width, 0.0);
  }
  // Noise, range limits and millimetres, branch free. Without noise the draw of 0 adds
  // sigma * 0 = 0, which leaves every depth as it was.
  int u = 0;
#if defined(__SSE2__)
  // Four pixels at a time: AxialNoiseSigma's and the loop's arithmetic in the same order, so the
  // same bits (its constants are repeated here: change both together; the recorded depth hashes
  // of frame_hash_test catch a mismatch); the millimetres fit the signed 16-bit pack when
  // max_range is below 32 m.
  if (max_range < 32.0) {
#if defined(__x86_64__)
    if (UseAvx512()) u = EncodeAvx512(z, draw, r_row, min_range, max_range, depth_row, width);
    if (UseAvx2()) {
      u += EncodeAvx2(z + u, draw + u, r_row + u, min_range, max_range, depth_row + u, width - u);
    }
#endif
    const __m128d zero = _mm_setzero_pd();
    const __m128d lo = _mm_set1_pd(min_range), hi = _mm_set1_pd(max_range);
    const __m128d offset = _mm_set1_pd(0.4), c0 = _mm_set1_pd(0.0012), c2 = _mm_set1_pd(0.0019);
    const __m128d mm = _mm_set1_pd(1000.0), half = _mm_set1_pd(0.5);
    auto two = [&](int i) {
      const __m128d zu = _mm_loadu_pd(z + i);
      const __m128d e = _mm_sub_pd(zu, offset);
      const __m128d sigma = _mm_add_pd(c0, _mm_mul_pd(_mm_mul_pd(c2, e), e));
      const __m128d noisy = _mm_add_pd(zu, _mm_mul_pd(sigma, _mm_loadu_pd(draw + i)));
      const __m128d r =
          _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(r_row + i))));
      const __m128d ok = _mm_and_pd(_mm_cmpgt_pd(r, zero),
                                    _mm_and_pd(_mm_cmpge_pd(noisy, lo), _mm_cmple_pd(noisy, hi)));
      return _mm_cvttpd_epi32(_mm_add_pd(_mm_mul_pd(_mm_and_pd(ok, noisy), mm), half));
    };
    for (; u + 4 <= width; u += 4) {
      const __m128i ab = _mm_unpacklo_epi64(two(u), two(u + 2));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(depth_row + u), _mm_packs_epi32(ab, ab));
    }
  }
#endif
  for (; u < width; ++u) {
    const double zu = z[u];
    const double noisy = zu + AxialNoiseSigma(zu) * draw[u];
    const bool ok = r_row[u] > 0 && noisy >= min_range && noisy <= max_range;
    depth_row[u] = static_cast<std::uint16_t>((ok ? noisy : 0.0) * 1000.0 + 0.5);
  }
}

}  // namespace autochair::hw::sim
