// The kernel bodies of arm_kernels.h, written once over a lane type. Included
// only by arm_kernels_<isa>.cpp, inside an anonymous namespace, after the
// file has defined:
//   V                 the lane type (double, or a GCC vector of doubles)
//   kWidth            lanes in V
//   V splat(double); V load(const double*); void store(double*, V);
//   V vsqrt(V); V vmin(V, V); V vmax(V, V); V vsel(mask, V if_true, V if_false)
// No standard-library template may be used here: in the SIMD files this code
// is compiled for another instruction set, and an instantiation shared with
// the rest of the program would break the one-definition rule.
// (No include guard: each kernel file includes it once.)

struct Vec3L {
  V x, y, z;
};

inline Vec3L sub(const Vec3L& a, const Vec3L& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3L add_scaled(const Vec3L& a, V s, const Vec3L& d) { return {a.x + s * d.x, a.y + s * d.y, a.z + s * d.z}; }
inline V dot(const Vec3L& a, const Vec3L& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V vabs(V x) { return vsel(x < splat(0.0), -x, x); }
inline V clamp01(V x) { return vmin(vmax(x, splat(0.0)), splat(1.0)); }
inline V clamp_sym(V x, V h) { return vmin(vmax(x, -h), h); }
// The smallest lane.
inline double lowest(V x) {
  double lanes[kWidth];
  store(lanes, x);
  double m = lanes[0];
  for (int i = 1; i < kWidth; ++i) m = lanes[i] < m ? lanes[i] : m;
  return m;
}
inline Vec3L splat3(double x, double y, double z) { return {splat(x), splat(y), splat(z)}; }
inline Vec3L load3(const double* x, const double* y, const double* z, int k) {
  return {load(x + k), load(y + k), load(z + k)};
}

// Distance between the cores p1 + s d1 and p2 + t d2 (s, t in [0, 1]);
// len2 = |d|^2, inv = 1 / len2 or 0 for a point. Ericson's closest points
// (Real-Time Collision Detection 5.1.9) without branches: s from the
// unconstrained optimum (0 for parallel cores), t optimal for s and clamped,
// then s optimal for that t, which is the optimum whenever the first s was.
inline V segment_gap(const Vec3L& p1, const Vec3L& d1, V a, V inv_a, const Vec3L& p2,
                     const Vec3L& d2, V e, V inv_e) {
  const Vec3L r = sub(p1, p2);
  const V f = dot(d2, r), c = dot(d1, r), b = dot(d1, d2);
  const V denom = a * e - b * b;
  const V s0 = vsel(denom > splat(1e-14) * a * e, clamp01((b * f - c * e) / denom), splat(0.0));
  const V t = clamp01((b * s0 + f) * inv_e);
  const V s = clamp01((b * t - c) * inv_a);
  const Vec3L w = sub(add_scaled(p1, s, d1), add_scaled(p2, t, d2));
  return vsqrt(dot(w, w));
}

inline void sphere_lanes(const Vec3L& a, const Vec3L& d, V inv_len2, V radius, const ObstacleLanes& o,
                         double* out) {
  for (int k = 0; k < o.spheres; k += kWidth) {
    const Vec3L centre = load3(o.sx, o.sy, o.sz, k);
    const V t = clamp01(dot(sub(centre, a), d) * inv_len2);
    const Vec3L w = sub(add_scaled(a, t, d), centre);
    store(out + k, vsqrt(dot(w, w)) - radius - load(o.sr + k));
  }
}

inline void capsule_lanes(const Vec3L& a, const Vec3L& d, V len2, V inv_len2, V radius,
                          const ObstacleLanes& o, double* out) {
  for (int k = 0; k < o.capsules; k += kWidth) {
    const Vec3L e = load3(o.cex, o.cey, o.cez, k);
    const Vec3L f = load3(o.cfx, o.cfy, o.cfz, k);
    const Vec3L d2 = sub(f, e);
    const V inv_e = load(o.cinv + k);
    const V gap = segment_gap(a, d, len2, inv_len2, e, d2, dot(d2, d2), inv_e);
    store(out + k, gap - radius - load(o.cr + k));
  }
}

constexpr int kProjections = 3;  // alternating projections before the separating axis

// How far the interval [min(p, q), max(p, q)] lies outside [-half, half].
inline V axis_gap(V p, V q, V half) {
  const V lo = vmin(p, q), hi = vmax(p, q);
  return vmax(splat(0.0), vmax(lo - half, -half - hi));
}

// Box in its own frame: the segment a' + t d' against [-h, h].
inline V box_bound(const Vec3L& a, const Vec3L& d, V inv_len2, const Vec3L& h) {
  // gap between the segment's bounds and the box: a bound for any segment
  const Vec3L b = {a.x + d.x, a.y + d.y, a.z + d.z};
  const V gx = axis_gap(a.x, b.x, h.x), gy = axis_gap(a.y, b.y, h.y), gz = axis_gap(a.z, b.z, h.z);
  const V bounds_gap = vsqrt(gx * gx + gy * gy + gz * gz);
  // start from the segment point nearest the centre, then project back and forth
  V t = clamp01(-dot(a, d) * inv_len2);
  Vec3L p = add_scaled(a, t, d), q;
  for (int i = 0; i < kProjections; ++i) {
    q = {clamp_sym(p.x, h.x), clamp_sym(p.y, h.y), clamp_sym(p.z, h.z)};
    t = clamp01(dot(sub(q, a), d) * inv_len2);
    p = add_scaled(a, t, d);
  }
  q = {clamp_sym(p.x, h.x), clamp_sym(p.y, h.y), clamp_sym(p.z, h.z)};
  const Vec3L w = sub(p, q);
  const V w2 = dot(w, w);
  const V inv_norm = splat(1.0) / vsqrt(vmax(w2, splat(1e-300)));
  const Vec3L n = {w.x * inv_norm, w.y * inv_norm, w.z * inv_norm};
  // separation of the supports along n: min over the segment minus max over the box
  const V support_box = h.x * vabs(n.x) + h.y * vabs(n.y) + h.z * vabs(n.z);
  const V separation = vmin(dot(n, a), dot(n, b)) - support_box;
  // a core point inside the box gives no direction (w = 0): the bounds gap stands
  const V sat = vsel(w2 > splat(1e-24), separation, splat(-1e300));
  // a positive bound proves the core outside; otherwise the core may be inside,
  // where the penetration (geometry/distance.h) is at most the smallest half extent
  const V outside = vmax(bounds_gap, sat);
  return vsel(outside > splat(0.0), outside, -vmin(h.x, vmin(h.y, h.z)));
}

inline void box_lanes(const Vec3L& a, const Vec3L& d, V inv_len2, V radius, double threshold,
                      const ObstacleLanes& o, double* out) {
  for (int k = 0; k < o.boxes; k += kWidth) {
    const Vec3L rel = sub(a, load3(o.bx, o.by, o.bz, k));
    const Vec3L u0 = load3(o.u0x, o.u0y, o.u0z, k), u1 = load3(o.u1x, o.u1y, o.u1z, k),
                u2 = load3(o.u2x, o.u2y, o.u2z, k);
    // into the box frame (a rotation: |d| and inv_len2 are unchanged)
    const Vec3L la = {dot(u0, rel), dot(u1, rel), dot(u2, rel)};
    const Vec3L ld = {dot(u0, d), dot(u1, d), dot(u2, d)};
    const Vec3L h = load3(o.hx, o.hy, o.hz, k);
    // the gap of the segment's bounds (box frame) first: a block clear of the
    // threshold by it needs no more
    const V gx = axis_gap(la.x, la.x + ld.x, h.x), gy = axis_gap(la.y, la.y + ld.y, h.y),
            gz = axis_gap(la.z, la.z + ld.z, h.z);
    // overlapping bounds prove nothing: the core may be inside, at most the smallest half extent deep
    const V g2 = gx * gx + gy * gy + gz * gz;
    const V cheap = vsel(g2 > splat(0.0), vsqrt(g2), -vmin(h.x, vmin(h.y, h.z))) - radius;
    if (lowest(cheap) >= threshold) {
      store(out + k, cheap);
      continue;
    }
    store(out + k, box_bound(la, ld, inv_len2, h) - radius);
  }
}

// Nearest point of the solid cylinder (centre 0, unit axis w, half length hl, radius rc) to p.
inline Vec3L cylinder_nearest(const Vec3L& p, const Vec3L& w, V hl, V rc) {
  const V along = dot(p, w);
  const Vec3L radial = add_scaled(p, -along, w);
  const V rho2 = dot(radial, radial);
  const V shrink = vsel(rho2 > rc * rc, rc / vsqrt(vmax(rho2, splat(1e-300))), splat(1.0));
  const V z = clamp_sym(along, hl);
  return {z * w.x + shrink * radial.x, z * w.y + shrink * radial.y, z * w.z + shrink * radial.z};
}

inline void cylinder_lanes(const Vec3L& a0, const Vec3L& d, V len2, V inv_len2, V radius, double threshold,
                           const ObstacleLanes& o, double* out) {
  for (int k = 0; k < o.cylinders; k += kWidth) {
    const Vec3L a = sub(a0, load3(o.yx, o.yy, o.yz, k));  // centre at the origin
    const Vec3L w = load3(o.wx, o.wy, o.wz, k);
    const V hl = load(o.yh + k), rc = load(o.yr + k);
    // the capsule around the cylinder first: a block clear of the threshold by it needs no more
    const Vec3L axis_start = {-hl * w.x, -hl * w.y, -hl * w.z};
    const Vec3L axis = {splat(2.0) * hl * w.x, splat(2.0) * hl * w.y, splat(2.0) * hl * w.z};
    const V axis2 = splat(4.0) * hl * hl;
    const V inv_axis2 = vsel(axis2 > splat(1e-30), splat(1.0) / vmax(axis2, splat(1e-30)), splat(0.0));
    const V cheap = segment_gap(a, d, len2, inv_len2, axis_start, axis, axis2, inv_axis2) - rc - radius;
    if (lowest(cheap) >= threshold) {
      store(out + k, cheap);
      continue;
    }
    V t = clamp01(-dot(a, d) * inv_len2);
    Vec3L p = add_scaled(a, t, d);
    for (int i = 0; i < kProjections; ++i) {
      t = clamp01(dot(sub(cylinder_nearest(p, w, hl, rc), a), d) * inv_len2);
      p = add_scaled(a, t, d);
    }
    const Vec3L g = sub(p, cylinder_nearest(p, w, hl, rc));
    const V g2 = dot(g, g);
    const V inv_norm = splat(1.0) / vsqrt(vmax(g2, splat(1e-300)));
    const Vec3L n = {g.x * inv_norm, g.y * inv_norm, g.z * inv_norm};
    // support of the cylinder along n: its axis segment plus its disc
    const V nw = dot(n, w);
    const V support = hl * vabs(nw) + rc * vsqrt(vmax(splat(0.0), splat(1.0) - nw * nw));
    const Vec3L b = {a.x + d.x, a.y + d.y, a.z + d.z};
    const V separation = vmin(dot(n, a), dot(n, b)) - support;
    // as for boxes: inside, the core is at most min(radius, half length) deep
    const V outside = vsel(g2 > splat(1e-24), separation, splat(-1e300));
    store(out + k, vsel(outside > splat(0.0), outside, -vmin(hl, rc)) - radius);
  }
}

inline void row_impl(const KernelCapsule& c, const ObstacleLanes& o, double* out) {
  const Vec3L a = splat3(c.ax, c.ay, c.az);
  const Vec3L d = splat3(c.bx - c.ax, c.by - c.ay, c.bz - c.az);
  const V len2 = dot(d, d), inv_len2 = splat(c.inv_length2), radius = splat(c.radius);
  sphere_lanes(a, d, inv_len2, radius, o, out);
  out += o.spheres;
  capsule_lanes(a, d, len2, inv_len2, radius, o, out);
  out += o.capsules;
  box_lanes(a, d, inv_len2, radius, c.threshold, o, out);
  out += o.boxes;
  cylinder_lanes(a, d, len2, inv_len2, radius, c.threshold, o, out);
}

inline void pairs_impl(const PairLanes& p, double* out) {
  for (int k = 0; k < p.count; k += kWidth) {
    const Vec3L a1 = load3(p.pax, p.pay, p.paz, k), b1 = load3(p.pbx, p.pby, p.pbz, k);
    const Vec3L a2 = load3(p.qax, p.qay, p.qaz, k), b2 = load3(p.qbx, p.qby, p.qbz, k);
    const Vec3L d1 = sub(b1, a1), d2 = sub(b2, a2);
    const V l1 = dot(d1, d1), l2 = dot(d2, d2);
    const V tiny = splat(1e-30);
    const V inv1 = vsel(l1 > tiny, splat(1.0) / vmax(l1, tiny), splat(0.0));
    const V inv2 = vsel(l2 > tiny, splat(1.0) / vmax(l2, tiny), splat(0.0));
    store(out + k, segment_gap(a1, d1, l1, inv1, a2, d2, l2, inv2) - load(p.pr + k) - load(p.qr + k));
  }
}
