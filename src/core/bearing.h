/* bearing.h - the bearing capacity equation of a strip footing (plane strain) on a
 * Mohr-Coulomb soil, with the factors of the three usual sources, and Terzaghi's local shear.
 *
 *     q_ult = c N_c + q N_q + (1/2) gamma B N_gamma      (Terzaghi 1943)
 *     N_q = e^(pi tan phi) tan^2(45 + phi/2)             (Prandtl 1921, Reissner 1924)
 *     N_c = (N_q - 1) cot phi                            (Prandtl 1921)
 *     N_gamma = 2 (N_q + 1) tan phi                      Vesic 1973
 *             = (N_q - 1) tan(1.4 phi)                   Meyerhof 1963
 *             = 1.5 (N_q - 1) tan phi                    Brinch Hansen 1970
 *
 * Local shear (a loose soil fails before the general mechanism forms; Terzaghi 1943): the same
 * equation with c* = 2c/3 and tan phi* = (2/3) tan phi. The footings here are on the surface
 * (no overburden beside them: q = 0). */
#ifndef BEARING_H
#define BEARING_H

typedef struct {
    double n_q, n_c; /* Prandtl-Reissner */
    double n_g_vesic, n_g_meyerhof, n_g_hansen;
} bearing_factors;

typedef struct {
    double vesic, meyerhof, hansen; /* q_ult (Pa) of a surface footing, general shear */
    double local;                   /* Terzaghi's local shear, Vesic's N_gamma (Pa) */
    double local_low;               /* local shear with the lowest of the three N_gamma (Pa) */
    double low, high;               /* the least and the largest of the three general ones */
} bearing_capacity;

/* The factors at friction angle phi_deg (0 < phi < 90 deg; phi -> 0: N_c -> 2 + pi). */
void bearing_factors_at(double phi_deg, bearing_factors *f);

/* q_ult of a surface strip footing B wide (m) on a soil of cohesion c (Pa), friction angle
 * phi_deg and unit weight gamma (N/m^3), by each N_gamma, and in local shear. */
void bearing_surface(double c, double phi_deg, double gamma, double B, bearing_capacity *q);

#endif
