// The shortest text that reads back as the same double, exactly as std::to_chars(first,
// last, v) writes it, in far fewer instructions: libstdc++'s to_chars computes its powers
// of ten as it goes, and a log of four signals at every step spent three quarters of its
// formatting there. This is Giulietti's Schubfach ("The Schubfach way to render doubles",
// 2020) with the whole table of powers, built at compile time.
//
// Kept over fmt (issue #20 §6; `build/bin/engine_bench w4-format`, run by scripts/bench):
// fmt 9.1's shortest round trip, fmt::format_to(out, FMT_COMPILE("{}"), v), took 1.06-1.14x
// this one's CPU time on W4's 3.2 million numbers (medians of 15 turns, in each of 10 runs;
// 1.02-1.11x with fmt header-only; W4 end to end over W1, the writer's thread hiding some
// of it: 2.04 against 1.98). And its text is not to_chars': fixed notation for decimal
// exponents -4 to 15 ("0.0001", "100000"), scientific past them (2^60 as
// "1.152921504606847e+18"), where to_chars takes the shorter ("1e-04", "1e+05") and writes a
// whole number exactly: W4's times 1e-04 to 9e-04 came out changed (the shipped diagrams'
// CSVs happen to hold no such number). fmt's Dragonbox digits (fmt::detail) under the
// layout below took 1.14x.

#include <array>
#include <charconv>
#include <cstdint>
#include <cstring>

#include "blockflow/text.h"

namespace blockflow {
namespace {

using u64 = std::uint64_t;
__extension__ using u128 = unsigned __int128;  // g++ and clang; ISO C++ has none

// floor(log10(2^q)), floor(log10(3/4 · 2^q)) and floor(log2(10^e)), exact for every
// exponent a double needs (checked against exact rational arithmetic for |q| <= 1100 and
// |e| <= 400). >> of a negative number rounds down (C++20).
constexpr int floor_log10_pow2(int q) {
  return static_cast<int>((q * std::int64_t{661971961083}) >> 41);
}
constexpr int floor_log10_three_quarters_pow2(int q) {
  return static_cast<int>((q * std::int64_t{661971961083} - 274743187321) >> 41);
}
constexpr int floor_log2_pow10(int e) {
  return static_cast<int>((e * std::int64_t{913124641741}) >> 38);
}

constexpr int kMinK = -324, kMaxK = 292;  // the decimal exponents k of doubles
constexpr u64 kMask63 = (u64{1} << 63) - 1;

// g(k) = floor(10^-k · 2^-r) + 1, r = floor_log2_pow10(-k) - 125, so that 2^125 <= g <
// 2^126; held as g = high · 2^63 + low, both below 2^63.
struct Power {
  u64 high, low;
};

// Unsigned integers of up to 1 280 bits, for building the table.
struct BigInt {
  std::array<std::uint32_t, 40> limbs{};  // least significant first

  constexpr void multiply(std::uint32_t m) {
    u64 carry = 0;
    for (std::uint32_t& limb : limbs) {
      const u64 product = u64{limb} * m + carry;
      limb = static_cast<std::uint32_t>(product);
      carry = product >> 32;
    }
  }
  constexpr void divide(std::uint32_t d) {  // rounding down
    u64 remainder = 0;
    for (std::size_t i = limbs.size(); i-- > 0;) {
      const u64 part = (remainder << 32) | limbs[i];
      limbs[i] = static_cast<std::uint32_t>(part / d);
      remainder = part % d;
    }
  }
  // floor(this / 2^shift), which must be below 2^128.
  constexpr u128 shifted_down(int shift) const {
    auto limb = [&](int i) { return i < static_cast<int>(limbs.size()) ? u64{limbs[i]} : 0; };
    const int first = shift / 32, bit = shift % 32;
    u128 result = 0;
    for (int j = 3; j >= 0; --j) {  // 32 bits each, from two limbs: five limbs in all
      const u64 piece = ((limb(first + j) | limb(first + j + 1) << 32) >> bit) & 0xffffffff;
      result = (result << 32) | piece;
    }
    return result;
  }
};

constexpr Power split(u128 g) {
  return {static_cast<u64>(g >> 63), static_cast<u64>(g) & kMask63};
}

constexpr std::array<Power, kMaxK - kMinK + 1> make_powers() {
  std::array<Power, kMaxK - kMinK + 1> powers{};
  // k <= 0: 10^-k is a whole number.
  BigInt ten_to{};
  ten_to.limbs[0] = 1;
  for (int k = 0; k >= kMinK; --k) {
    const int r = floor_log2_pow10(-k) - 125;
    const u128 g = r >= 0 ? ten_to.shifted_down(r) : ten_to.shifted_down(0) << -r;
    powers[k - kMinK] = split(g + 1);
    ten_to.multiply(10);
  }
  // k > 0: floor(2^-r / 10^k) = floor(2^(-r-k) / 5^k) = floor(floor(2^M / 5^k) / 2^(M+r+k)).
  constexpr int kM = 1200;
  BigInt quotient{};
  quotient.limbs[kM / 32] = std::uint32_t{1} << (kM % 32);
  for (int k = 1; k <= kMaxK; ++k) {
    quotient.divide(5);
    const int r = floor_log2_pow10(-k) - 125;
    powers[k - kMinK] = split(quotient.shifted_down(kM + r + k) + 1);
  }
  return powers;
}

constexpr std::array<Power, kMaxK - kMinK + 1> kPowers = make_powers();
static_assert(kPowers[-kMinK].high == u64{1} << 62 && kPowers[-kMinK].low == 1, "g(0) = 2^125 + 1");

// The round-to-odd product of g and cp, scaled down by 2^128 (the paper's rop).
inline u64 round_to_odd(const Power& g, u64 cp) {
  const u64 x1 = static_cast<u64>((u128{g.low} * cp) >> 64);
  const u128 y = u128{g.high} * cp;
  const u64 z = (static_cast<u64>(y) >> 1) + x1;
  const u64 vbp = static_cast<u64>(y >> 64) + (z >> 63);
  return vbp | (((z & kMask63) + kMask63) >> 63);
}

struct Decimal {
  u64 digits;    // the significand, trailing zeros not yet dropped
  int exponent;  // value = digits · 10^exponent
};

// The shortest decimal (closest to v among the shortest, ties to an even last digit) of
// c · 2^q, c a normal double's significand (the paper's figure 7, computed as in figure 9).
Decimal schubfach(int q, u64 c) {
  // The paper's `out`: 1 for an odd significand, whose rounding interval excludes its ends.
  const u64 out = c & 1;
  const u64 cb = c << 2;
  const u64 cbr = cb + 2;
  u64 cbl;
  int k;
  if (c != u64{1} << 52 || q == -1074) {
    cbl = cb - 2;  // the neighbours are equally far
    k = floor_log10_pow2(q);
  } else {
    cbl = cb - 1;  // at a power of two the lower neighbour is half as far
    k = floor_log10_three_quarters_pow2(q);
  }
  const int h = q + floor_log2_pow10(-k) + 2;
  const Power& g = kPowers[k - kMinK];
  const u64 vb = round_to_odd(g, cb << h);
  const u64 vbl = round_to_odd(g, cbl << h);
  const u64 vbr = round_to_odd(g, cbr << h);
  const u64 s = vb >> 2;
  if (s >= 100) {
    // One digit fewer: sp10 and tp10 are the multiples of ten around s.
    const u64 sp10 = 10 * (s / 10);
    const u64 tp10 = sp10 + 10;
    const bool upin = vbl + out <= sp10 << 2;
    const bool wpin = (tp10 << 2) + out <= vbr;
    if (upin != wpin) return {upin ? sp10 : tp10, k};
  }
  const u64 t = s + 1;
  const bool uin = vbl + out <= s << 2;
  const bool win = (t << 2) + out <= vbr;
  if (uin != win) return {uin ? s : t, k};
  // Both read back: the closer one, or the even one at a tie.
  const std::int64_t compare = static_cast<std::int64_t>(vb - ((s + t) << 1));
  return {compare < 0 || (compare == 0 && (s & 1) == 0) ? s : t, k};
}

constexpr char kTwoDigits[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Two digits of v < 100, four of v < 10^4, eight of v < 10^8, with leading zeros.
inline void write2(char* out, std::uint32_t v) {
  std::memcpy(out, kTwoDigits + 2 * v, 2);
}
inline void write4(char* out, std::uint32_t v) {
  write2(out, v / 100);
  write2(out + 2, v % 100);
}
inline void write8(char* out, std::uint32_t v) {
  write4(out, v / 10000);
  write4(out + 4, v % 10000);
}

// The digits of a u64, at their places in a buffer that a few fixed-size copies take apart.
struct Digits {
  static constexpr int kPlaces = 20;  // of a u64
  char text[48];      // kPlaces digits with leading zeros, then room for the copies' overreach
  const char* first;  // the leading non-zero digit
  int length;         // of the digits from `first` on
  int count;          // of those up to the last non-zero one
};

void split_digits(u64 d, Digits& digits) {
  constexpr u64 kTen8 = 100'000'000;
  write4(digits.text, static_cast<std::uint32_t>(d / (kTen8 * kTen8)));
  write8(digits.text + 4, static_cast<std::uint32_t>(d / kTen8 % kTen8));
  write8(digits.text + 12, static_cast<std::uint32_t>(d % kTen8));
  const char* first = digits.text;
  while (*first == '0') ++first;  // d > 0
  const char* last = digits.text + Digits::kPlaces - 1;
  while (*last == '0') --last;
  digits.first = first;
  digits.length = static_cast<int>(digits.text + Digits::kPlaces - first);
  digits.count = static_cast<int>(last - first) + 1;
}

// v ≥ 2^53, a whole number c · 2^q below 2^128, in full: in fixed notation its own digits
// are as short as its shortest decimal padded with zeros, and closer (to_chars' choice).
char* write_whole(char* out, u64 c, int q) {
  const u128 v = u128{c} << q;
  constexpr u64 kTen19 = 10'000'000'000'000'000'000u;
  Digits low;
  split_digits(static_cast<u64>(v % kTen19), low);
  const int low_digits = low.length;
  if (v >= kTen19) {
    Digits high;
    split_digits(static_cast<u64>(v / kTen19), high);
    const int high_digits = high.length;
    std::memcpy(out, high.first, static_cast<std::size_t>(high_digits));
    out += high_digits;
    std::memset(out, '0', static_cast<std::size_t>(19 - low_digits));  // the low part's zeros
    out += 19 - low_digits;
  }
  std::memcpy(out, low.first, static_cast<std::size_t>(low_digits));
  return out + low_digits;
}

// The decimal `digits · 10^exponent`, the shortest of v = c · 2^q, written as to_chars
// writes it: fixed notation unless scientific is shorter. Every copy has a fixed size (a
// few moves, no call): `out` has room for 48 characters, and those past the end returned
// are scratch.
char* write_decimal(char* out, u64 significand, int exponent, u64 c, int q) {
  Digits d;
  split_digits(significand, d);
  const int n = d.count;
  exponent += d.length - n;           // the dropped zeros
  const int lead = exponent + n - 1;  // the leading digit's power of ten
  const int fixed_length = lead >= 0 ? (n <= lead + 1 ? lead + 1 : n + 1) : n + 1 - lead;
  const int scientific_length = n + (n > 1 ? 1 : 0) + 2 + (lead >= 100 || lead <= -100 ? 3 : 2);
  if (fixed_length <= scientific_length) {
    // Then lead >= -4, and at most 5 zeros pad a whole number: the copies below suffice.
    if (lead < 0) {  // 0.000ddd
      std::memcpy(out, "0.000000", 8);
      std::memcpy(out + 1 - lead, d.first, 24);
      return out + fixed_length;
    }
    if (n <= lead + 1) {  // ddd000
      if (q > 0) return write_whole(out, c, q);
      std::memcpy(out, d.first, 24);
      std::memcpy(out + n, "00000000", 8);
      return out + fixed_length;
    }
    std::memcpy(out, d.first, 24);  // ddd.ddd
    out[lead + 1] = '.';
    std::memcpy(out + lead + 2, d.first + lead + 1, 16);
    return out + fixed_length;
  }
  out[0] = d.first[0];  // d.ddde±XX
  char* p = out + 1;
  if (n > 1) {
    p[0] = '.';
    std::memcpy(p + 1, d.first + 1, 16);
    p += n;
  }
  p[0] = 'e';
  p[1] = lead < 0 ? '-' : '+';
  const int magnitude = lead < 0 ? -lead : lead;
  if (magnitude >= 100) {
    p[2] = static_cast<char>('0' + magnitude / 100);
    write2(p + 3, static_cast<std::uint32_t>(magnitude % 100));
    return p + 5;
  }
  write2(p + 2, static_cast<std::uint32_t>(magnitude));
  return p + 4;
}

}  // namespace

char* double_to_chars(char* first, double v) {
  u64 bits;
  std::memcpy(&bits, &v, sizeof bits);
  const u64 fraction = bits & ((u64{1} << 52) - 1);
  const int biased_exponent = static_cast<int>((bits >> 52) & 0x7ff);
  // Zero, subnormals, infinities and NaN: to_chars' own (rare in logs; and for the
  // smallest subnormals the paper's variant gives two digits where to_chars gives one).
  if (biased_exponent == 0 || biased_exponent == 0x7ff) {
    return std::to_chars(first, first + 32, v).ptr;
  }
  if (bits >> 63) *first++ = '-';
  const u64 c = (u64{1} << 52) | fraction;
  const int q = biased_exponent - 1075;  // v = ±c · 2^q
  // A whole number below 2^53 is its own shortest decimal (the paper's fast path).
  if (q < 0 && q > -53 && (c & ((u64{1} << -q) - 1)) == 0) {
    return write_decimal(first, c >> -q, 0, c, q);
  }
  const Decimal d = schubfach(q, c);
  return write_decimal(first, d.digits, d.exponent, c, q);
}

}  // namespace blockflow
