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
  // v rotated by the unit quaternion q: v + 2 w (u x v) + 2 u x (u x v), u = q's vector part
  inline void rotate(const double *q, const double *v, double *out)
  {
    const double u[3] = {q[1], q[2], q[3]};
    double t[3], s[3];
    cross(u, v, t);
    for (int d = 0; d < 3; d++) t[d] *= 2.0;
    cross(u, t, s);
    for (int d = 0; d < 3; d++) out[d] = v[d] + q[0] * t[d] + s[d];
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
    const double t2 = s2 / (aw * aw);
    double scale;
    if (t2 < 9e-4)
      scale = 2.0 / aw *
          (1.0 - t2 * (1.0 / 3.0 - t2 * (1.0 / 5.0 - t2 * (1.0 / 7.0 - t2 * (1.0 / 9.0 - t2 / 11.0)))));
    else
      scale = 2.0 * atan2(sqrt(s2), aw) / sqrt(s2);
    for (int d = 0; d < 3; d++) theta[d] = sign * scale * v[d];
  }
  // beta(theta) of J^-1; its series below 1e-3 rad (error < 1e-17)
  inline double beta(double theta)
  {
    if (theta < 1e-3) {
      const double t2 = theta * theta;
      return 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
    }
    return 1.0 / (theta * theta) - (1.0 + cos(theta)) / (2.0 * theta * sin(theta));
  }

  // --- the bond

  // the constants of a bond between spheres of radii ra, rb (section radius lambda min(ra, rb))
  struct Section {
    double R, A, I, J;
    Section(double lambda, double ra, double rb)
    {
      R = lambda * (ra < rb ? ra : rb);
      A = MathConst::MY_PI * R * R;
      I = 0.25 * A * R * R;
      J = 2.0 * I;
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

  // Loads of the bond between a at xa (orientation qa, radius ra) and b, made with the
  // reference separation d0 = x_b - x_a of length l0 when both were unrotated; kn, ks per area,
  // lambda the bond-radius multiplier.
  inline void bond(const double *xa, const double *xb, const double *qa, const double *qb,
                   double ra, double rb, const double *d0, double l0, double kn, double ks,
                   double lambda, Loads &out)
  {
    const Section s(lambda, ra, rb);
    const double Kn = kn * s.A, Ks = ks * s.A, Kb = kn * s.I, Kt = ks * s.J;
    const double n0[3] = {d0[0] / l0, d0[1] / l0, d0[2] / l0};
    const double half_gap = 0.5 * (l0 - ra - rb);
    const double La = ra + half_gap, Lb = rb + half_gap;

    const double d[3] = {xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
    const double l = sqrt(dot(d, d));
    const double n[3] = {d[0] / l, d[1] / l, d[2] / l};

    // normal
    const double stretch = l - l0;
    const double fn = Kn * stretch;

    // shear: u_s = -(w - (n.w) n)
    double aa[3], ab[3];
    rotate(qa, n0, aa);
    rotate(qb, n0, ab);
    const double w[3] = {La * aa[0] + Lb * ab[0], La * aa[1] + Lb * ab[1],
                         La * aa[2] + Lb * ab[2]};
    const double nw = dot(n, w);
    const double us[3] = {nw * n[0] - w[0], nw * n[1] - w[1], nw * n[2] - w[2]};

    // rotation: Theta, its twist and bending, the moment M
    double theta[3];
    relative_rotation(qa, qb, theta);
    const double tt = dot(theta, n);
    const double tb[3] = {theta[0] - tt * n[0], theta[1] - tt * n[1], theta[2] - tt * n[2]};
    const double m[3] = {Kb * tb[0] + Kt * tt * n[0], Kb * tb[1] + Kt * tt * n[1],
                         Kb * tb[2] + Kt * tt * n[2]};

    const double shear_scale = Ks * nw / l, coupling = (Kt - Kb) * tt / l;
    for (int k = 0; k < 3; k++) out.fb[k] = -fn * n[k] - shear_scale * us[k] - coupling * tb[k];

    // torques: the shear force's at the material points, then the moment's through J^-1
    double sa[3], sb[3], tm[3], ttm[3];
    cross(aa, us, sa);
    cross(ab, us, sb);
    cross(theta, m, tm);
    cross(theta, tm, ttm);
    const double b = beta(sqrt(dot(theta, theta)));
    for (int k = 0; k < 3; k++) {
      out.ta[k] = Ks * La * sa[k] + m[k] - 0.5 * tm[k] + b * ttm[k];
      out.tb[k] = Ks * Lb * sb[k] - m[k] - 0.5 * tm[k] - b * ttm[k];
    }

    const double us2 = dot(us, us), tb2 = dot(tb, tb);
    out.energy = 0.5 * (Kn * stretch * stretch + Ks * us2 + Kb * tb2 + Kt * tt * tt);
    out.normal = fn;
    out.stretch = stretch;
    out.shear = Ks * sqrt(us2);
    out.bending = Kb * sqrt(tb2);
    out.twist = Kt * fabs(tt);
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
    const double bend = moment * f.bending * s.R / s.I;
    sigma = f.normal / s.A + bend;
    sigma_min = f.normal / s.A - bend;
    tau = f.shear / s.A + moment * f.twist * s.R / s.J;
  }

  // how the bond breaks under its loads, if it does: of the limits it reaches, the one it
  // exceeds by the largest factor
  inline int break_kind(const Loads &f, const Section &s, const Strength &c)
  {
    double sigma, sigma_min, tau;
    peripheral(f, s, c.moment, sigma, sigma_min, tau);
    const double shear_limit =
        c.tan_friction < 0.0 ? c.cohesion : c.cohesion - f.normal / s.A * c.tan_friction;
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
    if (c.compression > 0.0 && -sigma_min >= c.compression && -sigma_min / c.compression > worst)
      kind = COMPRESSION;
    return kind;
  }

  // --- the frictional contact

  // A linear spring along the centre line, F_n = K_c overlap, repulsion only, and a tangential
  // spring K_t of displacement xi at the contact point (the middle of the overlap), limited by
  // Coulomb's mu F_n (it slips beyond): xi follows the relative tangential velocity of the two
  // surfaces there, turned into the contact's current plane as it goes (keeping its length).
  struct ContactLoads {
    double fb[3], ta[3], tb[3];    // force on b (-fb on a), torques on a and b
    double energy;                 // the two springs' energy
    double slip;                   // the energy the slip dissipated in this increment
  };

  // The contact of a at xa (velocity va, angular velocity wa, radius ra) and b, overlapping:
  // with `increment`, xi (the tangential spring's displacement, 3 values) first moves by the
  // surfaces' relative tangential motion over dt (not in a run's set-up, which recomputes the
  // forces of a step already taken).
  inline void contact(const double *xa, const double *xb, const double *va, const double *vb,
                      const double *wa, const double *wb, double ra, double rb, double Kc,
                      double Kt, double mu, double dt, bool increment, double *xi,
                      ContactLoads &out)
  {
    const double d[3] = {xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
    const double r = sqrt(dot(d, d));
    const double n[3] = {d[0] / r, d[1] / r, d[2] / r};
    const double overlap = ra + rb - r;
    const double la = ra - 0.5 * overlap, lb = rb - 0.5 * overlap;
    const double ca[3] = {la * n[0], la * n[1], la * n[2]};
    const double cb[3] = {-lb * n[0], -lb * n[1], -lb * n[2]};
    if (increment) {
      double spin_a[3], spin_b[3];
      cross(wa, ca, spin_a);
      cross(wb, cb, spin_b);
      double v[3];
      for (int k = 0; k < 3; k++) v[k] = vb[k] + spin_b[k] - va[k] - spin_a[k];
      const double vn = dot(v, n);
      const double before = sqrt(dot(xi, xi)), xn = dot(xi, n);
      for (int k = 0; k < 3; k++) xi[k] -= xn * n[k];
      const double after = sqrt(dot(xi, xi));
      const double keep = after > 0.0 ? before / after : 0.0;
      for (int k = 0; k < 3; k++) xi[k] = keep * xi[k] + (v[k] - vn * n[k]) * dt;
    }
    const double fn = Kc * overlap;
    double ft[3] = {-Kt * xi[0], -Kt * xi[1], -Kt * xi[2]};
    const double ft_len = sqrt(dot(ft, ft)), limit = mu * fn;
    out.slip = 0.0;
    if (ft_len > limit) {
      const double scale = limit / ft_len;
      const double xi2 = dot(xi, xi);
      for (int k = 0; k < 3; k++) {
        ft[k] *= scale;
        xi[k] *= scale;
      }
      out.slip = 0.5 * Kt * (xi2 - dot(xi, xi));
    }
    double fa[3];
    for (int k = 0; k < 3; k++) {
      out.fb[k] = fn * n[k] + ft[k];
      fa[k] = -out.fb[k];
    }
    cross(ca, fa, out.ta);
    cross(cb, out.fb, out.tb);
    out.energy = 0.5 * (Kc * overlap * overlap + Kt * dot(xi, xi));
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
    if (increment) {
      double spin[3];
      cross(w, c, spin);
      const double vc[3] = {v[0] + spin[0], v[1] + spin[1], v[2] + spin[2]};
      const double ve = dot(vc, e);
      for (int k = 0; k < 3; k++) xi[k] += (vc[k] - ve * e[k]) * dt;
    }
    const double fn = Kw * overlap;
    double ft[3] = {-Kt * xi[0], -Kt * xi[1], -Kt * xi[2]};
    const double ft_len = sqrt(dot(ft, ft)), limit = mu * fn;
    slip = 0.0;
    if (ft_len > limit) {
      const double scale = limit / ft_len, xi2 = dot(xi, xi);
      for (int k = 0; k < 3; k++) {
        ft[k] *= scale;
        xi[k] *= scale;
      }
      slip = 0.5 * Kt * (xi2 - dot(xi, xi));
    }
    for (int k = 0; k < 3; k++) f[k] = fn * e[k] + ft[k];
    cross(c, ft, t);
    energy = 0.5 * (Kw * overlap * overlap + Kt * dot(xi, xi));
  }

}    // namespace BondgranParallelLaw
}    // namespace LAMMPS_NS

#endif
