// The kernel bodies of arm_kernels.h, written once over a lane type. Included
// only by arm_kernels_<isa>.cpp, inside an anonymous namespace, after the
// file has defined what differs between instruction sets:
//   V                 the lane type (double, or a GCC vector of doubles)
//   kWidth            lanes in V
//   V splat(double); V vsqrt(V); bool all_of(mask); bool any_of(mask)
// (a mask is what comparing two V gives). The rest of the lane operations
// are the same for every lane type and are defined here.
// No standard-library template may be used here: in the SIMD files this code
// is compiled for another instruction set, and an instantiation shared with
// the rest of the program would break the one-definition rule.
// (No include guard: each kernel file includes it once.)

// Unaligned loads and stores of kWidth doubles (one instruction where V is a vector).
inline V load(const double* p) {
  V v;
  __builtin_memcpy(&v, p, sizeof(V));
  return v;
}
inline void store(double* p, V v) { __builtin_memcpy(p, &v, sizeof(V)); }
inline V vmin(V a, V b) { return a < b ? a : b; }
inline V vmax(V a, V b) { return a > b ? a : b; }
template <class Mask>
inline V vsel(Mask m, V if_true, V if_false) { return m ? if_true : if_false; }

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
inline V segment_gap2(const Vec3L& p1, const Vec3L& d1, V a, V inv_a, const Vec3L& p2,
                      const Vec3L& d2, V e, V inv_e) {
  const Vec3L r = sub(p1, p2);
  const V f = dot(d2, r), c = dot(d1, r), b = dot(d1, d2);
  const V denom = a * e - b * b;
  const V s0 = vsel(denom > splat(1e-14) * a * e, clamp01((b * f - c * e) / denom), splat(0.0));
  const V t = clamp01((b * s0 + f) * inv_e);
  const V s = clamp01((b * t - c) * inv_a);
  const Vec3L w = sub(add_scaled(p1, s, d1), add_scaled(p2, t, d2));
  return dot(w, w);  // squared
}

using Mask = decltype(V{} < V{});

// The robot's capsules of lanes [k, k + kWidth).
struct CapsuleBlock {
  Vec3L a, d;
  V len2, inv_len2, radius;
};
inline CapsuleBlock load_capsules(const CapsuleLanes& c, int k) {
  CapsuleBlock b;
  b.a = load3(c.ax, c.ay, c.az, k);
  b.d = sub(load3(c.bx, c.by, c.bz, k), b.a);
  b.len2 = dot(b.d, b.d);
  b.inv_len2 = load(c.inv_length2 + k);
  b.radius = load(c.radius + k);
  return b;
}

// Lanes proven at least loose_above by a squared core gap g2 (cores at least
// sqrt(g2) apart; `reach` = loose_above + the radii).
inline Mask clear_by_gap2(V g2, V reach) { return (reach <= splat(0.0)) | (g2 >= reach * reach); }

// Each row function writes one obstacle's row and returns whether a lane fell
// below req.stop_below.
inline bool below(V bound, const BoundRequest& req) { return any_of(bound < splat(req.stop_below)); }

// The row loop every obstacle type shares. A block culled by the bounds test,
// or one that tight(c, bound) proves entirely at least loose_above away (it
// returns false), stores loose_above; otherwise tight has set `bound`.
template <class Tight>
inline bool obstacle_row(const CapsuleLanes& caps, const BoundRequest& req, double* out, const bool* culled,
                         Tight tight) {
  bool stop = false;
  for (int k = 0; k < caps.count; k += kWidth) {
    V bound;
    if (culled[k / kLaneBlock] || !tight(load_capsules(caps, k), bound)) {
      store(out + k, splat(req.loose_above));
      stop = stop || req.loose_above < req.stop_below;
      continue;
    }
    store(out + k, bound);
    stop = stop || below(bound, req);
  }
  return stop;
}

inline bool sphere_row(const CapsuleLanes& caps, const Vec3L& centre, double r_obstacle,
                       const BoundRequest& req, double* out, const bool* culled) {
  return obstacle_row(caps, req, out, culled, [&](const CapsuleBlock& c, V& bound) {
    const V t = clamp01(dot(sub(centre, c.a), c.d) * c.inv_len2);
    const Vec3L w = sub(add_scaled(c.a, t, c.d), centre);
    const V g2 = dot(w, w);
    const V radii = c.radius + splat(r_obstacle);
    if (all_of(clear_by_gap2(g2, splat(req.loose_above) + radii))) return false;
    bound = vsqrt(g2) - radii;
    return true;
  });
}

inline bool capsule_row(const CapsuleLanes& caps, const Vec3L& e, const Vec3L& f, double r_obstacle,
                        double inv_e, const BoundRequest& req, double* out, const bool* culled) {
  const Vec3L d2 = sub(f, e);
  const V e2 = dot(d2, d2);
  return obstacle_row(caps, req, out, culled, [&](const CapsuleBlock& c, V& bound) {
    const V g2 = segment_gap2(c.a, c.d, c.len2, c.inv_len2, e, d2, e2, splat(inv_e));
    const V radii = c.radius + splat(r_obstacle);
    if (all_of(clear_by_gap2(g2, splat(req.loose_above) + radii))) return false;
    bound = vsqrt(g2) - radii;
    return true;
  });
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


// A box (centre, unit axes u, half extents h), broadcast.
struct BoxSplat {
  Vec3L centre, u0, u1, u2, h;
  double min_half;
};

inline bool box_row(const CapsuleLanes& caps, const BoxSplat& box, const BoundRequest& req, double* out, const bool* culled) {
  return obstacle_row(caps, req, out, culled, [&](const CapsuleBlock& c, V& bound) {
    const Vec3L rel = sub(c.a, box.centre);
    // into the box frame (a rotation: |d| and inv_len2 are unchanged)
    const Vec3L la = {dot(box.u0, rel), dot(box.u1, rel), dot(box.u2, rel)};
    const Vec3L ld = {dot(box.u0, c.d), dot(box.u1, c.d), dot(box.u2, c.d)};
    // the gap of the segment's bounds first: a block clear of loose_above by it needs no more;
    // overlapping bounds prove nothing (the core may be inside, at most min_half deep)
    const V gx = axis_gap(la.x, la.x + ld.x, box.h.x), gy = axis_gap(la.y, la.y + ld.y, box.h.y),
            gz = axis_gap(la.z, la.z + ld.z, box.h.z);
    const V g2 = gx * gx + gy * gy + gz * gz;
    const V reach = splat(req.loose_above) + c.radius;
    const Mask clear = ((reach > splat(0.0)) & (g2 >= reach * reach)) |
                       ((reach <= splat(0.0)) & ((g2 > splat(0.0)) | (splat(-box.min_half) >= reach)));
    if (all_of(clear)) return false;
    bound = box_bound(la, ld, c.inv_len2, box.h) - c.radius;
    return true;
  });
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

// A cylinder (centre, unit axis w, half length hl, radius rc), broadcast.
struct CylinderSplat {
  Vec3L centre, w, axis_start, axis;  // the core segment: axis_start + t axis
  double hl, rc, axis2, inv_axis2;
};

// The separating-axis bound of a core segment (from the centre: a, d) against the cylinder.
inline V cylinder_bound(const Vec3L& a, const Vec3L& d, V inv_len2, const Vec3L& w, V hl, V rc) {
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
  return vsel(outside > splat(0.0), outside, -vmin(hl, rc));
}

inline bool cylinder_row(const CapsuleLanes& caps, const CylinderSplat& cyl, const BoundRequest& req,
                         double* out, const bool* culled) {
  return obstacle_row(caps, req, out, culled, [&](const CapsuleBlock& c, V& bound) {
    // the capsule around the cylinder first (it contains the cylinder: a lower bound)
    const V g2 = segment_gap2(c.a, c.d, c.len2, c.inv_len2, cyl.axis_start, cyl.axis, splat(cyl.axis2),
                              splat(cyl.inv_axis2));
    const V radii = c.radius + splat(cyl.rc);
    if (all_of(clear_by_gap2(g2, splat(req.loose_above) + radii))) return false;
    bound =
        cylinder_bound(sub(c.a, cyl.centre), c.d, c.inv_len2, cyl.w, splat(cyl.hl), splat(cyl.rc)) - c.radius;
    return true;
  });
}

// Which groups obstacle i's bounds prove at least loose_above away. Without
// branches (they were mispredicted, a third of the kernel's time): the
// per-axis gaps max(below, above, 0) in a 4-double GCC vector (SSE2 or wider
// in every kernel file), summed as the branchy loop summed them; a zero gap
// adds +0.0, so gap2 is bit for bit the same. A padding group (lo +inf, hi
// -inf) has infinite gaps: culled.
typedef double Gap4 __attribute__((vector_size(4 * sizeof(double))));
inline void cull_groups(const ObstacleLanes& o, int i, int groups, const double* lo, const double* hi,
                        double loose_above, bool* culled) {
  const Gap4 obstacle_lo = {o.bounds[0][i], o.bounds[1][i], o.bounds[2][i], 0.0};
  const Gap4 obstacle_hi = {o.bounds[3][i], o.bounds[4][i], o.bounds[5][i], 0.0};
  const Gap4 zero = {0.0, 0.0, 0.0, 0.0};
  for (int g = 0; g < groups; ++g) {
    const Gap4 group_lo = {lo[3 * g], lo[3 * g + 1], lo[3 * g + 2], 0.0};
    const Gap4 group_hi = {hi[3 * g], hi[3 * g + 1], hi[3 * g + 2], 0.0};
    const Gap4 below = obstacle_lo - group_hi, above = group_lo - obstacle_hi;
    const Gap4 larger = below > above ? below : above;
    const Gap4 gap = larger > zero ? larger : zero;
    double gap2 = 0.0;
    gap2 += gap[0] * gap[0];
    gap2 += gap[1] * gap[1];
    gap2 += gap[2] * gap[2];
    culled[g] = loose_above > 0.0 ? gap2 >= loose_above * loose_above : gap2 > 0.0;
  }
}

inline int rows_impl(const CapsuleLanes& caps, const ObstacleLanes& o, const BoundRequest& req, int first,
                     double* out) {
  const int total = o.total();
  const int capsules_end = o.spheres + o.capsules, boxes_end = capsules_end + o.boxes;
  constexpr int kMaxGroups = 8;
  bool culled[kMaxGroups] = {};
  const int groups = caps.count / kLaneBlock;
  const bool grouped = o.bounds[0] != nullptr && caps.group_lo != nullptr && groups <= kMaxGroups &&
                       req.loose_above < 1e300;
  for (int i = first; i < total; ++i) {
    double* row = out + static_cast<long>(i) * caps.count;
    if (grouped) cull_groups(o, i, groups, caps.group_lo, caps.group_hi, req.loose_above, culled);
    bool stop;
    if (i < o.spheres) {
      stop = sphere_row(caps, splat3(o.sx[i], o.sy[i], o.sz[i]), o.sr[i], req, row, culled);
    } else if (i < capsules_end) {
      const int k = i - o.spheres;
      stop = capsule_row(caps, splat3(o.cex[k], o.cey[k], o.cez[k]), splat3(o.cfx[k], o.cfy[k], o.cfz[k]), o.cr[k],
                        o.cinv[k], req, row, culled);
    } else if (i < boxes_end) {
      const int k = i - capsules_end;
      BoxSplat b;
      b.centre = splat3(o.bx[k], o.by[k], o.bz[k]);
      b.u0 = splat3(o.u0x[k], o.u0y[k], o.u0z[k]);
      b.u1 = splat3(o.u1x[k], o.u1y[k], o.u1z[k]);
      b.u2 = splat3(o.u2x[k], o.u2y[k], o.u2z[k]);
      b.h = splat3(o.hx[k], o.hy[k], o.hz[k]);
      b.min_half = o.hx[k] < o.hy[k] ? (o.hx[k] < o.hz[k] ? o.hx[k] : o.hz[k]) : (o.hy[k] < o.hz[k] ? o.hy[k] : o.hz[k]);
      stop = box_row(caps, b, req, row, culled);
    } else {
      const int k = i - boxes_end;
      CylinderSplat c;
      const double hl = o.yh[k];
      c.centre = splat3(o.yx[k], o.yy[k], o.yz[k]);
      c.w = splat3(o.wx[k], o.wy[k], o.wz[k]);
      c.axis_start = splat3(o.yx[k] - hl * o.wx[k], o.yy[k] - hl * o.wy[k], o.yz[k] - hl * o.wz[k]);
      c.axis = splat3(2 * hl * o.wx[k], 2 * hl * o.wy[k], 2 * hl * o.wz[k]);
      c.hl = hl, c.rc = o.yr[k];
      c.axis2 = 4 * hl * hl;
      c.inv_axis2 = c.axis2 > 1e-30 ? 1.0 / c.axis2 : 0.0;
      stop = cylinder_row(caps, c, req, row, culled);
    }
    if (stop) return i + 1;
  }
  return total;
}

// sin and cos of kLaneBlock angles (|x| < 1e3 [rad]): the nearest quarter turn
// k by the 1.5 * 2^52 rounding trick, r = x - k pi/2 in two parts (the first
// exact in k), fdlibm's kernel polynomials on [-pi/4, pi/4], and the quadrant
// k mod 4 (as k - 4 round(k / 4) in {-2, ..., 2}) choosing and signing them.
inline void sincos_impl(const double* x, double* s, double* c) {
  const double kRound = 6755399441055744.0;
  for (int i = 0; i < kLaneBlock; i += kWidth) {
    const V xi = load(x + i);
    const V k = (xi * splat(0.636619772367581343076) + splat(kRound)) - splat(kRound);
    const V r = (xi - k * splat(1.57079632673412561417e+00)) - k * splat(6.07710050650619224932e-11);
    const V z = r * r;
    const V sr = r + r * z * (splat(-1.66666666666666324348e-01) + z * (splat(8.33333333332248946124e-03) +
                 z * (splat(-1.98412698298579493134e-04) + z * (splat(2.75573137070700676789e-06) +
                 z * (splat(-2.50507602534068634195e-08) + z * splat(1.58969099521155010221e-10))))));
    const V cr = splat(1.0) - splat(0.5) * z + z * z * (splat(4.16666666666666019037e-02) +
                 z * (splat(-1.38888888888741095749e-03) + z * (splat(2.48015872894767294178e-05) +
                 z * (splat(-2.75573143513906633035e-07) + z * (splat(2.08757232129817482790e-09) +
                 z * splat(-1.13596475577881948265e-11))))));
    const V quarter = k - splat(4.0) * ((k * splat(0.25) + splat(kRound)) - splat(kRound));
    const Mask odd = (quarter == splat(1.0)) | (quarter == splat(-1.0));
    const Mask sin_negative = (quarter == splat(2.0)) | (quarter == splat(-2.0)) | (quarter == splat(-1.0));
    const Mask cos_negative = (quarter == splat(2.0)) | (quarter == splat(-2.0)) | (quarter == splat(1.0));
    const V sv = vsel(odd, cr, sr), cv = vsel(odd, sr, cr);
    store(s + i, vsel(sin_negative, -sv, sv));
    store(c + i, vsel(cos_negative, -cv, cv));
  }
}

// This file's kernels, as pick_kernels hands them out.
inline Kernels kernels_here(const char* name) { return {rows_impl, sincos_impl, name, kWidth}; }
