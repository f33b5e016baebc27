/* bondgran: the laws of the second model, for rock and concrete: rotating spheres joined by
   parallel bonds that carry normal and shear force and bending and twisting moment, frictional
   contacts and platens. The bond (bond_style bondgran/parallel), the contact (pair_style
   bondgran/friction) and the platen (fix wall/bondgran with friction) call it. See doc/model.md.

   The bond is PFC's linear parallel bond (Potyondy & Cundall 2004: a cement disc of radius
   R = lambda * min(r_a, r_b) between the spheres, A = pi R^2, I = pi R^4 / 4, J = pi R^4 / 2,
   stiffnesses per area k_n, k_s), written as a total law: its loads follow from the two spheres'
   positions and orientations now and when the bond was made, through the potential

     U = 1/2 K_n (l - l0)^2 + 1/2 K_s |u_s|^2 + 1/2 K_b |theta_b|^2 + 1/2 K_t theta_t^2,
     K_n = k_n A, K_s = k_s A, K_b = k_n I, K_t = k_s J.

   The bond joins two material points at the middle of the gap the spheres had, L_a and L_b from
   their centres along the bond's direction n0 then (L_a + L_b = l0): p_a = x_a + L_a R_a n0 and
   p_b = x_b - L_b R_b n0, R_a and R_b the spheres' rotations since (identity when the bond was
   made). With d = x_b - x_a, l = |d|, n = d / l and w = L_a R_a n0 + L_b R_b n0:
     - l - l0 is the normal stretch;
     - u_s = -(w - (n.w) n), the tangential part of p_b - p_a, is the shear displacement;
     - Theta, the rotation vector of R_b R_a^T, is the relative rotation: theta_t = Theta.n its
       twist, theta_b = Theta - theta_t n its bending.
   At small deformations these are PFC's incremental measures (u_s the relative displacement of
   the contact point, Theta the relative rotation); a rigid motion of the pair changes none of
   them (objective), and the forces and torques are the exact derivatives of U (as written below),
   so that the pair conserves energy, linear and angular momentum.

     F_b = -K_n (l - l0) n - K_s (n.w) / l u_s - (K_t - K_b) theta_t / l theta_b,   F_a = -F_b
     T_a = K_s L_a (R_a n0) x u_s + J^-1(Theta) M,   T_b = K_s L_b (R_b n0) x u_s - J^-T(Theta) M
     M = K_b theta_b + K_t theta_t n  (the bending and twisting moment),
     J^-1(Theta) = 1 - [Theta]/2 + beta(|Theta|) [Theta]^2,
     beta = 1/theta^2 - (1 + cos theta) / (2 theta sin theta)   ([v] w = v x w)

   (J^-1 is SO(3)'s inverse left Jacobian: d Theta = J^-1 d phi_b for a rotation d phi_b of b,
   -J^-T d phi_a for one of a.) The bond breaks on the stresses at its periphery:
     sigma = F_n / A + beta_m |M_b| R / I   (tension positive; F_n = K_n (l - l0))
     tau   = |F_s| / A + beta_m |M_t| R / J (F_s = K_s u_s, M_b = K_b theta_b, M_t = K_t theta_t)
   with beta_m PFC's moment-contribution factor: in tension at sigma >= sigma_t; in shear at
   tau >= tau_c (the peripheral-stress law, PFC 4's) or at tau >= c - (F_n / A) tan phi
   (Mohr-Coulomb, PFC 5's: cohesion c = tau_c, friction angle phi, the tension cut-off
   sigma_t); in compression, if asked, at F_n / A - beta_m |M_b| R / I <= -sigma_c. */

#ifndef LMP_BONDGRAN_LAW_PARALLEL_H
#define LMP_BONDGRAN_LAW_PARALLEL_H

#include "math_const.h"

#include <cmath>

namespace LAMMPS_NS {
namespace BondgranParallelLaw {

  // --- small vector and quaternion algebra (quaternions w, x, y, z; unit, rotating body to lab)

  inline double dot(const double *a, const double *b)
  {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  }
  inline void cross(const double *a, const double *b, double *c)
  {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
  }
  // the rotation vector of the rotation q_b q_a^-1 (shortest: angle in [0, pi])
  inline void relative_rotation(const double *qa, const double *qb, double *theta)
  {
    // q = q_b * conj(q_a)
    const double w = qb[0] * qa[0] + qb[1] * qa[1] + qb[2] * qa[2] + qb[3] * qa[3];
    double v[3] = {-qb[0] * qa[1] + qa[0] * qb[1] - (qb[2] * qa[3] - qb[3] * qa[2]),
                   -qb[0] * qa[2] + qa[0] * qb[2] - (qb[3] * qa[1] - qb[1] * qa[3]),
                   -qb[0] * qa[3] + qa[0] * qb[3] - (qb[1] * qa[2] - qb[2] * qa[1])};
    const double sign = w < 0.0 ? -1.0 : 1.0;    // q and -q are one rotation
    const double aw = sign * w, s2 = dot(v, v);
    // |Theta| = 2 atan2(s, |w|), s = |v|; Theta = |Theta| v / s. For the small rotations of
    // intact bonds (t = s / |w| < 0.03, 3.4 degrees) atan(t) / t by its series, to round-off
    const double inv_w = 1.0 / aw, t2 = s2 * inv_w * inv_w;
    double scale;
    if (t2 < 9e-4)
      scale = 2.0 * inv_w *
          (1.0 - t2 * (1.0 / 3.0 - t2 * (1.0 / 5.0 - t2 * (1.0 / 7.0 - t2 * (1.0 / 9.0 - t2 / 11.0)))));
    else
      scale = 2.0 * atan2(sqrt(s2), aw) / sqrt(s2);
    scale *= sign;
    for (int d = 0; d < 3; d++) theta[d] = scale * v[d];
  }
  // beta of J^-1 at theta^2 = t2; its series below 1e-3 rad (error < 1e-17)
  inline double beta(double t2)
  {
    if (t2 < 1e-6) return 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
    const double theta = sqrt(t2);
    return 1.0 / t2 - (1.0 + cos(theta)) / (2.0 * theta * sin(theta));
  }

  // --- the bond

  // the rows of the rotation matrix of the unit quaternion q (w, x, y, z)
  inline void matrix(const double *q, double *m)
  {
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    m[0] = 1.0 - 2.0 * (y * y + z * z);
    m[1] = 2.0 * (x * y - w * z);
    m[2] = 2.0 * (x * z + w * y);
    m[3] = 2.0 * (x * y + w * z);
    m[4] = 1.0 - 2.0 * (x * x + z * z);
    m[5] = 2.0 * (y * z - w * x);
    m[6] = 2.0 * (x * z - w * y);
    m[7] = 2.0 * (y * z + w * x);
    m[8] = 1.0 - 2.0 * (x * x + y * y);
  }

  // the constants of a bond's section between spheres of radii ra, rb (radius lambda min(ra,
  // rb)), and the factors of its peripheral stresses
  struct Section {
    double R, A, I, J;
    double per_area, per_bend, per_twist;    // 1 / A, R / I, R / J
    Section(double lambda, double ra, double rb)
    {
      R = lambda * (ra < rb ? ra : rb);
      A = MathConst::MY_PI * R * R;
      I = 0.25 * A * R * R;
      J = 2.0 * I;
      const double inv_R = 1.0 / R;    // one division for the three factors
      per_area = inv_R * inv_R * (1.0 / MathConst::MY_PI);
      per_bend = 4.0 * per_area * inv_R;
      per_twist = 2.0 * per_area * inv_R;
    }
  };

  // what a bond keeps of its making: the direction n0 and the length l0 of the separation from
  // a to b, d0, when both were unrotated, and the levers from the centres to its material points
  struct Rest {
    double n0[3], l0, La, Lb;
    Rest(const double *d0, double ra, double rb)
    {
      l0 = sqrt(dot(d0, d0));
      const double inv = 1.0 / l0;
      for (int k = 0; k < 3; k++) n0[k] = d0[k] * inv;
      const double half_gap = 0.5 * (l0 - ra - rb);
      La = ra + half_gap;
      Lb = rb + half_gap;
    }
  };

  // its springs, K_n = k_n A, K_s = k_s A, K_b = k_n I, K_t = k_s J
  struct Springs {
    double Kn, Ks, Kb, Kt;
    Springs(const Section &s, double kn, double ks) :
        Kn(kn * s.A), Ks(ks * s.A), Kb(kn * s.I), Kt(ks * s.J)
    {
    }
  };

  // the bond's loads and energy
  struct Loads {
    double fb[3], ta[3], tb[3];    // force on b (-fb on a), torques on a and b
    double energy;
    double normal;                 // F_n = K_n (l - l0), > 0 in tension
    double stretch;                // l - l0
    double shear, bending, twist;  // |F_s|, |M_b|, |M_t|
  };

  // Loads of the bond between a at xa (orientation qa, its rotation matrix Ma) and b (inlined
  // into the force loop: the loads stay in registers)
  inline __attribute__((always_inline)) void bond(const double *xa, const double *xb, const double *qa, const double *qb,
                   const double *Ma, const double *Mb, const Rest &rest, const Springs &k,
                   Loads &out)
  {
    const double d[3] = {xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
    const double l = sqrt(dot(d, d)), inv_l = 1.0 / l;
    const double n[3] = {d[0] * inv_l, d[1] * inv_l, d[2] * inv_l};

    // normal
    const double stretch = l - rest.l0;
    const double fn = k.Kn * stretch;

    // shear: u_s = -(w - (n.w) n), w = La Ra n0 + Lb Rb n0
    const double *n0 = rest.n0;
    double aa[3], ab[3], w[3];
    for (int r = 0; r < 3; r++) {
      aa[r] = Ma[3 * r] * n0[0] + Ma[3 * r + 1] * n0[1] + Ma[3 * r + 2] * n0[2];
      ab[r] = Mb[3 * r] * n0[0] + Mb[3 * r + 1] * n0[1] + Mb[3 * r + 2] * n0[2];
      w[r] = rest.La * aa[r] + rest.Lb * ab[r];
    }
    const double nw = dot(n, w);
    const double us[3] = {nw * n[0] - w[0], nw * n[1] - w[1], nw * n[2] - w[2]};

    // rotation: Theta, its twist and bending, the moment M
    double theta[3];
    relative_rotation(qa, qb, theta);
    const double tt = dot(theta, n);
    const double tb[3] = {theta[0] - tt * n[0], theta[1] - tt * n[1], theta[2] - tt * n[2]};
    const double m[3] = {k.Kb * tb[0] + k.Kt * tt * n[0], k.Kb * tb[1] + k.Kt * tt * n[1],
                         k.Kb * tb[2] + k.Kt * tt * n[2]};

    const double shear_scale = k.Ks * nw * inv_l, coupling = (k.Kt - k.Kb) * tt * inv_l;
    for (int c = 0; c < 3; c++) out.fb[c] = -fn * n[c] - shear_scale * us[c] - coupling * tb[c];

    // torques: the shear force's at the material points, then the moment's through J^-1
    double sa[3], sb[3], tm[3], ttm[3];
    cross(aa, us, sa);
    cross(ab, us, sb);
    cross(theta, m, tm);
    cross(theta, tm, ttm);
    const double b = beta(dot(theta, theta));
    const double ka = k.Ks * rest.La, kb = k.Ks * rest.Lb;
    for (int c = 0; c < 3; c++) {
      out.ta[c] = ka * sa[c] + m[c] - 0.5 * tm[c] + b * ttm[c];
      out.tb[c] = kb * sb[c] - m[c] - 0.5 * tm[c] - b * ttm[c];
    }

    const double us2 = dot(us, us), tb2 = dot(tb, tb);
    out.energy = 0.5 * (k.Kn * stretch * stretch + k.Ks * us2 + k.Kb * tb2 + k.Kt * tt * tt);
    out.normal = fn;
    out.stretch = stretch;
    out.shear = k.Ks * sqrt(us2);
    out.bending = k.Kb * sqrt(tb2);
    out.twist = k.Kt * fabs(tt);
  }

  // the same from the reference separation d0 and the spheres' radii (kn, ks per area, lambda
  // the bond-radius multiplier)
  inline void bond(const double *xa, const double *xb, const double *qa, const double *qb,
                   double ra, double rb, const double *d0, double kn, double ks, double lambda,
                   Loads &out)
  {
    double Ma[9], Mb[9];
    matrix(qa, Ma);
    matrix(qb, Mb);
    bond(xa, xb, qa, qb, Ma, Mb, Rest(d0, ra, rb), Springs(Section(lambda, ra, rb), kn, ks), out);
  }

  // --- the break test

  enum BreakKind { INTACT = 0, TENSION = 1, COMPRESSION = 2, SHEAR = 3 };

  struct Strength {
    double tension;        // sigma_t
    double cohesion;       // tau_c (peripheral-stress law) or c (Mohr-Coulomb)
    double tan_friction;   // tan phi; < 0: the peripheral-stress law
    double compression;    // sigma_c; <= 0: no break in compression
    double moment;         // beta_m, the moment-contribution factor
  };

  // the peripheral stresses of the loads on the section: sigma (tension positive), the least
  // normal stress, tau
  inline void peripheral(const Loads &f, const Section &s, double moment, double &sigma,
                         double &sigma_min, double &tau)
  {
    const double normal = f.normal * s.per_area, bend = moment * f.bending * s.per_bend;
    sigma = normal + bend;
    sigma_min = normal - bend;
    tau = f.shear * s.per_area + moment * f.twist * s.per_twist;
  }

  // how the bond breaks under its loads, if it does: of the limits it reaches, the one it
  // exceeds by the largest factor
  inline int break_kind(const Loads &f, const Section &s, const Strength &c)
  {
    double sigma, sigma_min, tau;
    peripheral(f, s, c.moment, sigma, sigma_min, tau);
    const double shear_limit =
        c.tan_friction < 0.0 ? c.cohesion : c.cohesion - f.normal * s.per_area * c.tan_friction;
    const bool in_compression = c.compression > 0.0 && -sigma_min >= c.compression;
    if (sigma < c.tension && tau < shear_limit && !in_compression) return INTACT;
    int kind = INTACT;
    double worst = 1.0;
    if (sigma >= c.tension && sigma / c.tension >= worst) {
      kind = TENSION;
      worst = sigma / c.tension;
    }
    if (tau >= shear_limit && (shear_limit <= 0.0 || tau / shear_limit >= worst)) {
      kind = SHEAR;
      worst = shear_limit > 0.0 ? tau / shear_limit : INFINITY;
    }
    if (in_compression && -sigma_min / c.compression > worst) kind = COMPRESSION;
    return kind;
  }

  // --- the frictional contact

  // The energy a tangential spring K_t dissipates in one increment: the work the surfaces did on
  // it, by the trapezoid rule of the forces before and after (what the energy ledger's platen
  // work and velocity Verlet count), less the change of its energy. xi0: the spring before the
  // increment (turned into the current plane), trial: xi0 plus the surfaces' motion, now: the
  // spring after Coulomb's limit. 0 while it sticks (now = trial), and 0 at mu = 0 (no force).
  inline double slip_loss(const double *xi0, const double *trial, const double *now, double Kt)
  {
    double work = 0.0;
    for (int k = 0; k < 3; k++) work += (xi0[k] + now[k]) * (trial[k] - xi0[k]);
    return 0.5 * Kt * (work + dot(xi0, xi0) - dot(now, now));
  }

  // The tangential spring K_t of displacement xi (moved from xi0 in this increment) under
  // Coulomb's limit mu fn: its force ft, and xi scaled back onto the limit where the force would
  // exceed it. Returns the energy the slip dissipated (slip_loss), 0 while it sticks.
  inline double coulomb(const double *xi0, double *xi, double Kt, double mu, double fn,
                        double *ft)
  {
    for (int k = 0; k < 3; k++) ft[k] = -Kt * xi[k];
    const double ft_len = sqrt(dot(ft, ft)), limit = mu * fn;
    if (!(ft_len > limit)) return 0.0;
    const double scale = limit / ft_len;
    const double trial[3] = {xi[0], xi[1], xi[2]};
    for (int k = 0; k < 3; k++) {
      ft[k] *= scale;
      xi[k] *= scale;
    }
    return slip_loss(xi0, trial, xi, Kt);
  }

  // A spring's displacement s carried over an increment: turned into the contact's current plane
  // (normal n) keeping its length (into s0, the spring before the increment), then moved by the
  // tangential part of the rate v over dt. The tangential and the rolling springs share it.
  inline void advance_in_plane(double *s, const double *v, const double *n, double dt,
                               double *s0)
  {
    const double vn = dot(v, n);
    const double before = sqrt(dot(s, s)), sn = dot(s, n);
    for (int k = 0; k < 3; k++) s0[k] = s[k] - sn * n[k];
    const double after = sqrt(dot(s0, s0));
    const double keep = after > 0.0 ? before / after : 0.0;
    for (int k = 0; k < 3; k++) {
      s0[k] *= keep;
      s[k] = s0[k] + (v[k] - vn * n[k]) * dt;
    }
  }

  // A linear spring along the centre line, F_n = K_c (overlap - rest), repulsion only, and a
  // tangential spring K_t of displacement xi at the contact point (the middle of the overlap),
  // limited by Coulomb's mu F_n (it slips beyond): xi follows the relative tangential velocity
  // of the two surfaces there, turned into the contact's current plane as it goes (keeping its
  // length).
  struct ContactLoads {
    double fb[3], ta[3], tb[3];    // force on b (-fb on a), torques on a and b
    double n[3], fn;               // the unit normal from a to b and the normal force
    double energy;                 // the two springs' energy
    double slip;                   // the energy the slip dissipated in this increment
  };

  // The contact of a at xa (velocity va, angular velocity wa, radius ra) and b, overlapping by
  // more than `rest` (for a pair a bond joined, the overlap it had when the bond was made, so
  // that its contact is free of stress where the bond was and a break leaves no sudden push; 0
  // for others): with `increment`, xi (the tangential spring's displacement, 3 values) first
  // moves by the surfaces' relative tangential motion over dt (not in a run's set-up, which
  // recomputes the forces of a step already taken).
  inline void contact(const double *xa, const double *xb, const double *va, const double *vb,
                      const double *wa, const double *wb, double ra, double rb, double rest,
                      double Kc, double Kt, double mu, double dt, bool increment, double *xi,
                      ContactLoads &out)
  {
    const double d[3] = {xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
    const double r = sqrt(dot(d, d));
    const double n[3] = {d[0] / r, d[1] / r, d[2] / r};
    const double overlap = ra + rb - r;
    const double la = ra - 0.5 * overlap, lb = rb - 0.5 * overlap;
    const double ca[3] = {la * n[0], la * n[1], la * n[2]};
    const double cb[3] = {-lb * n[0], -lb * n[1], -lb * n[2]};
    double xi0[3] = {xi[0], xi[1], xi[2]};
    if (increment) {
      double spin_a[3], spin_b[3];
      cross(wa, ca, spin_a);
      cross(wb, cb, spin_b);
      double v[3];
      for (int k = 0; k < 3; k++) v[k] = vb[k] + spin_b[k] - va[k] - spin_a[k];
      advance_in_plane(xi, v, n, dt, xi0);
    }
    const double squeeze = overlap - rest;
    const double fn = Kc * squeeze;
    for (int k = 0; k < 3; k++) out.n[k] = n[k];
    out.fn = fn;
    double ft[3];
    out.slip = coulomb(xi0, xi, Kt, mu, fn, ft);
    double fa[3];
    for (int k = 0; k < 3; k++) {
      out.fb[k] = fn * n[k] + ft[k];
      fa[k] = -out.fb[k];
    }
    cross(ca, fa, out.ta);
    cross(cb, out.fb, out.tb);
    out.energy = 0.5 * (Kc * squeeze * squeeze + Kt * dot(xi, xi));
  }

  // Rolling resistance of a contact (elastic-plastic, Iwashita & Oda 1998, Ai et al. 2011's
  // type C without its dashpot): a rotational spring K_r of the relative rolling rotation theta
  // of b against a (the tangential part of w_b - w_a integrated over time, turned into the
  // contact's current plane as it goes, keeping its length; twisting is free), its moment
  // limited by `limit` (mu_r R* F_n): -K_r theta on b, the opposite on a. It stands in for the
  // grains' interlocking that spheres lack (Estrada et al. 2011: rolling resistance plays the
  // part of angularity). n: the unit normal from a to b; with `increment` theta first moves by
  // the relative rotation over dt. Returns the energy the moment's slip dissipated.
  inline double rolling(const double *n, const double *wa, const double *wb, double Kr,
                        double limit, double dt, bool increment, double *theta, double *ma,
                        double *mb, double &energy)
  {
    double theta0[3] = {theta[0], theta[1], theta[2]};
    if (increment) {
      const double dw[3] = {wb[0] - wa[0], wb[1] - wa[1], wb[2] - wa[2]};
      advance_in_plane(theta, dw, n, dt, theta0);
    }
    const double slip = coulomb(theta0, theta, Kr, limit, 1.0, mb);
    for (int k = 0; k < 3; k++) ma[k] = -mb[k];
    energy = 0.5 * Kr * dot(theta, theta);
    return slip;
  }

  // the overlap of two spheres of radii ra, rb at their reference positions (0 if apart)
  inline double rest_overlap(const double *ref_a, const double *ref_b, double ra, double rb)
  {
    const double d[3] = {ref_b[0] - ref_a[0], ref_b[1] - ref_a[1], ref_b[2] - ref_a[2]};
    const double overlap = ra + rb - sqrt(dot(d, d));
    return overlap > 0.0 ? overlap : 0.0;
  }

  // --- the frictional platen

  // A sphere of radius r touching a fixed plane (inward normal e, the sphere overlapping it by
  // `overlap`): the normal spring K_w overlap along e and a tangential spring K_t of displacement
  // xi (in the plane) at the contact point, limited by mu times the normal force; xi follows
  // the sphere's surface velocity there (the plane moves only along e), except in a run's
  // set-up. Returns the force on the sphere (f) and its torque (t).
  inline void platen(const double *v, const double *w, double r, const double *e, double overlap,
                     double Kw, double Kt, double mu, double dt, bool increment, double *xi,
                     double *f, double *t, double &energy, double &slip)
  {
    const double lever = r - 0.5 * overlap;
    const double c[3] = {-lever * e[0], -lever * e[1], -lever * e[2]};
    const double xi0[3] = {xi[0], xi[1], xi[2]};
    if (increment) {
      double spin[3];
      cross(w, c, spin);
      const double vc[3] = {v[0] + spin[0], v[1] + spin[1], v[2] + spin[2]};
      const double ve = dot(vc, e);
      for (int k = 0; k < 3; k++) xi[k] += (vc[k] - ve * e[k]) * dt;
    }
    const double fn = Kw * overlap;
    double ft[3];
    slip = coulomb(xi0, xi, Kt, mu, fn, ft);
    for (int k = 0; k < 3; k++) f[k] = fn * e[k] + ft[k];
    cross(c, ft, t);
    energy = 0.5 * (Kw * overlap * overlap + Kt * dot(xi, xi));
  }

}    // namespace BondgranParallelLaw
}    // namespace LAMMPS_NS

#endif
