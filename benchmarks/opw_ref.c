/* C reference of solver 17's kernel (er_dvlp/_kernels/opw.py) for `bench.py simd`.
 *
 * Written here from the OPW closed form as that kernel computes it (the same geometry
 * array P, the same steps, the same warning rules), to time what a compiler makes of
 * the same math. Not part of the SDK: a yardstick.
 *
 *   opw_plain(n, T, P, q, w)  one target after another, with branches, any axes
 *                              (built with gcc -O3 -march=native)
 *   opw_simd(n, T, P, q, w)   the same math over blocks of OPW_B targets as
 *                              structure-of-arrays, branch-free selects, so that gcc
 *                              vectorises over targets (built with -O3 -march=native
 *                              -ffast-math);
 *                              specialised to the KR 125/2's layout (axis 1 about z,
 *                              axes 2 and 3 about y, ZYZ wrist, finite ranges, joint 5
 *                              plain): returns -1 for any other P, else 0.
 *
 * T (n, 4, 4) base -> TIP, C order; P the kernel's parameter array (NP = 126);
 * q (n, 8, 6) joint values [rad]; w (n, 8) warnings 0 OK, 1 Unreach, 2 Singular,
 * 3 SWE Exceed. Build one of the two with -DOPW_PLAIN, the other without.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#define P_AINV 0
#define P_CTIP 12
#define P_K 15
#define P_P2 33
#define P_L2V 35
#define P_L3V 37
#define P_L2 39
#define P_L3 40
#define P_E0 41
#define P_DELTA 43
#define P_ALPHA 44
#define P_B 45
#define P_S2 46
#define P_S3 47
#define P_S6 48
#define P_ZYZ 49
#define P_SING 50
#define P_REACH 51
#define P_R0T 52
#define P_AX 61
#define P_POST1T 64
#define P_POST2T 73
#define P_C3 82
#define P_DIR 91
#define P_OFF 97
#define P_BIAS 103
#define P_LO 109
#define P_HI 115
#define P_CDELTA 121
#define P_SDELTA 122
#define P_CALPHA 123
#define P_SALPHA 124
#define P_Q5PLAIN 125

#define SINGULAR_TOL 1e-6
#define ELBOW_TOL 1e-5
#define GIMBAL_EPS 1e-12
#define RANGE_EPS 1e-9
#define PI 3.141592653589793
#define TWO_PI 6.283185307179586
#define HALF_INV_PI (0.5 / PI)

#define INL static inline __attribute__((always_inline))

INL void mul3(const double *a, const double *b, double *o) {
    #pragma GCC unroll 16
    for (int r = 0; r < 3; r++)
        #pragma GCC unroll 16
        for (int c = 0; c < 3; c++)
            o[3 * r + c] = a[3 * r] * b[c] + a[3 * r + 1] * b[3 + c] + a[3 * r + 2] * b[6 + c];
}

INL double wrap1(double x) { return x - TWO_PI * floor((x + PI) * HALF_INV_PI); }

INL double joint(const double *P, int j, double m) {
    return P[P_DIR + j] * ((m - P[P_BIAS + j]) + P[P_OFF + j]);
}

#ifdef OPW_PLAIN
/* ------------------------------------------------------------------ plain loop ---- */

/* Rot(ax, angle)^T M for cos c, sin s: rows u, v (the axes after ax) turn */
static void turn(const double *M, int ax, double c, double s, double *o) {
    int u = (ax + 1) % 3, v = (ax + 2) % 3;
    memcpy(o, M, 9 * sizeof(double));
    #pragma GCC unroll 16
    for (int k = 0; k < 3; k++) {
        o[3 * u + k] = c * M[3 * u + k] + s * M[3 * v + k];
        o[3 * v + k] = c * M[3 * v + k] - s * M[3 * u + k];
    }
}

static double sssa_cs(double x, double y, double z, double *cg, double *sg) {
    if (isnan(x) || isnan(y) || isnan(z)) { *cg = *sg = NAN; return NAN; }
    if (x <= fabs(y - z)) { *cg = 1.0; *sg = 0.0; return 0.0; }
    if (x >= y + z) { *cg = -1.0; *sg = 0.0; return PI; }
    double big = fmax(y, z), small = fmin(y, z);
    double mu = small >= x ? x - (big - small) : small - (big - x);
    double num = ((big - small) + x) * mu;
    double den = (big + (small + x)) * ((big - x) + small);
    double t = sqrt(fmax(num, 0.0) / den);
    if (t > 1e100) { *cg = -1.0; *sg = 2.0 / t; return 2.0 * atan(t); }
    double t2 = t * t;
    *cg = (1.0 - t2) / (1.0 + t2);
    *sg = (2.0 * t) / (1.0 + t2);
    return 2.0 * atan(t);
}

/* the value in [lo, hi] (or its +-360 deg alternative), *ok whether there is one */
static double rw(double v, double lo, double hi, int *ok) {
    if (v >= lo - RANGE_EPS && v <= hi + RANGE_EPS) { *ok = 1; return v; }
    if (!isfinite(lo)) { *ok = 0; return v; }
    double alt = fmod(v - lo, TWO_PI);
    if (alt < 0.0) alt += TWO_PI;
    alt += lo;
    if (alt - TWO_PI >= lo - RANGE_EPS) alt -= TWO_PI;
    if (alt <= hi + RANGE_EPS) { *ok = 1; return alt; }
    *ok = 0;
    return v;
}

static int64_t rank(int unreach, int inside, int singular) {
    return unreach ? 1 : (!inside ? 3 : (singular ? 2 : 0));
}

static void put(const double *P, double *q, int64_t *w, int k, double a0, double a1,
                double a2, double v3, double v4, double v5, int arm_inside, int unreach,
                int singular) {
    int ok3, ok4, ok5;
    q[6 * k] = a0;
    q[6 * k + 1] = a1;
    q[6 * k + 2] = a2;
    q[6 * k + 3] = rw(wrap1(v3), P[P_LO + 3], P[P_HI + 3], &ok3);
    q[6 * k + 4] = rw(wrap1(v4), P[P_LO + 4], P[P_HI + 4], &ok4);
    q[6 * k + 5] = rw(wrap1(v5), P[P_LO + 5], P[P_HI + 5], &ok5);
    w[k] = rank(unreach, arm_inside && ok3 && ok4 && ok5, singular);
}

static void one(const double *T, const double *P, double *q, int64_t *w) {
    const double *a = P + P_AINV;
    double c0 = P[P_CTIP], c1 = P[P_CTIP + 1], c2 = P[P_CTIP + 2];
    double wb0 = T[0] * c0 + T[1] * c1 + T[2] * c2 + T[3];
    double wb1 = T[4] * c0 + T[5] * c1 + T[6] * c2 + T[7];
    double wb2 = T[8] * c0 + T[9] * c1 + T[10] * c2 + T[11];
    double cx0 = a[0] * wb0 + a[1] * wb1 + a[2] * wb2 + a[3];
    double cy0 = a[4] * wb0 + a[5] * wb1 + a[6] * wb2 + a[7];
    double cz0 = a[8] * wb0 + a[9] * wb1 + a[10] * wb2 + a[11];
    double b = P[P_B], reach = P[P_REACH], s2 = P[P_S2], s3 = P[P_S3], s6 = P[P_S6];
    double l2 = P[P_L2], l3 = P[P_L3];
    int zyz = P[P_ZYZ] != 0.0, q5_plain = P[P_Q5PLAIN] != 0.0;
    int ax1 = (int)P[P_AX], ax2 = (int)P[P_AX + 1], ax3 = (int)P[P_AX + 2];
    double Rt[9] = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
    double RK[9], X[9];
    mul3(Rt, P + P_K, RK);
    mul3(P + P_R0T, RK, X);

    double rr = hypot(cx0, cy0), psi = atan2(cy0, cx0), ratio, cpsi, spsi;
    if (rr > 0.0) {
        ratio = b / rr; cpsi = cx0 / rr; spsi = cy0 / rr;
    } else {
        ratio = b > 0.0 ? INFINITY : (b < 0.0 ? -INFINITY : 0.0);
        psi = 0.0; cpsi = 1.0; spsi = 0.0;
    }
    double ck = fmin(fmax(ratio, -1.0), 1.0);
    double kappa = acos(ck);
    int shoulder_unreach = rr < fabs(b) - reach;
    double off_plane = sqrt(fmax(rr * rr - b * b, 0.0));
    int shoulder_singular = off_plane < P[P_SING];
    double sk = (rr > fabs(b) && off_plane > 0.0) ? off_plane / rr
                                                  : sqrt(fmax(1.0 - ck * ck, 0.0));
    double cpa = cpsi * P[P_CALPHA] + spsi * P[P_SALPHA];
    double spa = spsi * P[P_CALPHA] - cpsi * P[P_SALPHA];

    #pragma GCC unroll 16
    for (int s = 0; s < 2; s++) {
        double side = s == 0 ? 1.0 : -1.0;
        double m1 = psi - P[P_ALPHA] + side * kappa;
        double cs = cpa * ck - side * spa * sk;
        double sn = spa * ck + side * cpa * sk;
        double cx = cs * cx0 + sn * cy0, cy = -sn * cx0 + cs * cy0;
        double d0 = cz0 - P[P_P2];
        double d1 = (cx * P[P_E0] + cy * P[P_E0 + 1]) - P[P_P2 + 1];
        double D = sqrt(d0 * d0 + d1 * d1);
        int elbow_unreach = D > l2 + l3 + reach || D < fabs(l2 - l3) - reach;
        double cg, sg, gamma = sssa_cs(D, l2, l3, &cg, &sg);
        double acos_e = PI - gamma;
        int elbow_singular = fabs(sg) < ELBOW_TOL;
        double tX[9], X1[9];
        turn(X, ax1, cs, sn, tX);
        mul3(P + P_POST1T, tX, X1);
        #pragma GCC unroll 16
        for (int e = 0; e < 2; e++) {
            double up = e == 0 ? 1.0 : -1.0, sigma = side * up;
            double phi = sigma * acos_e - P[P_DELTA];
            double cp = -cg * P[P_CDELTA] + sigma * sg * P[P_SDELTA];
            double sp = sigma * sg * P[P_CDELTA] + cg * P[P_SDELTA];
            double V0 = P[P_L2V] + cp * P[P_L3V] - sp * P[P_L3V + 1];
            double V1 = P[P_L2V + 1] + sp * P[P_L3V] + cp * P[P_L3V + 1];
            double dot = d0 * V0 + d1 * V1, cross = d1 * V0 - d0 * V1;
            double m2 = s2 * atan2(cross, dot), m3 = s3 * phi;
            double nv = D * sqrt(V0 * V0 + V1 * V1), c_2, s_2;
            if (nv > 0.0) { c_2 = dot / nv; s_2 = s2 * (cross / nv); }
            else { c_2 = 1.0; s_2 = 0.0; }
            double t1[9], t2[9], Z[9], Y[9];
            turn(X1, ax2, c_2, s_2, t1);
            mul3(P + P_POST2T, t1, t2);
            turn(t2, ax3, cp, s3 * sp, Z);
            mul3(P + P_C3, Z, Y);
            double sb, m4, m5, m6;
            if (zyz) {
                sb = sqrt(Y[2] * Y[2] + Y[5] * Y[5]);
                m5 = atan2(sb, Y[8]); m4 = atan2(Y[5], Y[2]); m6 = atan2(Y[7], -Y[6]);
            } else {
                sb = sqrt(Y[0] * Y[0] + Y[3] * Y[3]);
                m5 = atan2(-Y[6], sb); m4 = atan2(Y[3], Y[0]); m6 = atan2(Y[7], Y[8]);
            }
            if (sb < SINGULAR_TOL) {
                if (sb < GIMBAL_EPS) m6 = 0.0;
                double cb = cos(m5), sbb = sin(m5), cc = cos(m6), sc = sin(m6), r0, r1, r2;
                if (zyz) { r0 = cb * cc; r1 = -cb * sc; r2 = sbb; }
                else { r0 = cb; r1 = sbb * sc; r2 = sbb * cc; }
                m4 = atan2(Y[3] * r0 + Y[4] * r1 + Y[5] * r2, Y[0] * r0 + Y[1] * r1 + Y[2] * r2);
            }
            m6 = s6 * m6;
            int wrist_singular = sb < SINGULAR_TOL;
            double f5 = zyz ? -m5 : PI - m5;
            int ok0, ok1, ok2;
            double a0 = rw(wrap1(joint(P, 0, m1)), P[P_LO], P[P_HI], &ok0);
            double a1 = rw(wrap1(joint(P, 1, m2)), P[P_LO + 1], P[P_HI + 1], &ok1);
            double a2 = rw(wrap1(joint(P, 2, m3)), P[P_LO + 2], P[P_HI + 2], &ok2);
            int arm_inside = ok0 && ok1 && ok2;
            double j5 = joint(P, 4, m5);
            int unreach = shoulder_unreach || elbow_unreach;
            int singular = shoulder_singular || elbow_singular || wrist_singular;
            int k_nf = 4 * s + 2 * e, k_f = k_nf + 1;
            if (q5_plain ? j5 < 0.0 : sin(j5) < 0.0) { k_nf = k_f; k_f = k_nf - 1; }
            put(P, q, w, k_nf, a0, a1, a2, joint(P, 3, m4), j5, joint(P, 5, m6),
                arm_inside, unreach, singular);
            put(P, q, w, k_f, a0, a1, a2, joint(P, 3, m4 + PI), joint(P, 4, f5),
                joint(P, 5, m6 + PI * s6), arm_inside, unreach, singular);
        }
    }
}

void opw_plain(int64_t n, const double *T, const double *P, double *q, int64_t *w) {
    for (int64_t i = 0; i < n; i++) one(T + 16 * i, P, q + 48 * i, w + 8 * i);
}

#else
/* ------------------------------------------------------- vectorised over targets --- */

#define OPW_B 64  /* targets per block */

/* atan2 written for lanes: the kernels' own polynomial (er_dvlp/_kernels/_scalar.py,
 * atan(u) = u + u s g(s), s = u^2, |u| <= tan(pi/8)) behind branch-free octant selects;
 * the default build of opw_simd (-DOPW_LIBMVEC: libmvec's instead) */
INL double atan_small(double u) {
    const double g0 = -0.3333333333333333, g1 = 0.19999999999994977,
                 g2 = -0.14285714284521767, g3 = 0.11111111002659595,
                 g4 = -0.0909090404796585, g5 = 0.07692170664936131,
                 g6 = -0.06664333687613365, g7 = 0.0585660155701294,
                 g8 = -0.05077362985221576, g9 = 0.038998845951337874,
                 g10 = -0.018893174843096012;
    double s = u * u, s2 = s * s, s4 = s2 * s2;
    double q0 = (g0 + g1 * s) + (g2 + g3 * s) * s2;
    double q1 = (g4 + g5 * s) + (g6 + g7 * s) * s2;
    double q2 = (g8 + g9 * s) + g10 * s2;
    return u + u * (s * (q0 + (q1 + q2 * s4) * s4));
}

INL double atan2_v(double y, double x) {
    double ax = fabs(x), ay = fabs(y);
    double swap = ay > ax ? 1.0 : 0.0;
    double num = swap != 0.0 ? ax : ay, den = swap != 0.0 ? ay : ax;
    double mid = num > 0.41421356237309503 * den ? 1.0 : 0.0;      /* beyond tan(pi/8): about pi/4 */
    double nn = mid != 0.0 ? num - den : num, dd = mid != 0.0 ? num + den : den;
    dd = dd > 0.0 ? dd : 1.0;                          /* atan2(0, 0) = 0 */
    double r = atan_small(nn / dd) + (mid != 0.0 ? 0.7853981633974483 : 0.0);
    r = swap != 0.0 ? 1.5707963267948966 - r : r;
    r = x < 0.0 ? PI - r : r;
    return copysign(r, y);
}

/* flags are doubles 0.0 / 1.0 (and: *, or: fmax), so that every select is one of
 * doubles: gcc 12 did not vectorise the loop with long flags (mixed mask types) */
#define F(c) ((c) ? 1.0 : 0.0)

/* -DOPW_LIBMVEC: libm's atan2/atan/acos, which gcc turns into libmvec's vector
 * versions under -ffast-math; else the polynomial above (acos and atan through it) */
#ifdef OPW_LIBMVEC
#define ATAN2 atan2
#define ATAN atan
#define ACOS acos
#else
#define ATAN2 atan2_v
#define ATAN(t) atan2_v(t, 1.0)
#define ACOS(c) atan2_v(sqrt(fmax((1.0 - (c)) * (1.0 + (c)), 0.0)), c)
#endif

INL double sel(double c, double a, double b) { return c != 0.0 ? a : b; }

/* sel for the results of calls: arithmetic, so that gcc does not move the call into a
 * branch (libmvec's vector atan2/atan/acos are "notinbranch"); exact for finite a, b */
INL double blend(double m, double a, double b) {
    return m * a + (1.0 - m) * b;
}

/* branch-free range1 of a wrapped value: value, *ok */
INL double rw_v(double v, double lo, double hi, double wide, double *ok) {
    double in = F(v >= lo - RANGE_EPS) * F(v <= hi + RANGE_EPS);
    double d = v - lo;
    double alt = lo + (d - TWO_PI * floor(d * (1.0 / TWO_PI)));
    alt = sel(alt - TWO_PI >= lo - RANGE_EPS, alt - TWO_PI, alt);
    double altin = wide * F(alt <= hi + RANGE_EPS);
    *ok = fmax(in, altin);
    return sel(in, v, sel(altin, alt, v));
}

INL double rank_v(double unreach, double inside, double singular) {
    return sel(unreach, 1.0, sel(inside, sel(singular, 2.0, 0.0), 3.0));
}

/* Rot(z or y, angle)^T M, M and the result as 9 values */
INL void turn_z(const double *M, double c, double s, double *o) {
    #pragma GCC unroll 16
    for (int k = 0; k < 3; k++) {
        o[k] = c * M[k] + s * M[3 + k];
        o[3 + k] = c * M[3 + k] - s * M[k];
        o[6 + k] = M[6 + k];
    }
}

INL void turn_y(const double *M, double c, double s, double *o) {
    #pragma GCC unroll 16
    for (int k = 0; k < 3; k++) {
        o[k] = c * M[k] - s * M[6 + k];
        o[3 + k] = M[3 + k];
        o[6 + k] = c * M[6 + k] + s * M[k];
    }
}

int opw_simd(int64_t n, const double *T, const double *P, double *q, int64_t *w) {
    if (P[P_AX] != 2.0 || P[P_AX + 1] != 1.0 || P[P_AX + 2] != 1.0 || P[P_ZYZ] == 0.0
        || P[P_Q5PLAIN] == 0.0)
        return -1;
    for (int j = 0; j < 6; j++)
        if (!(fabs(P[P_LO + j]) < 1e300 && fabs(P[P_HI + j]) < 1e300)) return -1;
    double wide[6];
    for (int j = 0; j < 6; j++)
        wide[j] = F(!(P[P_LO + j] - RANGE_EPS > -PI && P[P_HI + j] + RANGE_EPS < PI));
    const double b = P[P_B], reach = P[P_REACH], s2 = P[P_S2], s3 = P[P_S3], s6 = P[P_S6];
    const double l2 = P[P_L2], l3 = P[P_L3];
    static double Ts[12][OPW_B], Qs[48][OPW_B];
    static double Ws[8][OPW_B];

    for (int64_t i0 = 0; i0 < n; i0 += OPW_B) {
        int64_t m = n - i0 < OPW_B ? n - i0 : OPW_B;
        for (int j = 0; j < OPW_B; j++) {  /* in: rows 0-2 of T, the last block padded */
            const double *t = T + 16 * (i0 + (j < m ? j : m - 1));
            #pragma GCC unroll 16
            for (int k = 0; k < 12; k++) Ts[k][j] = t[k];
        }
        for (long j = 0; j < OPW_B; j++) {
            double t[12];
            #pragma GCC unroll 16
            for (int k = 0; k < 12; k++) t[k] = Ts[k][j];
            const double *a = P + P_AINV;
            double c0 = P[P_CTIP], c1 = P[P_CTIP + 1], c2 = P[P_CTIP + 2];
            double wb0 = t[0] * c0 + t[1] * c1 + t[2] * c2 + t[3];
            double wb1 = t[4] * c0 + t[5] * c1 + t[6] * c2 + t[7];
            double wb2 = t[8] * c0 + t[9] * c1 + t[10] * c2 + t[11];
            double cx0 = a[0] * wb0 + a[1] * wb1 + a[2] * wb2 + a[3];
            double cy0 = a[4] * wb0 + a[5] * wb1 + a[6] * wb2 + a[7];
            double cz0 = a[8] * wb0 + a[9] * wb1 + a[10] * wb2 + a[11];
            double Rt[9] = {t[0], t[1], t[2], t[4], t[5], t[6], t[8], t[9], t[10]};
            double RK[9], X[9];
            mul3(Rt, P + P_K, RK);
            mul3(P + P_R0T, RK, X);

            double rr = sqrt(cx0 * cx0 + cy0 * cy0);
            double pos = F(rr > 0.0);
            double rs = sel(pos, rr, 1.0);
            double psi = blend(pos, ATAN2(cy0, cx0), 0.0);
            double ck = sel(pos, fmin(fmax(b / rs, -1.0), 1.0),
                            sel(b > 0.0, 1.0, sel(b < 0.0, -1.0, 0.0)));
            double cpsi = sel(pos, cx0 / rs, 1.0), spsi = sel(pos, cy0 / rs, 0.0);
            double kappa = ACOS(ck);
            double shoulder_unreach = F(rr < fabs(b) - reach);
            double off_plane = sqrt(fmax(rr * rr - b * b, 0.0));
            double shoulder_singular = F(off_plane < P[P_SING]);
            double sk = sel(F(rr > fabs(b)) * F(off_plane > 0.0), off_plane / rs,
                            sqrt(fmax(1.0 - ck * ck, 0.0)));
            double cpa = cpsi * P[P_CALPHA] + spsi * P[P_SALPHA];
            double spa = spsi * P[P_CALPHA] - cpsi * P[P_SALPHA];

            #pragma GCC unroll 16
            for (long s = 0; s < 2; s++) {
                double side = s == 0 ? 1.0 : -1.0;
                double m1 = psi - P[P_ALPHA] + side * kappa;
                double cs = cpa * ck - side * spa * sk;
                double sn = spa * ck + side * cpa * sk;
                double cx = cs * cx0 + sn * cy0, cy = -sn * cx0 + cs * cy0;
                double d0 = cz0 - P[P_P2];
                double d1 = (cx * P[P_E0] + cy * P[P_E0 + 1]) - P[P_P2 + 1];
                double D = sqrt(d0 * d0 + d1 * d1);
                double elbow_unreach = fmax(F(D > l2 + l3 + reach), F(D < fabs(l2 - l3) - reach));
                /* sssa_cs(D, l2, l3), branch-free */
                double lo_deg = F(D <= fabs(l2 - l3)), hi_deg = F(D >= l2 + l3);
                double big = fmax(l2, l3), small = fmin(l2, l3);
                double mu = sel(small >= D, D - (big - small), small - (big - D));
                double num = ((big - small) + D) * mu;
                double den = (big + (small + D)) * ((big - D) + small);
                double tt = sqrt(fmax(num, 0.0) / sel(fmax(lo_deg, hi_deg), 1.0, den));
                double t2 = tt * tt;
                double gamma = blend(fmax(lo_deg, hi_deg), sel(lo_deg, 0.0, PI), 2.0 * ATAN(tt));
                double cg = sel(lo_deg, 1.0, sel(hi_deg, -1.0, (1.0 - t2) / (1.0 + t2)));
                double sg = sel(fmax(lo_deg, hi_deg), 0.0, (2.0 * tt) / (1.0 + t2));
                double acos_e = PI - gamma;
                double elbow_singular = F(fabs(sg) < ELBOW_TOL);
                double tX[9], X1[9];
                turn_z(X, cs, sn, tX);
                mul3(P + P_POST1T, tX, X1);
                #pragma GCC unroll 16
                for (long e = 0; e < 2; e++) {
                    double up = e == 0 ? 1.0 : -1.0, sigma = side * up;
                    double phi = sigma * acos_e - P[P_DELTA];
                    double cp = -cg * P[P_CDELTA] + sigma * sg * P[P_SDELTA];
                    double sp = sigma * sg * P[P_CDELTA] + cg * P[P_SDELTA];
                    double V0 = P[P_L2V] + cp * P[P_L3V] - sp * P[P_L3V + 1];
                    double V1 = P[P_L2V + 1] + sp * P[P_L3V] + cp * P[P_L3V + 1];
                    double dot = d0 * V0 + d1 * V1, cross = d1 * V0 - d0 * V1;
                    double m2 = s2 * ATAN2(cross, dot), m3 = s3 * phi;
                    double nv = D * sqrt(V0 * V0 + V1 * V1);
                    double nz = F(nv > 0.0);
                    double nvs = sel(nz, nv, 1.0);
                    double c_2 = sel(nz, dot / nvs, 1.0), s_2 = sel(nz, s2 * (cross / nvs), 0.0);
                    double t1[9], tq[9], Z[9], Y[9];
                    turn_y(X1, c_2, s_2, t1);
                    mul3(P + P_POST2T, t1, tq);
                    turn_y(tq, cp, s3 * sp, Z);
                    mul3(P + P_C3, Z, Y);
                    double sb = sqrt(Y[2] * Y[2] + Y[5] * Y[5]);
                    double m5 = ATAN2(sb, Y[8]), m4 = ATAN2(Y[5], Y[2]);
                    double m6 = ATAN2(Y[7], -Y[6]);
                    /* next to gimbal lock: m4 from what is left once m5 and m6 are
                     * undone; cos/sin of m5, m6 from the values whose atan2 they are */
                    double lock = F(sb < GIMBAL_EPS), nearlock = F(sb < SINGULAR_TOL);
                    double h5 = sqrt(sb * sb + Y[8] * Y[8]);
                    double h6 = sqrt(Y[7] * Y[7] + Y[6] * Y[6]);
                    double free6 = (1.0 - lock) * F(h6 > 0.0);
                    double cb = sel(F(h5 > 0.0), Y[8] / sel(F(h5 > 0.0), h5, 1.0), 1.0);
                    double sbb = sel(F(h5 > 0.0), sb / sel(F(h5 > 0.0), h5, 1.0), 0.0);
                    double cc = sel(free6, -Y[6] / sel(free6, h6, 1.0), 1.0);
                    double sc = sel(free6, Y[7] / sel(free6, h6, 1.0), 0.0);
                    double r0 = cb * cc, r1 = -cb * sc, r2 = sbb;
                    double m4l = ATAN2(Y[3] * r0 + Y[4] * r1 + Y[5] * r2,
                                       Y[0] * r0 + Y[1] * r1 + Y[2] * r2);
                    m4 = blend(nearlock, m4l, m4);
                    m6 = s6 * blend(lock, 0.0, m6);
                    double wrist_singular = nearlock;
                    double f5 = -m5;
                    double ok0, ok1, ok2, ok3, ok4, ok5, ok3f, ok4f, ok5f;
                    double a0 = rw_v(wrap1(joint(P, 0, m1)), P[P_LO], P[P_HI], wide[0], &ok0);
                    double a1 = rw_v(wrap1(joint(P, 1, m2)), P[P_LO + 1], P[P_HI + 1], wide[1], &ok1);
                    double a2 = rw_v(wrap1(joint(P, 2, m3)), P[P_LO + 2], P[P_HI + 2], wide[2], &ok2);
                    double arm_inside = ok0 * ok1 * ok2;
                    double j5 = joint(P, 4, m5);
                    double unreach = fmax(shoulder_unreach, elbow_unreach);
                    double singular = fmax(fmax(shoulder_singular, elbow_singular), wrist_singular);
                    double flip = F(j5 < 0.0);
                    double v3 = rw_v(wrap1(joint(P, 3, m4)), P[P_LO + 3], P[P_HI + 3], wide[3], &ok3);
                    double v4 = rw_v(wrap1(j5), P[P_LO + 4], P[P_HI + 4], wide[4], &ok4);
                    double v5 = rw_v(wrap1(joint(P, 5, m6)), P[P_LO + 5], P[P_HI + 5], wide[5], &ok5);
                    double f3 = rw_v(wrap1(joint(P, 3, m4 + PI)), P[P_LO + 3], P[P_HI + 3], wide[3], &ok3f);
                    double f4 = rw_v(wrap1(joint(P, 4, f5)), P[P_LO + 4], P[P_HI + 4], wide[4], &ok4f);
                    double f6 = rw_v(wrap1(joint(P, 5, m6 + PI * s6)), P[P_LO + 5], P[P_HI + 5], wide[5], &ok5f);
                    double wn = rank_v(unreach, arm_inside * ok3 * ok4 * ok5, singular);
                    double wf = rank_v(unreach, arm_inside * ok3f * ok4f * ok5f, singular);
                    long k = 4 * s + 2 * e;  /* k: no flip (sin q5 >= 0), k + 1: flip */
                    Qs[6 * k][j] = a0; Qs[6 * k + 1][j] = a1; Qs[6 * k + 2][j] = a2;
                    Qs[6 * k + 6][j] = a0; Qs[6 * k + 7][j] = a1; Qs[6 * k + 8][j] = a2;
                    Qs[6 * k + 3][j] = sel(flip, f3, v3);
                    Qs[6 * k + 4][j] = sel(flip, f4, v4);
                    Qs[6 * k + 5][j] = sel(flip, f6, v5);
                    Qs[6 * k + 9][j] = sel(flip, v3, f3);
                    Qs[6 * k + 10][j] = sel(flip, v4, f4);
                    Qs[6 * k + 11][j] = sel(flip, v5, f6);
                    Ws[k][j] = sel(flip, wf, wn);
                    Ws[k + 1][j] = sel(flip, wn, wf);
                }
            }
        }
        for (int64_t j = 0; j < m; j++) {  /* out: back to (n, 8, 6) and (n, 8) */
            double *qi = q + 48 * (i0 + j);
            int64_t *wi = w + 8 * (i0 + j);
            for (int k = 0; k < 48; k++) qi[k] = Qs[k][j];
            for (int k = 0; k < 8; k++) wi[k] = (int64_t)Ws[k][j];
        }
    }
    return 0;
}
#endif
