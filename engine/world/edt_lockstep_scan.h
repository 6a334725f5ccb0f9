// The lockstep envelope scan of distance_field.cpp, written once over a lane
// type. Included only by distance_field.cpp, once per instruction set, inside
// that set's namespace and target pragma, after it has defined:
//   kWidth                 columns per tile (lanes of I)
//   I, M                   a vector of kWidth int32, and a lane mask
//   I set1(int); I zero(); I add(I, I); I sub(I, I); I mul(I, I); I bit_or(I, I)
//   template <int N> I shl(I)
//   M gt(I a, I b)         a > b per lane;  M both(M, M); M either(M, M); M no_lanes(); bool any(M)
//   I select(M, I if_true, I if_false); I keep(M, I) (zero where not in M)
//   I load(const int32_t*, M lanes, I fill); void store(int32_t*, M lanes, I)
//   I floor_div(I num, I den)   floor(num / den) exactly, den > 0
//   void pop_lanes(I& s, I& f, I& t, M m, const int64_t* rec)
//   void store_records(int64_t* rec, I link, I height)
// and, from the enclosing namespace, kNone, kFar and LineKind. Only these and
// the language itself: no standard-library template is instantiated here,
// so nothing compiled for the instruction set is shared with the rest of the
// program. (No include guard: included once per instruction set.)

// The lockstep scan over T tiles of kWidth columns, in place. Tile k starts at
// col[k] (row u at col[k] + u * stride) and covers the lanes in mask[k] (none:
// no such tile; col[k] must still be a valid address). `rec` is scratch of
// T * (n + 1) * kWidth records: row r = apex + 1 of tile k holds, for the
// parabola with apex r - 1, the one under it on the lane's stack: (its apex +
// 2) << 16 | its region start in the low 32 bits, its height in the high 32.
// The stack top (apex s, height f, region start t) stays in registers; s = -2
// is an empty stack, s = -1 the floor.
template <int T>
void envelope_tiles(std::int32_t* const* col, const M* mask, std::ptrdiff_t stride, int n, LineKind kind,
                    std::int64_t* rec) {
  const I none = set1(kNone), minus2 = set1(-2);
  const I one = set1(1), two = set1(2);
  const I vn = set1(n);
  const std::ptrdiff_t tile_rows = std::ptrdiff_t(n + 1) * kWidth;
  I s[T], f[T], t[T];
  for (int k = 0; k < T; ++k) {
    s[k] = set1(kind.floor ? -1 : -2);
    f[k] = zero();
    t[k] = zero();
    // under the floor (or an empty stack): nothing
    for (int lane = 0; lane < kWidth; ++lane) rec[k * tile_rows + lane] = 0;
  }
  const int ahead = 8;  // rows prefetched ahead: the z pass strides by a whole plane
  for (int u = 0; u < n; ++u) {
    const I vu = set1(u);
    I fu[T];
    M valid[T];
    M any_valid = no_lanes();
    for (int k = 0; k < T; ++k) {
      if (u + ahead < n) _mm_prefetch(reinterpret_cast<const char*>(col[k] + (u + ahead) * stride), _MM_HINT_T0);
      fu[k] = load(col[k] + u * stride, mask[k], none);
      valid[k] = gt(none, fu[k]);
      any_valid = either(any_valid, valid[k]);
    }
    // a row of "none" in every lane changes no stack, and its records (row
    // u + 1) are read only by a lane that pushed u: skipped. Rows without an
    // obstacle are common: the x-rows of a slab away from its obstacles (y
    // pass), the z-slabs above every obstacle (z pass).
    if (!any(any_valid)) continue;
    // drop the parabolas that u is below at the start of their own region
    for (;;) {
      M drop[T];
      M dropping = no_lanes();
      for (int k = 0; k < T; ++k) {
        const M has = both(valid[k], gt(s[k], minus2));
        const I a = sub(t[k], s[k]), b = sub(t[k], vu);
        const I above = add(mul(a, a), f[k]);
        const I under = add(mul(b, b), fu[k]);
        drop[k] = both(has, gt(above, under));
        dropping = either(dropping, drop[k]);
      }
      if (!any(dropping)) break;
      for (int k = 0; k < T; ++k) pop_lanes(s[k], f[k], t[k], drop[k], rec + k * tile_rows);
    }
    // push u where its region starts inside the line: at Meijster's Sep + 1
    for (int k = 0; k < T; ++k) {
      const M has = both(valid[k], gt(s[k], minus2));
      const I num = sub(add(sub(mul(vu, vu), mul(s[k], s[k])), fu[k]), f[k]);
      const I den = shl<1>(sub(vu, s[k]));
      const I w = keep(has, add(floor_div(num, den), one));  // an empty stack: u rules from 0
      const M push = both(valid[k], gt(vn, w));
      const std::ptrdiff_t row = k * tile_rows + std::ptrdiff_t(u + 1) * kWidth;
      store_records(rec + row, bit_or(shl<16>(add(s[k], two)), t[k]), f[k]);
      s[k] = select(push, vu, s[k]);
      f[k] = select(push, fu[k], f[k]);
      t[k] = select(push, w, t[k]);
    }
  }
  // fill from the end: a lane pops while u lies before its top's region
  const I empty = set1(kind.final ? kFar : kNone);
  for (int u = n - 1; u >= 0; --u) {
    const I vu = set1(u);
    for (;;) {
      M drop[T];
      M dropping = no_lanes();
      for (int k = 0; k < T; ++k) {
        drop[k] = gt(t[k], vu);
        dropping = either(dropping, drop[k]);
      }
      if (!any(dropping)) break;
      for (int k = 0; k < T; ++k) pop_lanes(s[k], f[k], t[k], drop[k], rec + k * tile_rows);
    }
    for (int k = 0; k < T; ++k) {
      const I d = sub(vu, s[k]);
      const I v = add(mul(d, d), f[k]);
      store(col[k] + u * stride, mask[k], select(gt(s[k], minus2), v, empty));
    }
  }
}
